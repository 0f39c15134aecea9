//! Whether a character fell, judged against its performance.
//!
//! A fall is the character going down while the performance does not (or far more than it
//! does): a performer who kneels, sits or lies down and a character that follows them is no
//! fall. Two conditions count, each only when it holds for [`FALL_HOLD_S`] without a break:
//!
//! - **Far below**: the character's pelvis is lower than the performance's target pelvis by more
//!   than [`FALL_DEPTH_FRACTION`] of the standing pelvis height.
//! - **Lying while the performance is upright**: the character's trunk (pelvis to head) leans
//!   more than [`LYING_TILT_DEG`] from the vertical while the performance's leans less than
//!   [`UPRIGHT_TILT_DEG`].

use glam::Vec3;
use kdcap_physics::{Character, CharacterState, SegmentKind, Targets};

/// How long a fall condition must hold without a break, seconds.
pub const FALL_HOLD_S: f64 = 0.5;

/// How far below the performance's pelvis the character's must be to count as fallen, as a
/// fraction of the standing pelvis height (0.4: 37 cm for a 1.75 m performer; kneeling on one
/// knee lowers the pelvis about 40 % of its standing height, which the character follows).
pub const FALL_DEPTH_FRACTION: f32 = 0.4;

/// A trunk leaning more than this from the vertical is lying, degrees.
pub const LYING_TILT_DEG: f32 = 60.0;

/// A trunk leaning less than this from the vertical is upright, degrees.
pub const UPRIGHT_TILT_DEG: f32 = 35.0;

/// Where a body's pelvis and head are (segment centres of mass), world metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Posture {
    /// The pelvis' centre of mass.
    pub pelvis_m: Vec3,
    /// The head's centre of mass (the top of the trunk).
    pub head_m: Vec3,
}

impl Posture {
    /// The trunk's angle from the vertical, degrees.
    fn tilt_deg(self) -> f32 {
        let axis = self.head_m - self.pelvis_m;
        if axis.length_squared() < 1e-8 {
            return 0.0;
        }
        axis.angle_between(Vec3::Y).to_degrees()
    }
}

/// Watches a character against its performance, step by step.
#[derive(Debug, Clone)]
pub(crate) struct FallDetector {
    standing_pelvis_height_m: f32,
    /// The head segment's index (the top of the trunk).
    head_segment: usize,
    since_s: Option<f64>,
    fell_at_s: Option<f64>,
}

impl FallDetector {
    /// A detector for a performance whose pelvis stands `standing_pelvis_height_m` above the
    /// ground (at least 5 cm), judging the trunk up to segment `head_segment`.
    pub fn new(standing_pelvis_height_m: f32, head_segment: usize) -> Self {
        Self {
            standing_pelvis_height_m: standing_pelvis_height_m.max(0.05),
            head_segment,
            since_s: None,
            fell_at_s: None,
        }
    }

    /// The detector for `character` whose first targets are `targets`, over the ground at
    /// `ground_y_m`.
    pub fn for_character(character: &Character, targets: &Targets, ground_y_m: f32) -> Self {
        let standing = targets.com_m.first().map_or(1.0, |p| p.y - ground_y_m);
        let head_segment = character
            .spec()
            .find(SegmentKind::Head)
            .unwrap_or(character.bodies().len().saturating_sub(1));
        Self::new(standing, head_segment)
    }

    /// The performance's pelvis height above the ground at the start, m.
    pub fn standing_pelvis_height_m(&self) -> f32 {
        self.standing_pelvis_height_m
    }

    /// Notes the simulated `state` against the `targets` it was driven to at `now_s`.
    pub fn observe_step(&mut self, now_s: f64, state: &CharacterState, targets: &Targets) {
        let pelvis = state.segments.first().map_or(Vec3::ZERO, |s| s.com_m);
        let head = self.head_segment;
        let character = Posture {
            pelvis_m: pelvis,
            head_m: state.segments.get(head).map_or(pelvis, |s| s.com_m),
        };
        let target_pelvis = targets.com_m.first().copied().unwrap_or(pelvis);
        let performance = Posture {
            pelvis_m: target_pelvis,
            head_m: targets.com_m.get(head).copied().unwrap_or(target_pelvis),
        };
        self.observe(now_s, character, performance);
    }

    /// Notes the character's and the performance's postures at `now_s`.
    pub fn observe(&mut self, now_s: f64, character: Posture, performance: Posture) {
        let depth = performance.pelvis_m.y - character.pelvis_m.y;
        let far_below = depth > FALL_DEPTH_FRACTION * self.standing_pelvis_height_m;
        let lying = character.tilt_deg() > LYING_TILT_DEG;
        let performance_upright = performance.tilt_deg() < UPRIGHT_TILT_DEG;
        if far_below || (lying && performance_upright) {
            let since = *self.since_s.get_or_insert(now_s);
            if self.fell_at_s.is_none() && now_s - since > FALL_HOLD_S {
                self.fell_at_s = Some(since);
            }
        } else {
            self.since_s = None;
        }
    }

    /// When the first fall began (the start of the held condition), seconds; `None` when the
    /// character has not fallen.
    pub fn fell_at_s(&self) -> Option<f64> {
        self.fell_at_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn upright(pelvis_y: f32) -> Posture {
        Posture {
            pelvis_m: Vec3::new(0.0, pelvis_y, 0.0),
            head_m: Vec3::new(0.0, pelvis_y + 0.6, 0.0),
        }
    }

    fn lying(pelvis_y: f32) -> Posture {
        Posture {
            pelvis_m: Vec3::new(0.0, pelvis_y, 0.0),
            head_m: Vec3::new(0.0, pelvis_y + 0.05, 0.6),
        }
    }

    fn run(detector: &mut FallDetector, seconds: f64, from_s: f64, c: Posture, p: Posture) {
        for i in 0..(seconds * 100.0) as usize {
            detector.observe(from_s + i as f64 * 0.01, c, p);
        }
    }

    #[test]
    fn following_a_kneeling_or_lying_performance_is_no_fall() {
        let mut d = FallDetector::new(0.93, 1);
        run(&mut d, 2.0, 0.0, upright(0.45), upright(0.5));
        run(&mut d, 2.0, 2.0, lying(0.1), lying(0.12));
        assert_eq!(d.fell_at_s(), None);
    }

    #[test]
    fn going_down_while_the_performance_stands_is_a_fall_from_when_it_began() {
        let mut d = FallDetector::new(0.93, 1);
        run(&mut d, 1.0, 0.0, upright(0.93), upright(0.93));
        // Brief dips do not count.
        run(&mut d, 0.3, 1.0, upright(0.4), upright(0.93));
        run(&mut d, 0.2, 1.3, upright(0.93), upright(0.93));
        assert_eq!(d.fell_at_s(), None);
        run(&mut d, 1.0, 1.5, upright(0.4), upright(0.93));
        assert_eq!(d.fell_at_s(), Some(1.5));
        // The first fall stays the one reported.
        run(&mut d, 1.0, 2.5, upright(0.93), upright(0.93));
        run(&mut d, 1.0, 3.5, upright(0.3), upright(0.93));
        assert_eq!(d.fell_at_s(), Some(1.5));
    }

    #[test]
    fn lying_at_the_pelvis_height_of_an_upright_performance_is_a_fall() {
        let mut d = FallDetector::new(0.93, 1);
        run(&mut d, 1.0, 0.0, lying(0.5), upright(0.5));
        assert_eq!(d.fell_at_s(), Some(0.0));
    }
}
