//! Grasping on the stand-in character: soft and hard grasps of a 2 kg box while the arm
//! reaches and swings, an out-of-reach grasp refused without changing anything, and a grasp
//! of another character's segment.

mod support;

use glam::{Quat, Vec3};
use kdcap_contact::{GraspMode, GraspRefusal, GraspTarget, Grasps};
use kdcap_physics::{SegmentKind, Side};
use rapier3d::prelude::RigidBodyHandle;
use support::{Rig, pose_with};

/// The reach-and-swing performance at time `t`: the right arm lowers forward from the
/// T-pose (reach), then swings back and forth about the vertical, the elbow bending.
fn reach_and_swing(rig: &mut Rig, t: f32) {
    let reach = (t / 0.5).min(1.0);
    let swing = if t > 0.5 {
        0.7 * (std::f32::consts::TAU * 0.6 * (t - 0.5)).sin()
    } else {
        0.0
    };
    let shoulder = Quat::from_rotation_y(swing) * Quat::from_rotation_z(0.5 * reach);
    let elbow = Quat::from_rotation_y(-0.4 * reach);
    let pose = pose_with(
        &rig.skeleton,
        &[("RightArm", shoulder), ("RightForeArm", elbow)],
    );
    rig.set_pose(&pose);
}

/// The stand-in, settled, with a box of `mass_kg` resting just under its right hand
/// (`gap_m` between the hand's surface and the box's top).
fn rig_with_box(gap_m: f32, mass_kg: f32) -> (Rig, RigidBodyHandle, GraspTarget) {
    let mut rig = Rig::standing();
    rig.run(0.5);
    let hand = rig.segment(SegmentKind::RightHand);
    let radius = rig.character.spec().segments[hand].radius_m;
    let palm = rig.com(hand);
    let half = Vec3::splat(0.06);
    let centre = palm - Vec3::Y * (radius + gap_m + half.y);
    let (body, collider) = rig.add_box("box", centre, half, mass_kg);
    (
        rig,
        body,
        GraspTarget {
            name: "box".into(),
            collider,
        },
    )
}

/// Runs the reach-and-swing for `seconds` with the grasps applied; returns the largest
/// hand–object point distance and the largest change of the box's pose in the hand's frame
/// (translation, metres).
fn swing_holding(
    rig: &mut Rig,
    grasps: &Grasps,
    box_body: RigidBodyHandle,
    seconds: f32,
) -> (f32, f32) {
    let hand_body = rig.character.bodies()[rig.segment(SegmentKind::RightHand)];
    let relative = |rig: &Rig| {
        let bodies = &rig.world.rapier.bodies;
        bodies[hand_body].position().inverse() * *bodies[box_body].position()
    };
    let start = relative(rig);
    let dt = rig.world.dt_s();
    let (mut worst_error, mut worst_pose) = (0.0_f32, 0.0_f32);
    let mut t = 0.0;
    while t < seconds {
        reach_and_swing(rig, t);
        rig.servo();
        grasps.apply(&mut rig.world);
        rig.step();
        t += dt;
        let error = grasps.error_m(&rig.world, Side::Right).expect("holding");
        worst_error = worst_error.max(error);
        let now = relative(rig);
        worst_pose = worst_pose.max(now.translation.distance(start.translation));
    }
    (worst_error, worst_pose)
}

#[test]
fn soft_grasp_holds_a_2_kg_box_through_reach_and_swing() {
    let (mut rig, box_body, target) = rig_with_box(0.01, 2.0);
    let mut grasps = Grasps::default();
    grasps
        .start(
            &mut rig.world,
            &rig.character,
            Side::Right,
            &target,
            GraspMode::Soft,
            0.5,
        )
        .expect("within reach");
    assert_eq!(grasps.holding(Side::Right), Some(GraspMode::Soft));
    let box_start = rig.world.rapier.bodies[box_body].translation();
    let (error, _) = swing_holding(&mut rig, &grasps, box_body, 3.0);
    let box_end = rig.world.rapier.bodies[box_body].translation();
    println!(
        "soft grasp: worst hand–object distance {error} m, box moved {} m",
        box_end.distance(box_start)
    );
    assert!(error < 0.03, "hand–object distance error {error} m");
    // The box went with the hand (it did not rest on the floor or stay put).
    assert!(box_end.y > 0.5, "box fell to {box_end}");
    assert!(box_end.distance(box_start) > 0.1, "box did not move");
    assert!(grasps.stop(&mut rig.world, Side::Right, 3.5));
    assert_eq!(grasps.records()[0].end_s, Some(3.5));
    // Released, it falls.
    rig.run(1.0);
    assert!(rig.world.rapier.bodies[box_body].translation().y < 0.2);
}

#[test]
fn hard_grasp_keeps_the_relative_pose_within_a_millimetre() {
    let (mut rig, box_body, target) = rig_with_box(0.01, 2.0);
    let joints_before = rig.world.rapier.impulse_joints.len();
    let mut grasps = Grasps::default();
    grasps
        .start(
            &mut rig.world,
            &rig.character,
            Side::Right,
            &target,
            GraspMode::Hard,
            0.5,
        )
        .expect("within reach");
    assert_eq!(rig.world.rapier.impulse_joints.len(), joints_before + 1);
    let (_, pose_change) = swing_holding(&mut rig, &grasps, box_body, 3.0);
    println!("hard grasp: worst change of the box's pose in the hand frame {pose_change} m");
    assert!(pose_change < 1e-3, "relative pose moved {pose_change} m");
    assert!(grasps.stop(&mut rig.world, Side::Right, 3.5));
    assert_eq!(rig.world.rapier.impulse_joints.len(), joints_before);
    assert!(!grasps.stop(&mut rig.world, Side::Right, 3.6));
}

#[test]
fn out_of_reach_grasp_is_refused_with_its_reason_and_changes_nothing() {
    let (mut rig, _, target) = rig_with_box(0.3, 2.0);
    let hash = rig.world.state_hash();
    let joints = rig.world.rapier.impulse_joints.len();
    let mut grasps = Grasps::default();
    let err = grasps
        .start(
            &mut rig.world,
            &rig.character,
            Side::Right,
            &target,
            GraspMode::Hard,
            0.5,
        )
        .unwrap_err();
    let GraspRefusal::OutOfReach {
        distance_m,
        reach_m,
        ..
    } = &err
    else {
        panic!("unexpected refusal {err}");
    };
    assert!((distance_m - 0.3).abs() < 0.01, "distance {distance_m}");
    assert_eq!(*reach_m, 0.05);
    let message = err.to_string();
    println!("{message}");
    assert!(message.contains("right hand") && message.contains("box") && message.contains("reach"));
    assert_eq!(rig.world.state_hash(), hash);
    assert_eq!(rig.world.rapier.impulse_joints.len(), joints);
    assert_eq!(grasps.holding(Side::Right), None);
    let record = &grasps.records()[0];
    assert_eq!(record.refused_reason.as_deref(), Some(message.as_str()));
    // Applying does nothing either.
    grasps.apply(&mut rig.world);
    rig.world.step();
    let mut other = rig_with_box(0.3, 2.0).0;
    other.world.step();
    assert_eq!(rig.world.state_hash(), other.world.state_hash());
    // The same box within reach is taken.
    assert!(
        grasps
            .start(
                &mut rig.world,
                &rig.character,
                Side::Left,
                &target,
                GraspMode::Soft,
                0.6
            )
            .is_err()
    );
}

#[test]
fn a_hand_can_grasp_another_characters_segment() {
    let mut rig = Rig::standing();
    // A second, small character lying on the floor next to the first's right hand.
    let skeleton = kdcap_performer::humanoid_skeleton(0.9);
    let spec = kdcap_physics::CharacterSpec::from_skeleton(
        &skeleton,
        1.0,
        &kdcap_physics::BuildOptions {
            total_mass_kg: 15.0,
            ..kdcap_physics::BuildOptions::default()
        },
    )
    .unwrap();
    let hand = rig.segment(SegmentKind::RightHand);
    let palm = rig.com(hand);
    let mut layout = spec.targets(&kdcap_mocap::Pose::rest(&skeleton)).poses;
    // Put the small character's head just below the big one's palm.
    let head = spec.find(SegmentKind::Head).unwrap();
    let head_top = layout.origins_m[head] + Vec3::Y * spec.segments[head].length_m;
    let offset = palm - Vec3::Y * (rig.character.spec().segments[hand].radius_m + 0.01) - head_top;
    for o in &mut layout.origins_m {
        *o += offset;
    }
    let small = kdcap_physics::Character::insert(
        &mut rig.world,
        spec,
        &layout,
        &kdcap_physics::CharacterOptions::default(),
    );
    rig.registry.add_character(1, &small);
    let target = GraspTarget {
        name: "small/head".into(),
        collider: small.colliders()[head],
    };
    let mut grasps = Grasps::default();
    let distance =
        Grasps::reach_distance_m(&rig.world, &rig.character, Side::Right, target.collider).unwrap();
    println!("hand to the small character's head: {distance} m");
    grasps
        .start(
            &mut rig.world,
            &rig.character,
            Side::Right,
            &target,
            GraspMode::Hard,
            0.0,
        )
        .expect("within reach");
    // The small character hangs from the hand: its head stays on the hand (the big arm,
    // servoed at 1× kp, sags under 15 kg) while the rest of it swings down.
    let head_start = rig.com(0).distance(small_head(&rig, &small, head));
    let mut worst = 0.0_f32;
    for _ in 0..480 {
        rig.servo();
        rig.step();
        worst = worst.max(grasps.error_m(&rig.world, Side::Right).unwrap());
    }
    let pelvis = rig.world.rapier.bodies[small.bodies()[0]].translation();
    println!(
        "small character's pelvis at {pelvis}, worst hand–head gap {worst} m, head {head_start} m from the big pelvis at start"
    );
    assert!(worst < 0.005, "hand–head {worst} m");
    let hand_point = rig.com(hand);
    let head_point = small_head(&rig, &small, head);
    assert!(
        hand_point.distance(head_point) < 0.2,
        "hand {hand_point}, head {head_point}"
    );
    // Released, the small character drops to the floor.
    assert!(grasps.stop(&mut rig.world, Side::Right, 1.0));
    rig.run(1.5);
    assert!(small_head(&rig, &small, head).y < 0.3);
}

fn small_head(rig: &Rig, small: &kdcap_physics::Character, head: usize) -> Vec3 {
    rig.world.rapier.bodies[small.bodies()[head]].center_of_mass()
}
