//! Balance on the stand-in character: standing still has a support polygon like the feet's
//! footprint with the centre of mass inside; pushed over, the margin turns negative before
//! the fall.

mod support;

use glam::{Vec2, Vec3};
use kdcap_contact::{ColliderOwner, convex_hull_into, polygon_area};
use kdcap_physics::SegmentKind;
use support::Rig;

/// The footprint of the feet as geometry gives it: the corners of the foot and toe boxes'
/// inner (unrounded) boxes that rest on the floor (within 2 mm of it, less the rounding),
/// projected onto it, and their hull.
fn feet_footprint(rig: &Rig) -> (Vec<Vec2>, f32) {
    let mut points = Vec::new();
    let poses = rig.character.poses(&rig.world);
    for kind in [
        SegmentKind::LeftFoot,
        SegmentKind::LeftToe,
        SegmentKind::RightFoot,
        SegmentKind::RightToe,
    ] {
        let Some(s) = rig.character.spec().find(kind) else {
            continue;
        };
        let seg = &rig.character.spec().segments[s];
        let (inner, border) = seg.shape.rounded_box().expect("feet and toes are boxes");
        let to_body = seg.shape_in_body();
        for i in 0..8 {
            let sign = |bit: u32| if i & (1 << bit) == 0 { -1.0 } else { 1.0 };
            let corner = inner * Vec3::new(sign(0), sign(1), sign(2));
            let world =
                poses.origins_m[s] + poses.rotations[s] * (seg.com_in_body_m + to_body * corner);
            if world.y - border < 0.002 {
                points.push(Vec2::new(world.x, world.z));
            }
        }
    }
    let mut hull = Vec::new();
    convex_hull_into(&mut points, &mut hull);
    let area = polygon_area(&hull);
    (hull, area)
}

/// Stands 1 s, then 1 s more reading the support area and margin every step; checks that
/// only the feet touch, and only the ground.
fn stand_still() -> (Rig, Vec<f32>, Vec<f32>, f32) {
    let mut rig = Rig::standing();
    rig.run(1.0);
    let (footprint, footprint_area) = feet_footprint(&rig);
    println!("footprint {footprint:?}, area {footprint_area} m²");
    assert!(footprint_area > 0.005, "feet footprint {footprint_area} m²");
    let mut areas = Vec::new();
    let mut margins = Vec::new();
    for _ in 0..480 {
        rig.servo();
        rig.step();
        // Only the feet (and toes) touch, and only the ground.
        for (s, p) in rig.readout.points() {
            let kind = rig.character.spec().segments[s].kind;
            assert!(
                matches!(
                    kind,
                    SegmentKind::LeftFoot
                        | SegmentKind::RightFoot
                        | SegmentKind::LeftToe
                        | SegmentKind::RightToe
                ),
                "{kind:?} touches"
            );
            assert_eq!(p.other, ColliderOwner::Ground);
            assert!(p.normal.y > 0.99, "normal {}", p.normal);
        }
        areas.push(rig.balance.support_area_m2);
        margins.push(rig.balance.margin_m.expect("feet support"));
    }
    (rig, areas, margins, footprint_area)
}

#[test]
fn standing_still_support_polygon_matches_the_feet() {
    let (rig, mut areas, _, footprint_area) = stand_still();
    areas.sort_by(f32::total_cmp);
    let median_area = areas[areas.len() / 2];
    println!(
        "support area median {median_area} m² (footprint {footprint_area}), polygon {:?}",
        rig.balance.support_polygon
    );
    assert!(
        (median_area - footprint_area).abs() <= 0.25 * footprint_area,
        "support area {median_area} m² vs footprint {footprint_area} m²"
    );
    // The vertical ground reaction carries the body's weight (impulses over a step).
    let total: f32 = rig
        .readout
        .points()
        .map(|(_, p)| p.force_n(rig.readout.dt_s).y)
        .sum();
    let weight = rig.character.spec().total_mass_kg as f32 * 9.81;
    // Under the KD servos the kinematic forces carry most of the weight; the floor pushes up.
    println!("ground reaction {total} N, weight {weight} N");
    assert!(total > 0.0 && total < 1.5 * weight, "reaction {total} N");
}

#[test]
fn standing_still_com_projection_is_inside_with_a_positive_margin() {
    let (rig, _, margins, _) = stand_still();
    let min_margin = margins.iter().copied().fold(f32::INFINITY, f32::min);
    println!("min margin {min_margin} m, COM {}", rig.balance.com_m);
    assert!(min_margin > 0.0, "margin {min_margin} m");
    assert!(!rig.balance.com_outside());
}

#[test]
fn pushed_until_it_topples_the_margin_turns_negative_before_the_fall() {
    // Upright on its feet (heel to toe) with the KD servos, then a stiff statue under the
    // joint servo alone (the kinematic forces that hold it up switched off), pushed forward
    // on the chest for 0.4 s. (The statue cannot stand for long on the joint servo alone:
    // unpushed, it sinks and tips over backward after about 1.2 s; the push topples it forward
    // sooner.)
    let mut rig = Rig::standing();
    rig.run(0.5);
    let settled = rig.balance.margin_m.expect("feet support");
    println!(
        "upright: margin {settled} m, polygon {:?}, COM {}",
        rig.balance.support_polygon, rig.balance.com_m
    );
    assert!(settled > 0.02, "upright margin {settled} m");
    let standing_pelvis = rig.com(0);
    rig.kinematic_weight.iter_mut().for_each(|w| *w = 0.0);
    let chest = rig.segment(SegmentKind::Chest);
    let dt = rig.world.dt_s();
    let mut first_outside = None;
    let mut fell_s = None;
    let mut t = 0.0_f32;
    while t < 4.0 && fell_s.is_none() {
        rig.servo();
        if t < 0.4 {
            let body = rig.character.bodies()[chest];
            rig.world.rapier.bodies[body].add_force(Vec3::Z * 120.0, true);
        }
        rig.step();
        t += dt;
        if first_outside.is_none() && rig.balance.com_outside() {
            let front = rig
                .balance
                .support_polygon
                .iter()
                .map(|p| p.y)
                .fold(f32::NEG_INFINITY, f32::max);
            println!(
                "margin {:?} at {t} s, COM z {} (front edge {front})",
                rig.balance.margin_m, rig.balance.com_ground_m.y
            );
            first_outside = Some((t, rig.balance.com_ground_m.y - front));
        }
        if rig.com(0).y < 0.5 * standing_pelvis.y {
            fell_s = Some(t);
        }
    }
    println!("outside at {first_outside:?}, fell at {fell_s:?} s");
    let fell = fell_s.expect("the push topples it");
    let (outside, beyond_front) = first_outside.expect("the margin turned negative");
    assert!(outside < fell, "outside at {outside} s, fell at {fell} s");
    // Out over the toes, and down in the direction of the push.
    assert!(
        beyond_front > 0.0,
        "COM {beyond_front} m beyond the front edge"
    );
    assert!(
        rig.com(0).z - standing_pelvis.z > 0.3,
        "fell toward {}",
        rig.com(0)
    );
}
