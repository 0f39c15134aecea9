//! Contact-driven blending: a 0.5 kg ball thrown at 8 m/s at the stand-in's forearm.

mod support;

use glam::Vec3;
use kdcap_contact::{ImpactSettings, ImpactSoftener};
use kdcap_physics::SegmentKind;
use rapier3d::prelude::{ColliderBuilder, RigidBodyBuilder};
use support::Rig;

struct Throw {
    normal_error_m: f32,
    peak_deviation_m: f32,
    error_after_recovery_m: f32,
    impacts: u64,
    min_weight: f32,
}

/// The arm's tracking error now: the largest |p̂ − p| of upper arm, forearm and hand.
fn arm_error(rig: &Rig, arm: &[usize]) -> f32 {
    arm.iter()
        .map(|s| rig.com(*s).distance(rig.targets.com_m[*s]))
        .fold(0.0, f32::max)
}

fn throw(enabled: bool) -> Throw {
    let mut rig = Rig::standing();
    let settings = ImpactSettings {
        enabled,
        ..ImpactSettings::default()
    };
    let mut softener = ImpactSoftener::new(rig.character.spec(), 0, settings);
    let arm = [
        rig.segment(SegmentKind::RightUpperArm),
        rig.segment(SegmentKind::RightForearm),
        rig.segment(SegmentKind::RightHand),
    ];
    let forearm = arm[1];
    let dt = rig.world.dt_s();
    let step = |rig: &mut Rig, softener: &mut ImpactSoftener| {
        rig.kinematic_weight.copy_from_slice(softener.weights());
        rig.servo();
        rig.step();
        softener.update(&rig.readout, dt);
    };
    // Settle, then measure the arm's normal tracking error for 0.5 s.
    for _ in 0..240 {
        step(&mut rig, &mut softener);
    }
    let mut normal = 0.0_f32;
    for _ in 0..240 {
        step(&mut rig, &mut softener);
        normal = normal.max(arm_error(&rig, &arm));
    }
    // The ball: 5 cm radius, 0.5 kg, 0.3 m in front of the forearm, 8 m/s at it.
    let target = rig.com(forearm);
    let start = target + Vec3::Z * 0.3;
    let rapier = &mut rig.world.rapier;
    let ball = rapier.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(start)
            .linvel(Vec3::NEG_Z * 8.0)
            .ccd_enabled(true),
    );
    let radius = 0.05_f32;
    let volume = 4.0 / 3.0 * std::f32::consts::PI * radius.powi(3);
    rapier.colliders.insert_with_parent(
        ColliderBuilder::ball(radius).density(0.5 / volume),
        ball,
        &mut rapier.bodies,
    );
    rig.registry.add_object(
        "ball",
        *rig.world.rapier.bodies[ball]
            .colliders()
            .first()
            .expect("the ball has a collider"),
    );
    let mut peak = 0.0_f32;
    let mut min_weight = 1.0_f32;
    let mut impact_at = None;
    let mut after_recovery = f32::NAN;
    let mut t = 0.0;
    while t < 1.5 {
        step(&mut rig, &mut softener);
        t += dt;
        let error = arm_error(&rig, &arm);
        peak = peak.max(error);
        min_weight = min_weight.min(softener.weights()[forearm]);
        if impact_at.is_none() && rig.readout.segment_impulse_n_s(forearm) > 0.0 {
            impact_at = Some(t);
        }
        if let Some(ti) = impact_at
            && after_recovery.is_nan()
            && t >= ti + settings.recovery_s
        {
            after_recovery = error;
        }
    }
    assert!(impact_at.is_some(), "the ball missed the forearm");
    Throw {
        normal_error_m: normal,
        peak_deviation_m: peak,
        error_after_recovery_m: after_recovery,
        impacts: softener.impacts(),
        min_weight,
    }
}

#[test]
fn softened_arm_gives_way_more_to_a_ball_and_recovers_in_time() {
    let on = throw(true);
    let off = throw(false);
    for (name, r) in [("on", &on), ("off", &off)] {
        println!(
            "blending {name}: normal arm error {:.4} m, peak deviation {:.4} m, after recovery {:.4} m, impacts {}, min weight {}",
            r.normal_error_m, r.peak_deviation_m, r.error_after_recovery_m, r.impacts, r.min_weight
        );
    }
    assert!(
        on.impacts >= 1 && off.impacts >= 1,
        "the ball's impact crossed the threshold"
    );
    assert!(on.min_weight < 0.2 && off.min_weight == 1.0);
    assert!(
        on.peak_deviation_m > off.peak_deviation_m,
        "on {} m vs off {} m",
        on.peak_deviation_m,
        off.peak_deviation_m
    );
    assert!(
        on.error_after_recovery_m <= 2.0 * on.normal_error_m,
        "after recovery {} m, normal {} m",
        on.error_after_recovery_m,
        on.normal_error_m
    );
}

#[test]
fn chains_soften_the_limb_or_the_body_above_the_feet() {
    let rig = Rig::standing();
    let softener = ImpactSoftener::new(rig.character.spec(), 0, ImpactSettings::default());
    let mut chain = softener
        .chain(rig.segment(SegmentKind::RightForearm))
        .to_vec();
    chain.sort_unstable();
    let mut arm = vec![
        rig.segment(SegmentKind::RightUpperArm),
        rig.segment(SegmentKind::RightForearm),
        rig.segment(SegmentKind::RightHand),
    ];
    arm.sort_unstable();
    assert_eq!(chain, arm);
    let mut trunk = softener.chain(0).to_vec();
    trunk.sort_unstable();
    let mut expected: Vec<usize> = rig
        .character
        .spec()
        .segments
        .iter()
        .enumerate()
        .filter(|(_, s)| {
            s.kind.side().is_none()
                || matches!(
                    s.kind,
                    SegmentKind::LeftThigh
                        | SegmentKind::RightThigh
                        | SegmentKind::LeftShin
                        | SegmentKind::RightShin
                )
        })
        .map(|(i, _)| i)
        .collect();
    expected.sort_unstable();
    assert_eq!(
        trunk, expected,
        "a trunk strike sways the body over its feet"
    );
}
