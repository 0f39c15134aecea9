//! Support-aware multipliers: a hand planted on a wall-like box while the feet lose their
//! support (the floor gives way and the performance's legs drop) holds the body up with the
//! option on, where the fixed leg multipliers drag it down with the option off.

mod support;

use glam::Vec3;
use kdcap_contact::{SupportMultiplierSettings, SupportMultipliers};
use kdcap_physics::SegmentKind;
use support::Rig;

struct Outcome {
    pelvis_end_m: f32,
    hand_drift_m: f32,
    hand_multiplier: f32,
    foot_multiplier: f32,
    hand_on_wall_at_end: bool,
}

fn hang_on_the_wall(enabled: bool) -> Outcome {
    let mut rig = Rig::standing();
    let hand = rig.segment(SegmentKind::RightHand);
    let radius = rig.character.spec().segments[hand].radius_m;
    // A wall in front of the hand (the arm held out sideways), its face along the hand from
    // the wrist outward, touching the hand's front side: the palm is planted along its length,
    // not balanced on its fingertip (a point the hand would pivot about).
    let wrist = rig.character.poses(&rig.world).origins_m[hand];
    let seg = &rig.character.spec().segments[hand];
    let rotation = rig.character.poses(&rig.world).rotations[hand] * seg.capsule_in_body;
    let along = (rotation * Vec3::Y).reject_from(Vec3::Z).normalize();
    let half = Vec3::new(0.1, 0.35, 0.6);
    let wall_centre = wrist + along * half.y + Vec3::Z * (radius + half.x - 0.002);
    let wall_rotation =
        glam::Quat::from_mat3(&glam::Mat3::from_cols(Vec3::Z, along, Vec3::Z.cross(along)));
    rig.add_fixed_box("wall", wall_centre, wall_rotation, half);
    let settings = SupportMultiplierSettings {
        enabled,
        ..SupportMultiplierSettings::default()
    };
    let mut multipliers =
        SupportMultipliers::new(rig.character.spec(), 0, settings, &rig.multipliers);
    let dt = rig.world.dt_s();
    let step = |rig: &mut Rig, m: &mut SupportMultipliers| {
        if m.settings.enabled {
            rig.multipliers.copy_from_slice(m.values());
        }
        rig.servo();
        rig.step();
        m.update(&rig.world, &rig.readout, dt);
    };
    for _ in 0..240 {
        step(&mut rig, &mut multipliers);
    }
    assert!(
        rig.readout.segments[hand].iter().any(|p| p.normal.z < -0.9),
        "the hand touches the wall"
    );
    let planted = rig.com(hand);
    // The floor gives way and the performance's legs drop 0.3 m.
    let (_, ground) = rig.world.ground().expect("ground");
    rig.world.rapier.colliders[ground].set_sensor(true);
    let legs: Vec<usize> = rig
        .character
        .spec()
        .segments
        .iter()
        .enumerate()
        .filter(|(_, s)| {
            matches!(
                s.kind,
                SegmentKind::LeftThigh
                    | SegmentKind::LeftShin
                    | SegmentKind::LeftFoot
                    | SegmentKind::LeftToe
                    | SegmentKind::RightThigh
                    | SegmentKind::RightShin
                    | SegmentKind::RightFoot
                    | SegmentKind::RightToe
            )
        })
        .map(|(i, _)| i)
        .collect();
    for &s in &legs {
        rig.targets.com_m[s] -= Vec3::Y * 0.3;
    }
    let mut drift = 0.0_f32;
    for _ in 0..720 {
        step(&mut rig, &mut multipliers);
        drift = drift.max(rig.com(hand).distance(planted));
    }
    let foot = rig.segment(SegmentKind::LeftFoot);
    let wall = rig.registry.object_collider("wall").expect("wall");
    let hand_on_wall_at_end = rig.readout.segments[hand]
        .iter()
        .any(|p| p.other_collider == wall);
    Outcome {
        hand_on_wall_at_end,
        pelvis_end_m: rig.com(0).y,
        hand_drift_m: drift,
        hand_multiplier: rig.multipliers[hand],
        foot_multiplier: rig.multipliers[foot],
    }
}

#[test]
fn hand_on_a_wall_holds_the_body_with_support_aware_multipliers() {
    let on = hang_on_the_wall(true);
    let off = hang_on_the_wall(false);
    for (name, r) in [("on", &on), ("off", &off)] {
        println!(
            "support-aware {name}: pelvis at {:.3} m, hand drift {:.4} m, hand on the wall at the end {}, hand ×{}, foot ×{}",
            r.pelvis_end_m,
            r.hand_drift_m,
            r.hand_on_wall_at_end,
            r.hand_multiplier,
            r.foot_multiplier
        );
    }
    assert_eq!(on.hand_multiplier, 125.0);
    assert_eq!(on.foot_multiplier, 1.0);
    assert!(
        on.pelvis_end_m > off.pelvis_end_m,
        "pelvis on {} vs off {}",
        on.pelvis_end_m,
        off.pelvis_end_m
    );
    // Planted: still on the wall, within 5 cm of where it was planted.
    assert!(on.hand_on_wall_at_end, "the hand left the wall");
    assert!(on.hand_drift_m < 0.05, "hand drifted {} m", on.hand_drift_m);
}

#[test]
fn a_hand_that_hits_a_ball_gets_no_support_multiplier() {
    let mut rig = Rig::standing();
    let settings = SupportMultiplierSettings {
        enabled: true,
        ..SupportMultiplierSettings::default()
    };
    let mut multipliers =
        SupportMultipliers::new(rig.character.spec(), 0, settings, &rig.multipliers);
    let hand = rig.segment(SegmentKind::RightHand);
    let foot = rig.segment(SegmentKind::LeftFoot);
    let dt = rig.world.dt_s();
    // A 0.5 kg ball at 8 m/s into the hand.
    let start = rig.com(hand) + Vec3::Z * 0.3;
    let rapier = &mut rig.world.rapier;
    let ball = rapier.bodies.insert(
        rapier3d::prelude::RigidBodyBuilder::dynamic()
            .translation(start)
            .linvel(Vec3::NEG_Z * 8.0)
            .ccd_enabled(true),
    );
    rapier.colliders.insert_with_parent(
        rapier3d::prelude::ColliderBuilder::ball(0.05).density(950.0),
        ball,
        &mut rapier.bodies,
    );
    let mut touched = false;
    let mut hand_max = 0.0_f32;
    for _ in 0..240 {
        rig.multipliers.copy_from_slice(multipliers.values());
        rig.servo();
        rig.step();
        multipliers.update(&rig.world, &rig.readout, dt);
        touched |= !rig.readout.segments[hand].is_empty();
        hand_max = hand_max.max(multipliers.values()[hand]);
    }
    println!(
        "hand struck by a ball: hand ×{hand_max} at most, standing foot ×{}",
        multipliers.values()[foot]
    );
    assert!(touched, "the ball missed the hand");
    assert_eq!(hand_max, 1.0);
    assert_eq!(
        multipliers.values()[foot],
        125.0,
        "the standing foot bears support"
    );
}
