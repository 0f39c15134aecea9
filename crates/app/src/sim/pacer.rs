//! Fixed-rate pacing of the simulation against the wall clock.
//!
//! The simulation advances in whole physics steps. [`Pacer::due`] says how many steps the wall
//! clock asks for now; when the simulation fell further behind than `max_catch_up` steps (a slow
//! step, the machine busy), the pacer runs the cap and moves its origin forward: simulated time
//! then slips behind the wall clock instead of racing to catch up, and every step still runs —
//! none is ever skipped.

/// Decides how many fixed steps to run for a wall-clock time.
#[derive(Debug, Clone, PartialEq)]
pub struct Pacer {
    dt_s: f64,
    max_catch_up: u32,
    /// Wall time (s) that step 0 corresponds to; moves forward when the simulation slips.
    origin_s: f64,
    /// Steps run since the origin was last set.
    steps_since_origin: u64,
    /// Wall-clock seconds the simulation gave up catching up, in total.
    slipped_s: f64,
}

impl Pacer {
    /// A pacer for steps of `dt_s` seconds starting at wall time `start_s`, running at most
    /// `max_catch_up` steps (≥ 1) per call when behind.
    pub fn new(dt_s: f64, max_catch_up: u32, start_s: f64) -> Self {
        Self {
            dt_s,
            max_catch_up: max_catch_up.max(1),
            origin_s: start_s,
            steps_since_origin: 0,
            slipped_s: 0.0,
        }
    }

    /// How many steps to run now (0 when ahead); the caller runs them and calls
    /// [`Self::ran`]. Capped at `max_catch_up`: beyond it the origin slips forward.
    pub fn due(&mut self, now_s: f64) -> u32 {
        let wanted = ((now_s - self.origin_s) / self.dt_s).floor();
        let behind = wanted - self.steps_since_origin as f64;
        if behind <= 0.0 {
            return 0;
        }
        let cap = f64::from(self.max_catch_up);
        if behind > cap {
            let slip = (behind - cap) * self.dt_s;
            self.origin_s += slip;
            self.slipped_s += slip;
            return self.max_catch_up;
        }
        behind as u32
    }

    /// Records that `steps` steps ran.
    pub fn ran(&mut self, steps: u32) {
        self.steps_since_origin += u64::from(steps);
    }

    /// Wall time at which the last step run was due: the simulated instant it reached, on the
    /// wall clock.
    pub fn scheduled_s(&self) -> f64 {
        self.origin_s + self.steps_since_origin as f64 * self.dt_s
    }

    /// Wall time at which the next step is due.
    pub fn next_due_s(&self) -> f64 {
        self.origin_s + (self.steps_since_origin + 1) as f64 * self.dt_s
    }

    /// Wall-clock seconds given up so far because the simulation could not keep up.
    pub fn slipped_s(&self) -> f64 {
        self.slipped_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_one_step_per_period_in_real_time() {
        let mut p = Pacer::new(0.01, 8, 0.0);
        assert_eq!(p.due(0.005), 0);
        assert_eq!(p.due(0.0101), 1);
        p.ran(1);
        assert_eq!(p.due(0.0150), 0);
        assert!((p.next_due_s() - 0.02).abs() < 1e-12);
        assert_eq!(p.due(0.0305), 2);
        p.ran(2);
        assert_eq!(p.due(0.0305), 0);
        assert_eq!(p.slipped_s(), 0.0);
    }

    #[test]
    fn catches_up_at_most_the_cap_and_slips_the_rest() {
        let mut p = Pacer::new(0.01, 4, 0.0);
        // One second late: 100 steps wanted, only 4 run, the rest is slipped, not dropped.
        assert_eq!(p.due(1.0), 4);
        p.ran(4);
        assert!((p.slipped_s() - 0.96).abs() < 1e-9, "{}", p.slipped_s());
        assert_eq!(p.due(1.0), 0);
        // Afterwards it is back in real time from the new origin.
        assert_eq!(p.due(1.0101), 1);
    }
}
