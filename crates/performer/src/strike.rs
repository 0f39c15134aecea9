//! The hand path of a swing or a punch: from a wind-up (or guard) point, accelerating through
//! the target at the given speed, decelerating to a follow-through point, then recovering.

use glam::Vec3;

use crate::blend::smoothstep;
use crate::skeleton::Proportions;

/// A timed strike through one point, repeated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Strike {
    /// The point the hand passes through, world metres.
    pub through: Vec3,
    /// Hand speed at `through`, m/s.
    pub speed_m_s: f32,
    /// Number of strikes.
    pub repeat: u32,
    /// Wait from the action's start to the first strike (the cross-fade to the wind-up), s.
    pub delay_s: f32,
    /// Distance from the wind-up point to `through`, metres.
    pub back_m: f32,
    /// Distance from `through` to the follow-through point, metres.
    pub follow_m: f32,
    /// Time back from the follow-through to the wind-up, seconds.
    pub recover_s: f32,
    /// Rest at the wind-up between strikes, seconds.
    pub pause_s: f32,
}

impl Strike {
    /// A swing (`punch` false) or punch through `through` for a performer of `body`'s size,
    /// starting after a cross-fade of `blend_s`.
    pub fn new(
        punch: bool,
        through: Vec3,
        speed_m_s: f32,
        repeat: u32,
        blend_s: f32,
        body: Proportions,
    ) -> Self {
        let scale = body.height_m / crate::DEFAULT_HEIGHT_M;
        let (back, follow, recover) = if punch {
            (0.35, 0.05, 0.5)
        } else {
            (0.6, 0.4, 0.9)
        };
        Self {
            through,
            speed_m_s,
            repeat,
            delay_s: blend_s + 0.2,
            back_m: back * scale,
            follow_m: follow * scale,
            recover_s: recover,
            pause_s: 0.3,
        }
    }

    fn accelerate_s(&self) -> f32 {
        2.0 * self.back_m / self.speed_m_s
    }

    fn decelerate_s(&self) -> f32 {
        2.0 * self.follow_m / self.speed_m_s
    }

    fn cycle_s(&self) -> f32 {
        self.accelerate_s() + self.decelerate_s() + self.recover_s + self.pause_s
    }

    /// Time from the action's start to the end of the last strike's recovery, seconds.
    pub fn total_s(&self) -> f32 {
        self.delay_s + self.repeat as f32 * self.cycle_s()
    }

    /// The wind-up point for a strike along `dir` (unit).
    pub fn wind_up(&self, dir: Vec3) -> Vec3 {
        self.through - dir * self.back_m
    }

    /// The hand position `tau` seconds into the action, striking along the unit direction
    /// `dir`; the recovery arcs `lift` (unit, usually up) out of the strike line.
    pub fn hand_at(&self, tau: f32, dir: Vec3, lift: Vec3) -> Vec3 {
        let start = self.wind_up(dir);
        let end = self.through + dir * self.follow_m;
        let local = tau - self.delay_s;
        if local <= 0.0 {
            return start;
        }
        let cycle = self.cycle_s();
        let index = (local / cycle).floor();
        if index >= self.repeat as f32 {
            return start;
        }
        let mut t = local - index * cycle;
        // Constant acceleration to the target (speed reaches `speed_m_s` exactly there)...
        let (t1, t2) = (self.accelerate_s(), self.decelerate_s());
        if t < t1 {
            let s = t / t1;
            return start + dir * (self.back_m * s * s);
        }
        t -= t1;
        // ...constant deceleration to the follow-through...
        if t < t2 {
            let s = t / t2;
            return self.through + dir * (self.follow_m * (2.0 * s - s * s));
        }
        t -= t2;
        // ...and a smooth arc back to the wind-up.
        if t < self.recover_s {
            let s = t / self.recover_s;
            let arc = (std::f32::consts::PI * s).sin() * 0.5 * (self.back_m + self.follow_m) * 0.3;
            return end.lerp(start, smoothstep(s)) + lift * arc;
        }
        start
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hand_passes_the_target_at_the_given_speed() {
        let body = Proportions::from_height(1.75);
        let target = Vec3::new(0.2, 1.2, 0.5);
        let strike = Strike::new(false, target, 4.0, 2, 0.5, body);
        let dir = Vec3::X;
        let t_hit = strike.delay_s + strike.accelerate_s();
        let h = 1.0e-3;
        let p = strike.hand_at(t_hit, dir, Vec3::Y);
        assert!(p.distance(target) < 1.0e-4);
        let v = (strike.hand_at(t_hit + h, dir, Vec3::Y) - strike.hand_at(t_hit - h, dir, Vec3::Y))
            / (2.0 * h);
        assert!((v.length() - 4.0).abs() < 0.05, "speed {}", v.length());
        // Back at the wind-up once all strikes are done.
        assert_eq!(
            strike.hand_at(strike.total_s() + 1.0, dir, Vec3::Y),
            strike.wind_up(dir)
        );
    }
}
