//! CCD only in the steps that may need it (`WorldSettings::ccd_only_when_fast`): the same
//! motion, bit for bit, as rapier's CCD in every step, also through steps where CCD sweeps.

use glam::Vec3;
use kdcap_physics::rapier3d::prelude::{
    ColliderBuilder, RigidBodyBuilder, RigidBodyHandle, SphericalJointBuilder,
};
use kdcap_physics::{PhysicsWorld, WorldSettings};

/// A two-capsule limb hurled at the ground and spinning, and a small fast ball: both fast
/// enough for rapier's CCD around their impacts. Returns the state hash after every step and
/// the number of steps in which CCD was active on some body.
fn hurled(ccd_only_when_fast: bool, steps: usize) -> (Vec<u64>, usize) {
    let mut world = PhysicsWorld::new(&WorldSettings {
        ccd_only_when_fast,
        ..WorldSettings::default()
    });
    let r = &mut world.rapier;
    let mut capsule = |y: f32, linvel: Vec3, angvel: Vec3| -> RigidBodyHandle {
        let body = r.bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vec3::new(0.0, y, 0.0))
                .linvel(linvel)
                .angvel(angvel),
        );
        r.colliders.insert_with_parent(
            ColliderBuilder::capsule_y(0.12, 0.03).density(1000.0),
            body,
            &mut r.bodies,
        );
        body
    };
    let upper = capsule(0.8, Vec3::new(1.0, -9.0, 0.0), Vec3::new(0.0, 0.0, 25.0));
    let lower = capsule(0.5, Vec3::new(1.0, -11.0, 0.0), Vec3::new(0.0, 0.0, 25.0));
    let joint = SphericalJointBuilder::new()
        .local_anchor1(Vec3::new(0.0, -0.15, 0.0))
        .local_anchor2(Vec3::new(0.0, 0.15, 0.0));
    r.impulse_joints.insert(upper, lower, joint, true);
    let ball = r.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vec3::new(0.6, 0.4, 0.0))
            .linvel(Vec3::new(0.0, -25.0, 0.0)),
    );
    r.colliders
        .insert_with_parent(ColliderBuilder::ball(0.02), ball, &mut r.bodies);
    let bodies = [upper, lower, ball];
    let mut hashes = Vec::with_capacity(steps);
    let mut ccd_steps = 0;
    for _ in 0..steps {
        world.step();
        hashes.push(world.state_hash());
        if bodies
            .iter()
            .any(|b| world.rapier.bodies[*b].is_ccd_active())
        {
            ccd_steps += 1;
        }
    }
    (hashes, ccd_steps)
}

#[test]
fn ccd_only_when_fast_gives_the_same_motion_as_ccd_every_step() {
    let (always, always_ccd_steps) = hurled(false, 480);
    let (gated, gated_ccd_steps) = hurled(true, 480);
    // The scenario exercises CCD: fast bodies were swept in some steps.
    assert!(always_ccd_steps > 0, "no CCD-active step");
    assert_eq!(gated_ccd_steps, always_ccd_steps);
    let first_difference = always.iter().zip(&gated).position(|(a, b)| a != b);
    assert_eq!(first_difference, None);
}
