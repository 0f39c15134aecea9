//! Temporal blending: weights that move smoothly between values so switching a servo on or off
//! never steps the force.

/// Default ramp time for switching kinematic forces on or off, seconds.
pub const DEFAULT_RAMP_S: f32 = 0.25;

/// A weight in [0, 1] that eases from its current value to a goal over a fixed time with a
/// smoothstep profile (zero slope at both ends). Retargeting mid-ramp starts a new ramp from the
/// current value, so the weight is continuous in time whatever the commands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ramp {
    from: f32,
    goal: f32,
    elapsed_s: f32,
    duration_s: f32,
}

impl Ramp {
    /// A ramp resting at `value` that takes `duration_s` seconds for each change
    /// (0 → changes apply at once). `value` is clamped into [0, 1].
    pub fn new(value: f32, duration_s: f32) -> Self {
        let value = clamp_unit(value);
        Self {
            from: value,
            goal: value,
            elapsed_s: 0.0,
            duration_s: sanitize_duration(duration_s),
        }
    }

    /// The current weight.
    pub fn value(&self) -> f32 {
        if self.duration_s <= 0.0 || self.elapsed_s >= self.duration_s {
            return self.goal;
        }
        let x = self.elapsed_s / self.duration_s;
        let s = x * x * (3.0 - 2.0 * x);
        self.from + (self.goal - self.from) * s
    }

    /// The value the ramp is heading to.
    pub fn goal(&self) -> f32 {
        self.goal
    }

    /// Whether the ramp has reached its goal.
    pub fn is_settled(&self) -> bool {
        self.value() == self.goal
    }

    /// The time each change takes, seconds.
    pub fn duration_s(&self) -> f32 {
        self.duration_s
    }

    /// Changes the ramp time for later changes (the current ramp keeps its progress fraction).
    pub fn set_duration(&mut self, duration_s: f32) {
        let fraction = if self.duration_s > 0.0 {
            (self.elapsed_s / self.duration_s).min(1.0)
        } else {
            1.0
        };
        self.duration_s = sanitize_duration(duration_s);
        self.elapsed_s = fraction * self.duration_s;
    }

    /// Starts easing toward `goal` (clamped to [0, 1]) from the current value.
    pub fn set_goal(&mut self, goal: f32) {
        let goal = clamp_unit(goal);
        if goal == self.goal {
            return;
        }
        self.from = self.value();
        self.goal = goal;
        self.elapsed_s = 0.0;
    }

    /// Advances time by `dt_s` seconds.
    pub fn advance(&mut self, dt_s: f32) {
        if dt_s.is_finite() && dt_s > 0.0 {
            self.elapsed_s = (self.elapsed_s + dt_s).min(self.duration_s.max(0.0));
        }
    }
}

fn clamp_unit(value: f32) -> f32 {
    if value.is_finite() {
        value.clamp(0.0, 1.0)
    } else {
        0.0
    }
}

fn sanitize_duration(duration_s: f32) -> f32 {
    if duration_s.is_finite() {
        duration_s.max(0.0)
    } else {
        DEFAULT_RAMP_S
    }
}

/// The blend weights of one character: a global ramp for the kinematic forces (the operator's
/// on/off switch) and one ramped weight per body that other parts (contact softening) drive.
/// The kinematic force on body i is scaled by `kinematic() · body(i)`.
#[derive(Debug, Clone, PartialEq)]
pub struct TemporalBlend {
    kinematic: Ramp,
    bodies: Vec<Ramp>,
}

impl TemporalBlend {
    /// Everything on, with `ramp_s` seconds per change.
    pub fn new(body_count: usize, ramp_s: f32) -> Self {
        Self {
            kinematic: Ramp::new(1.0, ramp_s),
            bodies: vec![Ramp::new(1.0, ramp_s); body_count],
        }
    }

    /// Switches the kinematic forces on or off (ramped).
    pub fn set_kinematic_enabled(&mut self, enabled: bool) {
        self.kinematic.set_goal(if enabled { 1.0 } else { 0.0 });
    }

    /// Whether the kinematic forces are switched on (they may still be ramping).
    pub fn kinematic_enabled(&self) -> bool {
        self.kinematic.goal() > 0.0
    }

    /// The global kinematic weight now.
    pub fn kinematic(&self) -> f32 {
        self.kinematic.value()
    }

    /// Restarts the kinematic weight from `value` (clamped to [0, 1], never above where the
    /// switch is heading) and ramps it back to the switch's goal: servos easing back in after a
    /// reset. The operator's on/off choice is kept.
    pub fn restart_kinematic_from(&mut self, value: f32) {
        let goal = self.kinematic.goal();
        let mut ramp = Ramp::new(value.min(goal), self.kinematic.duration_s());
        ramp.set_goal(goal);
        self.kinematic = ramp;
    }

    /// Sets the ramp time of the kinematic switch, seconds.
    pub fn set_ramp_s(&mut self, ramp_s: f32) {
        self.kinematic.set_duration(ramp_s);
    }

    /// Eases body `body`'s kinematic weight toward `weight` over `ramp_s` seconds
    /// (out-of-range bodies are ignored).
    pub fn set_body_weight(&mut self, body: usize, weight: f32, ramp_s: f32) {
        if let Some(r) = self.bodies.get_mut(body) {
            r.set_duration(ramp_s);
            r.set_goal(weight);
        }
    }

    /// Body `body`'s own weight now (1 out of range).
    pub fn body(&self, body: usize) -> f32 {
        self.bodies.get(body).map_or(1.0, Ramp::value)
    }

    /// The weight applied to body `body`'s kinematic force now.
    pub fn kinematic_weight(&self, body: usize) -> f32 {
        self.kinematic() * self.body(body)
    }

    /// Advances every ramp by `dt_s` seconds.
    pub fn advance(&mut self, dt_s: f32) {
        self.kinematic.advance(dt_s);
        for r in &mut self.bodies {
            r.advance(dt_s);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_reaches_goal_in_its_time_without_steps() {
        let dt = 1.0 / 480.0;
        let mut r = Ramp::new(0.0, 0.25);
        r.set_goal(1.0);
        let mut prev = r.value();
        assert_eq!(prev, 0.0);
        let mut max_step: f32 = 0.0;
        let mut steps = 0;
        while !r.is_settled() {
            r.advance(dt);
            max_step = max_step.max((r.value() - prev).abs());
            prev = r.value();
            steps += 1;
        }
        assert_eq!(steps, 120);
        // Smoothstep's largest slope is 1.5 / duration.
        assert!(max_step <= 1.5 * dt / 0.25 + 1e-6, "{max_step}");
    }

    #[test]
    fn reversal_mid_ramp_is_continuous() {
        let mut r = Ramp::new(1.0, 0.25);
        r.set_goal(0.0);
        for _ in 0..30 {
            r.advance(1.0 / 480.0);
        }
        let before = r.value();
        assert!(before > 0.0 && before < 1.0);
        r.set_goal(1.0);
        assert_eq!(r.value(), before);
        r.advance(0.25);
        assert_eq!(r.value(), 1.0);
    }

    #[test]
    fn zero_duration_switches_at_once_and_inputs_are_clamped() {
        let mut r = Ramp::new(2.0, 0.0);
        assert_eq!(r.value(), 1.0);
        r.set_goal(-1.0);
        assert_eq!(r.value(), 0.0);
        r.set_goal(f32::NAN);
        assert_eq!(r.value(), 0.0);
    }

    #[test]
    fn restart_ramps_back_to_the_switch_goal() {
        let mut b = TemporalBlend::new(1, 0.25);
        b.restart_kinematic_from(0.2);
        assert!((b.kinematic() - 0.2).abs() < 1e-6);
        assert!(b.kinematic_enabled());
        b.advance(0.25);
        assert_eq!(b.kinematic(), 1.0);
        b.set_kinematic_enabled(false);
        b.advance(0.25);
        b.restart_kinematic_from(0.5);
        assert_eq!(b.kinematic(), 0.0);
        assert!(!b.kinematic_enabled());
    }

    #[test]
    fn blend_combines_global_and_body_weights() {
        let mut b = TemporalBlend::new(3, 0.25);
        b.set_body_weight(1, 0.5, 0.0);
        b.set_kinematic_enabled(false);
        assert!(!b.kinematic_enabled());
        assert_eq!(b.kinematic_weight(1), 0.5);
        b.advance(0.125);
        assert!((b.kinematic() - 0.5).abs() < 1e-6);
        assert!((b.kinematic_weight(1) - 0.25).abs() < 1e-6);
        b.advance(0.2);
        assert_eq!(b.kinematic_weight(0), 0.0);
    }
}
