//! The boxes of the feet, toes and chest on real skeletons (the shared CMU clips, both unit
//! scales) and the stand-in's: soles level under the feet of the rest pose, feet as broad and
//! long as the body's proportions say, a chest that reaches the shoulders.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

use glam::{Quat, Vec3};
use kdcap_mocap::{Pose, Skeleton, UnitScale, read_bvh_file};
use kdcap_physics::{BuildOptions, CharacterSpec, SegmentKind, SegmentShape, SegmentSpec};
use kdcap_testkit::testdata;

/// Every skeleton to check, with its metres per unit and the pose it stands in.
fn skeletons() -> Vec<(String, Skeleton, f32, Pose)> {
    let standin = kdcap_performer::humanoid_skeleton(1.75);
    let rest = Pose::rest(&standin);
    let mut out = vec![("stand-in".to_owned(), standin, 1.0, rest)];
    for path in testdata::shared_data_files("mocap/cmu", ".bvh").unwrap_or_default() {
        let clip = read_bvh_file(&path).unwrap();
        let unit = UnitScale::detect(clip.skeleton()).metres_per_unit as f32;
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        out.push((name, clip.skeleton().clone(), unit, clip.pose(0)));
    }
    out
}

fn build(skeleton: &Skeleton, unit: f32, standing: &Pose, boxes: bool) -> CharacterSpec {
    let options = BuildOptions {
        standing_pose: Some(standing.clone()),
        boxes,
        ..BuildOptions::default()
    };
    CharacterSpec::from_skeleton(skeleton, unit, &options).unwrap()
}

fn half_extents(seg: &SegmentSpec) -> Vec3 {
    match seg.shape {
        SegmentShape::Box { half_extents_m, .. } => half_extents_m,
        SegmentShape::Capsule => panic!("{} is a capsule", seg.kind),
    }
}

/// Distance from `point` (world) to segment `s`'s box posed at (`origin`, `rotation`).
fn distance_to_box(seg: &SegmentSpec, origin: Vec3, rotation: Quat, point: Vec3) -> f32 {
    let to_world = rotation * seg.shape_in_body();
    let centre = origin + rotation * seg.com_in_body_m;
    let local = to_world.inverse() * (point - centre);
    (local.abs() - half_extents(seg)).max(Vec3::ZERO).length()
}

#[test]
fn feet_stand_on_level_soles_as_broad_and_long_as_a_foot() {
    for (name, skeleton, unit, standing) in skeletons() {
        let spec = build(&skeleton, unit, &standing, true);
        // These feet run heel to toe in the rest pose, so their soles are laid there whatever
        // the first frame (131_01's left heel is 3 cm up in it).
        let posed = spec.targets(&Pose::rest(&skeleton)).poses;
        let height = spec.height_m;
        for kind in [
            SegmentKind::LeftFoot,
            SegmentKind::RightFoot,
            SegmentKind::LeftToe,
            SegmentKind::RightToe,
        ] {
            let s = spec.find(kind).unwrap();
            let seg = &spec.segments[s];
            let extents = half_extents(seg);
            // Drillis & Contini's foot breadth, 0.055 H.
            assert!(
                (2.0 * extents.x / height - 0.055).abs() < 1e-3,
                "{name} {kind}: breadth {}",
                2.0 * extents.x
            );
            // The sole is level in the rest pose.
            let up = posed.rotations[s] * seg.shape_in_body() * Vec3::Y;
            assert!(
                up.angle_between(Vec3::Y).to_degrees() < 0.5,
                "{name} {kind}: sole tilted {:.2}°",
                up.angle_between(Vec3::Y).to_degrees()
            );
        }
        // Heel to ball and ball to toe tip together: at least 0.1 H (a foot is 0.152 H).
        let length: f32 = [SegmentKind::LeftFoot, SegmentKind::LeftToe]
            .iter()
            .map(|k| 2.0 * half_extents(&spec.segments[spec.find(*k).unwrap()]).z)
            .sum();
        assert!(length > 0.1 * height, "{name}: foot length {length}");
        // The toes' sole is level with the foot's.
        let lowest = |k: SegmentKind| {
            let s = spec.find(k).unwrap();
            spec.segments[s].lowest_point_y_m(posed.origins_m[s], posed.rotations[s])
        };
        let step = (lowest(SegmentKind::LeftFoot) - lowest(SegmentKind::LeftToe)).abs();
        assert!(step < 0.005, "{name}: toe sole {step} m off the foot's");
    }
}

#[test]
fn the_chest_reaches_the_shoulders() {
    for (name, skeleton, unit, standing) in skeletons() {
        let rest = Pose::rest(&skeleton);
        let spec = build(&skeleton, unit, &standing, true);
        let capsules = build(&skeleton, unit, &standing, false);
        let chest = spec.find(SegmentKind::Chest).unwrap();
        let layout = &spec.reference_layout;
        let world = rest.forward_kinematics(&skeleton);
        for arm in [SegmentKind::LeftUpperArm, SegmentKind::RightUpperArm] {
            let shoulder =
                world.positions[spec.segments[spec.find(arm).unwrap()].start_joint] * unit;
            let gap = distance_to_box(
                &spec.segments[chest],
                layout.origins_m[chest],
                layout.rotations[chest],
                shoulder,
            );
            // The capsule's surface, for the record.
            let seg = &capsules.segments[chest];
            let a = layout.origins_m[chest]
                + layout.rotations[chest]
                    * (seg.com_in_body_m
                        + seg.capsule_in_body * Vec3::Y * seg.capsule_half_height_m);
            let b = layout.origins_m[chest]
                + layout.rotations[chest]
                    * (seg.com_in_body_m
                        - seg.capsule_in_body * Vec3::Y * seg.capsule_half_height_m);
            let t = ((shoulder - b).dot(a - b) / (a - b).length_squared()).clamp(0.0, 1.0);
            let capsule_gap = (shoulder - (b + (a - b) * t)).length() - seg.radius_m;
            // Between the surfaces: the upper arm's capsule ends an arm radius around the joint.
            let arm_radius = spec.segments[spec.find(arm).unwrap()].radius_m;
            let (gap, capsule_gap) = (gap - arm_radius, capsule_gap - arm_radius);
            println!(
                "{name} {arm}: {gap:.4} m between the upper arm and the chest box, \
                 {capsule_gap:.4} m to the chest capsule"
            );
            assert!(gap < 0.01, "{name} {arm}: {gap} m between arm and chest");
        }
    }
}
