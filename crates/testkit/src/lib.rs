//! Test and benchmark support: the one standing-character fixture of the workspace.
//!
//! Tests and benchmarks of kdcap-physics, kdcap-contact and kdcap-kd, and the measured work of
//! kdcap-bench, all start from the same character: the stand-in skeleton (1.75 m, 18 segments)
//! in its rest pose, its targets that rest pose with the lowest shape point on the floor, in a
//! ground-only physics world. [`StandingSetup`] says how it is built (solver settings, shapes,
//! joint friction, where it stands), [`StandingSetup::build`] builds it. The fixture is built
//! from kdcap-physics primitives only, so every crate from kdcap-physics up can use it; it
//! drives nothing: each user servos it its own way.
//!
//! [`testdata`] finds the shared test data (CMU clips, fixtures, goldens) for the tests and
//! benchmarks of every crate, and skips — or fails under CI — when it is missing.

pub mod testdata;

use glam::Vec3;
use kdcap_mocap::{Pose, Skeleton};
use kdcap_physics::{
    BuildError, BuildOptions, Character, CharacterOptions, CharacterSpec, PdGains, PhysicsWorld,
    SegmentKind, Targets, WorldSettings,
};

/// Height of the stand-in skeleton every fixture uses, metres.
pub const STAND_IN_HEIGHT_M: f32 = 1.75;

/// The paper's default Cartesian (kinematic) gains: kp = 160 s⁻², dp = 25 s⁻¹.
pub const PAPER_KINEMATIC_GAINS: PdGains = PdGains {
    stiffness_per_s2: 160.0,
    damping_per_s: 25.0,
};

/// The paper's default joint (dynamic) gains: kq = 450 s⁻², dq = 10 s⁻¹.
pub const PAPER_JOINT_GAINS: PdGains = PdGains {
    stiffness_per_s2: 450.0,
    damping_per_s: 10.0,
};

/// The paper's per-limb multipliers of the kinematic gains: feet and toes 125×, lower legs
/// 25×, upper legs 5×, the rest 1×.
pub fn paper_leg_multiplier(kind: SegmentKind) -> f32 {
    match kind {
        SegmentKind::LeftFoot
        | SegmentKind::RightFoot
        | SegmentKind::LeftToe
        | SegmentKind::RightToe => 125.0,
        SegmentKind::LeftShin | SegmentKind::RightShin => 25.0,
        SegmentKind::LeftThigh | SegmentKind::RightThigh => 5.0,
        _ => 1.0,
    }
}

/// How a [`Standing`] fixture is built; the default is the stand-in on rapier's default
/// solver, segment boxes, default joint friction, standing at the origin.
#[derive(Debug, Clone, Default)]
pub struct StandingSetup {
    /// The physics world (solver iterations, dt).
    pub world: WorldSettings,
    /// How the skeleton becomes segments (boxes or capsules).
    pub build: BuildOptions,
    /// How the character is inserted (joint friction, in the solver or by the caller).
    pub character: CharacterOptions,
    /// Where it stands on the floor (added to its targets after the lift), metres.
    pub offset_m: Vec3,
}

/// The stand-in character standing in its world, with the targets it was inserted at.
pub struct Standing {
    /// The physics world: the ground and the character.
    pub world: PhysicsWorld,
    /// The character.
    pub character: Character,
    /// The rest pose's targets, lifted onto the floor and moved by the setup's offset.
    pub targets: Targets,
    /// The stand-in skeleton the character was built from.
    pub skeleton: Skeleton,
    /// How far the rest targets were raised to put the lowest shape point on the floor, metres.
    pub lift_m: f32,
}

impl StandingSetup {
    /// Builds the character at its rest targets; nothing is stepped yet.
    pub fn build(&self) -> Result<Standing, BuildError> {
        let skeleton = kdcap_performer::humanoid_skeleton(STAND_IN_HEIGHT_M);
        let spec = CharacterSpec::from_skeleton(&skeleton, 1.0, &self.build)?;
        let mut targets = spec.targets(&Pose::rest(&skeleton));
        let lift_m = -spec.lowest_point_y_m(&targets.poses);
        targets.translate(Vec3::Y * lift_m + self.offset_m);
        let mut world = PhysicsWorld::new(&self.world);
        let character = Character::insert(&mut world, spec, &targets.poses, &self.character);
        Ok(Standing {
            world,
            character,
            targets,
            skeleton,
            lift_m,
        })
    }
}

impl Standing {
    /// The default setup, built.
    pub fn new() -> Result<Self, BuildError> {
        StandingSetup::default().build()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rest_targets_touch_the_floor() -> Result<(), BuildError> {
        let standing = Standing::new()?;
        let lowest = standing
            .character
            .spec()
            .lowest_point_y_m(&standing.targets.poses);
        assert!(lowest.abs() < 1e-5, "lowest point at {lowest} m");
        assert_eq!(standing.character.bodies().len(), 18);
        Ok(())
    }

    #[test]
    fn the_offset_moves_the_targets_along_the_floor() -> Result<(), BuildError> {
        let here = Standing::new()?;
        let there = StandingSetup {
            offset_m: Vec3::X * 1.5,
            ..StandingSetup::default()
        }
        .build()?;
        let shift = there.targets.com_m[0] - here.targets.com_m[0];
        assert!((shift - Vec3::X * 1.5).length() < 1e-5, "shift {shift}");
        Ok(())
    }
}
