//! [`CharacterSpec::from_skeleton`]: segments, merged joints, geometry, mass and inertia.

use std::collections::BTreeMap;

use glam::{Quat, Vec3};
use kdcap_mocap::{Pose, Skeleton, WorldPose};

use crate::mapping::detect_start_joints;
use crate::shapes::{SegmentShape, WorldBox, box_inertia, chest_box, foot_box, toe_box};
use crate::spec::{BuildError, BuildOptions, CharacterSpec, SegmentSpec};
use crate::{SegmentKind, SegmentPoses};

/// Bones shorter than this are degenerate, metres.
const MIN_LENGTH_M: f32 = 1e-4;

fn positive(name: &'static str, value: f64) -> Result<(), BuildError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(BuildError::InvalidParameter { name, value })
    }
}

pub(crate) fn build(
    skeleton: &Skeleton,
    unit_scale_m: f32,
    options: &BuildOptions,
) -> Result<CharacterSpec, BuildError> {
    positive("unit scale (m per unit)", f64::from(unit_scale_m))?;
    positive("scale", f64::from(options.scale))?;
    positive("total mass (kg)", options.total_mass_kg)?;
    let detected = detect_start_joints(skeleton, options.mapping.as_ref());
    let (mut starts, missing, unknown) = (detected.found, detected.missing, detected.unknown);
    if let Some((segment, joint)) = unknown.into_iter().next() {
        return Err(BuildError::UnknownJoint { segment, joint });
    }
    if !missing.is_empty() {
        return Err(BuildError::MissingSegments { missing });
    }
    let with_toes = options.with_toes
        && starts.contains_key(&SegmentKind::LeftToe)
        && starts.contains_key(&SegmentKind::RightToe);
    if !with_toes {
        starts.remove(&SegmentKind::LeftToe);
        starts.remove(&SegmentKind::RightToe);
    }
    let metres_per_unit = unit_scale_m * options.scale;
    let rest = Pose::rest(skeleton);
    let reference = match &options.reference_pose {
        Some(pose) => {
            let n = skeleton.joint_count();
            if pose.translations.len() != n || pose.rotations.len() != n || !pose.is_finite() {
                return Err(BuildError::BadReferencePose {
                    expected: n,
                    got: pose.rotations.len(),
                });
            }
            pose
        }
        None => &rest,
    };
    let mut world = reference.forward_kinematics(skeleton);
    for p in &mut world.positions {
        *p *= metres_per_unit;
    }
    let height_m = standing_height(skeleton, &rest) * metres_per_unit;

    let kinds: Vec<SegmentKind> = SegmentKind::ALL
        .into_iter()
        .filter(|k| starts.contains_key(k))
        .collect();
    let index_of: BTreeMap<SegmentKind, usize> =
        kinds.iter().enumerate().map(|(i, k)| (*k, i)).collect();
    let owner = owners(skeleton, &kinds, &starts);
    let parents = segment_parents(skeleton, &kinds, &starts, &owner, &index_of)?;

    let standing = standing_world(skeleton, options, metres_per_unit, &starts)?;
    // A foot whose reference pose runs heel to toe keeps it: a sample's foot pitch wavers by
    // ±10° while it stands, and a clip's first frame often catches a heel up (CMU 131_01's
    // left heel is 3 cm up in it; laid there, the CMU clips' median support area was 0.00005
    // m², laid in the rest pose 0.009–0.013 m²). Only a foot without one (its far point
    // not ahead of and below the ankle, such as MocapBank's ankle site straight down) is
    // laid in `standing`.
    let reference_sole = [SegmentKind::LeftFoot, SegmentKind::RightFoot].map(|kind| {
        kinds
            .iter()
            .position(|k| *k == kind)
            .and_then(|s| {
                frame_and_bone(skeleton, &world, kind, s, &starts, &owner, metres_per_unit).ok()
            })
            .and_then(|(_, bone)| heel_to_toe_axis(kind, bone, height_m, with_toes))
            .is_some()
    });
    // The pose each segment's geometry is laid out in: the feet and toes stand in `standing`
    // where that foot is on the floor there and has no sole in the reference pose, everything
    // else in the reference pose.
    let layout_world = |kind: SegmentKind| -> &WorldPose {
        match (&standing, kind.side()) {
            (Some((pose, flat)), Some(side)) if kind.is_foot() => {
                let side = usize::from(side == crate::Side::Right);
                if flat[side] && !reference_sole[side] {
                    pose
                } else {
                    &world
                }
            }
            _ => &world,
        }
    };
    let mut frame_joints = Vec::with_capacity(kinds.len());
    let mut bones = Vec::with_capacity(kinds.len());
    let mut soles = Vec::with_capacity(kinds.len());
    for (s, &kind) in kinds.iter().enumerate() {
        let posed = layout_world(kind);
        let (frame, bone) =
            frame_and_bone(skeleton, posed, kind, s, &starts, &owner, metres_per_unit)?;
        frame_joints.push(frame);
        let sole = matches!(kind, SegmentKind::LeftFoot | SegmentKind::RightFoot)
            .then(|| {
                heel_to_toe_axis(kind, bone, height_m, with_toes).or_else(|| {
                    proportional_sole(kind, bone[0], bone[1], facing(posed, &starts)?, height_m)
                })
            })
            .flatten();
        soles.push(sole.is_some());
        bones.push(sole.unwrap_or(bone));
    }

    let boxes = if options.boxes {
        segment_boxes(&kinds, &bones, &soles, &world, &starts, height_m)
    } else {
        vec![None; kinds.len()]
    };

    let total_mass_kg = options.total_mass_kg * f64::from(options.scale).powi(3);
    let mut layout = SegmentPoses::default();
    let mut segments = Vec::with_capacity(kinds.len());
    for (s, &kind) in kinds.iter().enumerate() {
        let start = starts[&kind];
        let frame = frame_joints[s];
        let origin = world.positions[start];
        let rotation = world.rotations[frame];
        layout.origins_m.push(origin);
        layout.rotations.push(rotation);
        let posed = layout_world(kind);
        let (posed_origin, posed_rotation) = (posed.positions[start], posed.rotations[frame]);
        let to_body = |p: Vec3| posed_rotation.inverse() * (p - posed_origin);
        let bone = [to_body(bones[s][0]), to_body(bones[s][1])];
        let length_m = bone[0].distance(bone[1]);
        let driving_joints = driving_joints(skeleton, parents[s].map(|p| frame_joints[p]), frame);
        let anchor_in_parent_m = match parents[s] {
            Some(p) => layout.rotations[p].inverse() * (origin - layout.origins_m[p]),
            None => Vec3::ZERO,
        };
        let mass_kg = kind.de_leva_mass_fraction(with_toes) * total_mass_kg;
        let geometry = capsule(kind, bone, length_m, height_m, soles[s]);
        let (com_in_body_m, shape, principal_inertia_kg_m2) = match boxes[s] {
            Some(b) => (
                to_body(b.centre),
                SegmentShape::Box {
                    half_extents_m: b.half_extents,
                    rotation: (posed_rotation.inverse() * b.rotation).normalize(),
                },
                box_inertia(mass_kg, b.half_extents),
            ),
            None => (
                (bone[0] + bone[1]) * 0.5,
                SegmentShape::Capsule,
                capsule_inertia(mass_kg, geometry.half_height_m, geometry.radius_m),
            ),
        };
        segments.push(SegmentSpec {
            kind,
            parent: parents[s],
            start_joint: start,
            frame_joint: frame,
            driving_joints,
            merged_joints: (0..skeleton.joint_count())
                .filter(|&j| owner[j] == Some(s))
                .collect(),
            anchor_in_parent_m,
            com_in_body_m,
            bone_in_body_m: bone,
            length_m,
            radius_m: geometry.radius_m,
            capsule_half_height_m: geometry.half_height_m,
            capsule_in_body: geometry.rotation,
            shape,
            mass_kg,
            principal_inertia_kg_m2,
        });
    }
    Ok(CharacterSpec {
        total_mass_kg: segments.iter().map(|s| s.mass_kg).sum(),
        segments,
        metres_per_unit,
        scale: options.scale,
        height_m,
        skeleton: skeleton.clone(),
        reference_layout: layout,
    })
}

/// Where the feet stand flat on the floor: `options.standing_pose` in world metres, with
/// whether each foot (left, right) is down in it (its far point within 3 % of the height of
/// the lower one's); `None` without a standing pose.
fn standing_world(
    skeleton: &Skeleton,
    options: &BuildOptions,
    metres_per_unit: f32,
    starts: &BTreeMap<SegmentKind, usize>,
) -> Result<Option<(WorldPose, [bool; 2])>, BuildError> {
    let Some(pose) = &options.standing_pose else {
        return Ok(None);
    };
    let n = skeleton.joint_count();
    if pose.translations.len() != n || pose.rotations.len() != n || !pose.is_finite() {
        return Err(BuildError::BadReferencePose {
            expected: n,
            got: pose.rotations.len(),
        });
    }
    let mut world = pose.forward_kinematics(skeleton);
    for p in &mut world.positions {
        *p *= metres_per_unit;
    }
    let height = standing_height(skeleton, &Pose::rest(skeleton)) * metres_per_unit;
    // The lowest joint riding on each side's foot or toe.
    let lowest = [
        [SegmentKind::LeftFoot, SegmentKind::LeftToe],
        [SegmentKind::RightFoot, SegmentKind::RightToe],
    ]
    .map(|kinds| {
        kinds
            .iter()
            .filter_map(|k| starts.get(k))
            .flat_map(|&j| (j..n).filter(move |&d| d == j || is_below(skeleton, d, j)))
            .map(|j| world.positions[j].y)
            .fold(f32::INFINITY, f32::min)
    });
    let floor = lowest[0].min(lowest[1]);
    let flat = lowest.map(|y| y.is_finite() && y - floor <= 0.03 * height);
    Ok(Some((world, flat)))
}

/// Whether joint `j` lies below `ancestor` in the hierarchy.
fn is_below(skeleton: &Skeleton, j: usize, ancestor: usize) -> bool {
    let mut p = skeleton.joints[j].parent;
    while let Some(q) = p {
        if q == ancestor {
            return true;
        }
        p = skeleton.joints[q].parent;
    }
    false
}

/// The boxes of the feet (those with a heel-to-toe sole), of their toes (level with the
/// sole) and of the chest (as wide as the shoulders), in the reference pose's world; `None`
/// for every segment that keeps its capsule.
fn segment_boxes(
    kinds: &[SegmentKind],
    bones: &[[Vec3; 2]],
    soles: &[bool],
    world: &WorldPose,
    starts: &BTreeMap<SegmentKind, usize>,
    height_m: f32,
) -> Vec<Option<WorldBox>> {
    let mut boxes: Vec<Option<WorldBox>> = vec![None; kinds.len()];
    let index = |kind: SegmentKind| kinds.iter().position(|k| *k == kind);
    for (foot, toe) in [
        (SegmentKind::LeftFoot, SegmentKind::LeftToe),
        (SegmentKind::RightFoot, SegmentKind::RightToe),
    ] {
        let Some(f) = index(foot).filter(|&f| soles[f]) else {
            continue;
        };
        let radius = foot.radius_fraction_of_height() * height_m;
        boxes[f] = foot_box(bones[f], radius, height_m);
        if let (Some(t), Some(sole)) = (index(toe), boxes[f]) {
            let sole_y = sole.centre.y - sole.half_extents.y;
            boxes[t] = toe_box(bones[t], sole_y, height_m);
        }
    }
    let shoulders = [SegmentKind::LeftUpperArm, SegmentKind::RightUpperArm]
        .map(|k| starts.get(&k).map(|&j| world.positions[j]));
    if let (Some(c), [Some(left), Some(right)]) = (index(SegmentKind::Chest), shoulders) {
        let radius = SegmentKind::Chest.radius_fraction_of_height() * height_m;
        let arm = SegmentKind::LeftUpperArm.radius_fraction_of_height() * height_m;
        boxes[c] = chest_box(bones[c], radius, [left, right], arm);
    }
    boxes
}

/// The joints from the deepest common ancestor of `parent_frame` and `frame` (exclusive; the
/// mocap root's parent for the root segment) down to `frame` (inclusive).
fn driving_joints(skeleton: &Skeleton, parent_frame: Option<usize>, frame: usize) -> Vec<usize> {
    let mut above_parent = vec![false; skeleton.joint_count()];
    let mut j = parent_frame;
    while let Some(p) = j {
        above_parent[p] = true;
        j = skeleton.joints[p].parent;
    }
    let mut path = vec![frame];
    let mut j = skeleton.joints[frame].parent;
    while let Some(p) = j {
        if above_parent[p] {
            break;
        }
        path.push(p);
        j = skeleton.joints[p].parent;
    }
    path.reverse();
    path
}

/// Vertical extent of the rest pose, joints and end sites, in skeleton units.
fn standing_height(skeleton: &Skeleton, rest: &Pose) -> f32 {
    let world = rest.forward_kinematics(skeleton);
    let mut lo = f32::INFINITY;
    let mut hi = f32::NEG_INFINITY;
    for (j, joint) in skeleton.joints.iter().enumerate() {
        let mut points = vec![world.positions[j]];
        if let Some(end) = joint.end_site {
            points.push(world.positions[j] + world.rotations[j] * end);
        }
        for p in points {
            lo = lo.min(p.y);
            hi = hi.max(p.y);
        }
    }
    (hi - lo).max(0.0)
}

/// The segment each mocap joint rides on: its nearest ancestor-or-self that starts a segment
/// (joints above the pelvis' start ride on the pelvis).
fn owners(
    skeleton: &Skeleton,
    kinds: &[SegmentKind],
    starts: &BTreeMap<SegmentKind, usize>,
) -> Vec<Option<usize>> {
    let mut owner: Vec<Option<usize>> = vec![None; skeleton.joint_count()];
    let start_of: BTreeMap<usize, usize> = kinds
        .iter()
        .enumerate()
        .map(|(s, k)| (starts[k], s))
        .collect();
    for j in 0..skeleton.joint_count() {
        owner[j] = match start_of.get(&j) {
            Some(&s) => Some(s),
            None => skeleton.joints[j].parent.and_then(|p| owner[p]),
        };
    }
    for o in &mut owner {
        if o.is_none() {
            *o = Some(0);
        }
    }
    owner
}

fn segment_parents(
    skeleton: &Skeleton,
    kinds: &[SegmentKind],
    starts: &BTreeMap<SegmentKind, usize>,
    owner: &[Option<usize>],
    index_of: &BTreeMap<SegmentKind, usize>,
) -> Result<Vec<Option<usize>>, BuildError> {
    let mut parents = Vec::with_capacity(kinds.len());
    for &kind in kinds {
        let start = starts[&kind];
        let Some(expected) = kind.expected_parent() else {
            parents.push(None);
            continue;
        };
        let found = skeleton.joints[start].parent.and_then(|p| owner[p]);
        if found != index_of.get(&expected).copied() || found.is_none() {
            return Err(BuildError::UnexpectedParent {
                segment: kind,
                joint: skeleton.joints[start].name.clone(),
                expected,
                found: found.map_or_else(|| "none".to_owned(), |f| kinds[f].name().to_owned()),
            });
        }
        parents.push(found);
    }
    Ok(parents)
}

/// The frame joint and the bone's two world end points of segment `s`.
fn frame_and_bone(
    skeleton: &Skeleton,
    world: &WorldPose,
    kind: SegmentKind,
    s: usize,
    starts: &BTreeMap<SegmentKind, usize>,
    owner: &[Option<usize>],
    metres_per_unit: f32,
) -> Result<(usize, [Vec3; 2]), BuildError> {
    let start = starts[&kind];
    let degenerate = || BuildError::DegenerateSegment {
        segment: kind,
        joint: skeleton.joints[start].name.clone(),
    };
    let child_start = kind.primary_child().and_then(|c| starts.get(&c)).copied();
    let (frame, mut bone) = if let Some(c) = child_start {
        // The frame joint is where the segment branches to all its children: the deepest
        // common ancestor of their start joints' parents (CMU's chest: `Chest2`, which carries
        // both the neck and the collars).
        let child_parents: Vec<usize> = SegmentKind::ALL
            .iter()
            .filter(|k| k.expected_parent() == Some(kind))
            .filter_map(|k| starts.get(k))
            .filter_map(|&j| skeleton.joints[j].parent)
            .collect();
        (
            deepest_common_ancestor(skeleton, &child_parents).ok_or_else(degenerate)?,
            [world.positions[start], world.positions[c]],
        )
    } else {
        // An end segment: its bone runs to the farthest point that rides on it.
        let origin = world.positions[start];
        let mut best: Option<(f32, usize, Vec3)> = None;
        for (j, joint) in skeleton.joints.iter().enumerate() {
            if owner[j] != Some(s) {
                continue;
            }
            let mut candidates = Vec::with_capacity(2);
            if let (Some(p), true) = (joint.parent, j != start) {
                candidates.push((p, world.positions[j]));
            }
            if let Some(end) = joint.end_site {
                candidates.push((
                    j,
                    world.positions[j] + world.rotations[j] * (end * metres_per_unit),
                ));
            }
            for (frame, point) in candidates {
                let d = point.distance(origin);
                if best.is_none_or(|(bd, _, _)| d > bd) {
                    best = Some((d, frame, point));
                }
            }
        }
        let (_, frame, point) = best.ok_or_else(degenerate)?;
        (frame, [origin, point])
    };
    if kind == SegmentKind::Pelvis {
        // The pelvis' bone runs between the hip joints.
        if let (Some(l), Some(r)) = (
            starts.get(&SegmentKind::LeftThigh),
            starts.get(&SegmentKind::RightThigh),
        ) {
            bone = [world.positions[*l], world.positions[*r]];
        }
    }
    if bone[0].distance(bone[1]) < MIN_LENGTH_M {
        return Err(degenerate());
    }
    Ok((frame, bone))
}

/// The deepest joint that is an ancestor-or-self of every joint in `joints`.
fn deepest_common_ancestor(skeleton: &Skeleton, joints: &[usize]) -> Option<usize> {
    let is_below = |mut j: usize, ancestor: usize| loop {
        if j == ancestor {
            return true;
        }
        match skeleton.joints[j].parent {
            Some(p) => j = p,
            None => return false,
        }
    };
    let mut candidate = joints.first().copied();
    while let Some(c) = candidate {
        if joints.iter().all(|&j| is_below(j, c)) {
            return Some(c);
        }
        candidate = skeleton.joints[c].parent;
    }
    None
}

/// The capsule axis of a foot from heel to toe, world: both ends are the centres of its
/// rounded ends, so that its whole length rests on a floor under a flat foot.
///
/// `bone` runs from the ankle to the foot's far point (the toe joint, or without toes the
/// farthest point riding on the foot). Skeletons have no heel joint: the heel lies straight
/// behind the ankle's projection onto the sole, as far back as the ankle stands above the
/// far point (anthropometric tables give the ankle height and the ankle-to-heel distance as
/// nearly the same fraction of the standing height, 0.039 and 0.038). The axis runs at the
/// height where the foot's underside is level with the toe capsule's (or, without toes, with
/// the far point), and its rounded ends stop at the heel and at the far point. `None` where
/// the foot is not roughly horizontal in the reference pose (its far point not ahead of and
/// below the ankle): such a foot keeps a capsule along its bone.
fn heel_to_toe_axis(
    kind: SegmentKind,
    bone: [Vec3; 2],
    height_m: f32,
    with_toes: bool,
) -> Option<[Vec3; 2]> {
    let [ankle, far] = bone;
    let radius = kind.radius_fraction_of_height() * height_m;
    let toe_radius = if with_toes {
        SegmentKind::LeftToe.radius_fraction_of_height() * height_m
    } else {
        radius
    };
    let ahead = Vec3::new(far.x - ankle.x, 0.0, far.z - ankle.z);
    let reach = ahead.length();
    let ankle_height = ankle.y - far.y;
    if !(ankle_height > 0.0 && reach > ankle_height * 0.5) {
        return None;
    }
    let forward = ahead / reach;
    let axis_y = far.y - toe_radius + radius;
    let heel = Vec3::new(ankle.x, axis_y, ankle.z) - forward * ankle_height.min(reach);
    let front = Vec3::new(far.x, axis_y, far.z);
    let axis = [heel + forward * radius, front - forward * radius];
    ((axis[1] - axis[0]).dot(forward) > MIN_LENGTH_M * 10.0).then_some(axis)
}

/// Foot length (heel to toe tip) as a fraction of the standing height (Drillis & Contini
/// 1966, via Winter 2009, Fig. 4.1).
const FOOT_LENGTH_FRACTION: f32 = 0.152;
/// Ankle height above the floor with the foot flat, fraction of the standing height (same
/// table).
const ANKLE_HEIGHT_FRACTION: f32 = 0.039;
/// Where the ankle lies along the foot from the heel (the usual anatomical landmark).
const ANKLE_ALONG_FOOT: f32 = 0.25;

/// The direction the skeleton faces in the reference pose, horizontal: its left (right hip to
/// left hip) turned a quarter about the vertical. `None` without both hips.
fn facing(world: &WorldPose, starts: &BTreeMap<SegmentKind, usize>) -> Option<Vec3> {
    let left = world.positions[*starts.get(&SegmentKind::LeftThigh)?]
        - world.positions[*starts.get(&SegmentKind::RightThigh)?];
    let forward = left.cross(Vec3::Y);
    let horizontal = Vec3::new(forward.x, 0.0, forward.z);
    (horizontal.length() > MIN_LENGTH_M).then(|| horizontal.normalize())
}

/// The sole of a foot that has nothing ahead of its ankle (no toe joint, its far point below
/// it or missing: `MocapBank`'s `Ankle` ends in a site straight down): heel to toe tip along
/// `forward` from the body's proportions, the ankle a quarter of the foot from the heel, the
/// underside at the far point's height or the ankle height below the ankle, whichever is lower.
fn proportional_sole(
    kind: SegmentKind,
    ankle: Vec3,
    far: Vec3,
    forward: Vec3,
    height_m: f32,
) -> Option<[Vec3; 2]> {
    let radius = kind.radius_fraction_of_height() * height_m;
    let length = FOOT_LENGTH_FRACTION * height_m;
    let sole_y = far.y.min(ankle.y - ANKLE_HEIGHT_FRACTION * height_m);
    let centre = Vec3::new(ankle.x, sole_y + radius, ankle.z);
    let heel = centre - forward * (ANKLE_ALONG_FOOT * length);
    let tip = centre + forward * ((1.0 - ANKLE_ALONG_FOOT) * length);
    let axis = [heel + forward * radius, tip - forward * radius];
    ((axis[1] - axis[0]).length() > MIN_LENGTH_M * 10.0).then_some(axis)
}

struct CapsuleGeometry {
    radius_m: f32,
    half_height_m: f32,
    rotation: Quat,
}

/// The capsule of a segment: limbs and head span their bone exactly (rounded ends at the
/// joints); trunk capsules, and feet along their heel-to-toe axis (`sole`), have their
/// cylinder along the whole bone.
fn capsule(
    kind: SegmentKind,
    bone: [Vec3; 2],
    length_m: f32,
    height_m: f32,
    sole: bool,
) -> CapsuleGeometry {
    let table_radius = kind.radius_fraction_of_height() * height_m;
    let is_trunk = matches!(
        kind,
        SegmentKind::Pelvis | SegmentKind::Abdomen | SegmentKind::Chest
    );
    let (radius_m, half_height_m) = if is_trunk || sole {
        (table_radius, length_m * 0.5)
    } else {
        let r = table_radius.min(length_m * 0.5);
        (r, (length_m * 0.5 - r).max(0.0))
    };
    let axis = (bone[1] - bone[0]).normalize_or(Vec3::Y);
    CapsuleGeometry {
        radius_m,
        half_height_m,
        rotation: Quat::from_rotation_arc(Vec3::Y, axis),
    }
}

/// Principal moments of a solid capsule of uniform density along Y (cylinder of height
/// `2·half_height`, two hemispherical caps), about its centre: (transverse, axial, transverse).
pub(crate) fn capsule_inertia(mass_kg: f64, half_height_m: f32, radius_m: f32) -> Vec3 {
    let r = f64::from(radius_m);
    let h = 2.0 * f64::from(half_height_m);
    let v_cyl = std::f64::consts::PI * r * r * h;
    let v_ball = 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
    let m_cyl = mass_kg * v_cyl / (v_cyl + v_ball);
    let m_ball = mass_kg - m_cyl;
    let axial = m_cyl * r * r / 2.0 + m_ball * 2.0 / 5.0 * r * r;
    let transverse = m_cyl * (h * h / 12.0 + r * r / 4.0)
        + m_ball * (2.0 / 5.0 * r * r + h * h / 4.0 + 3.0 * h * r / 8.0);
    Vec3::new(transverse as f32, axial as f32, transverse as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn capsule_inertia_reduces_to_a_ball() {
        let i = capsule_inertia(2.0, 0.0, 0.5);
        let ball = 2.0 / 5.0 * 2.0 * 0.25;
        assert!((i - Vec3::splat(ball as f32)).abs().max_element() < 1e-6);
    }

    #[test]
    fn capsule_inertia_of_a_long_capsule_approaches_a_rod() {
        let i = capsule_inertia(1.0, 50.0, 0.01);
        let rod = 100.0_f32 * 100.0 / 12.0;
        assert!((i.x / rod - 1.0).abs() < 1e-3, "{} vs {rod}", i.x);
    }
}
