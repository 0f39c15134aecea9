//! The character standing on the ground under both servos (stable form, the paper's default
//! gains and per-limb multipliers) holds its pose with joints together.

use glam::Vec3;
use kdcap_physics::{CharacterState, ServoForm, WorldSettings};
use kdcap_testkit::{
    PAPER_JOINT_GAINS, PAPER_KINEMATIC_GAINS, Standing, StandingSetup, paper_leg_multiplier,
};

/// Worst COM tracking error and joint separation over 2 s of standing, metres.
fn stand(solver_iterations: usize, form: ServoForm) -> (f32, f32) {
    let Standing {
        mut world,
        character,
        targets,
        ..
    } = StandingSetup {
        world: WorldSettings {
            solver_iterations,
            ..WorldSettings::default()
        },
        ..StandingSetup::default()
    }
    .build()
    .expect("stand-in skeleton builds");
    let (kp, kq) = (PAPER_KINEMATIC_GAINS, PAPER_JOINT_GAINS);
    let mut inertia = Vec::new();
    let mut state = CharacterState::default();
    let (mut tracking, mut separation) = (0.0_f32, 0.0_f32);
    for _ in 0..960 {
        character.outboard_inertia(&world, &mut inertia);
        for (s, seg) in character.spec().segments.clone().iter().enumerate() {
            let gains = kp.scaled(paper_leg_multiplier(seg.kind));
            character.apply_cartesian_servo(
                &mut world,
                s,
                targets.com_m[s],
                Vec3::ZERO,
                gains,
                form,
            );
            let rotation = targets.joint_rotations[s];
            character.apply_joint_servo(&mut world, s, rotation, Vec3::ZERO, &inertia[s], kq, form);
        }
        world.step();
        character.read_state(&world, &mut state);
        for (s, seg) in state.segments.iter().enumerate() {
            assert!(seg.com_m.is_finite(), "NaN");
            tracking = tracking.max(seg.com_m.distance(targets.com_m[s]));
        }
        separation = separation.max(character.max_joint_separation_m(&world));
    }
    (tracking, separation)
}

#[test]
fn standing_character_holds_its_pose_with_joints_together() {
    let (tracking, separation) = stand(4, ServoForm::Stable);
    println!("4 iterations: tracking {tracking} m, separation {separation} m");
    // The paper's kp = 160 s⁻² lets a 1× body sag by g/kp = 6.1 cm under its own weight.
    assert!(tracking < 0.07, "COM tracking error {tracking} m");
    assert!(separation < 1e-3, "joint separation {separation} m");
}

#[test]
fn explicit_servos_blow_up_at_the_paper_gains_and_1_480_s() {
    // The feet's 125× multiplier gives h·dp = 6.5 at 1/480 s: the explicit form is unstable.
    let (tracking, _) = stand(4, ServoForm::Explicit);
    println!("explicit: tracking {tracking} m");
    assert!(
        tracking > 0.1 || tracking.is_nan(),
        "explicit stayed within {tracking} m"
    );
}
