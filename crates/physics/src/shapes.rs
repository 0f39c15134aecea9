//! Segment collision shapes other than capsules: the boxes of the feet, toes and chest.
//!
//! A capsule foot touches a flat floor along one line, so a single stance has no support area
//! and the foot rolls sideways; a box with a flat sole stands on four corners. The chest's
//! capsule is only as wide as it is deep, which leaves a gap between the trunk and the arms; a
//! box as wide as the shoulders closes it. Every other segment keeps its capsule.

use glam::{Mat3, Quat, Vec3};

use crate::SegmentKind;

/// Foot breadth as a fraction of the standing height (Drillis & Contini 1966, via Winter
/// 2009, Fig. 4.1).
const FOOT_BREADTH_FRACTION: f32 = 0.055;

/// A segment's collision shape, centred on its centre of mass.
///
/// Boxes have rounded edges (30 % of the smallest half extent); their half extents are the
/// outer ones.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SegmentShape {
    /// The capsule of [`crate::SegmentSpec::radius_m`],
    /// [`crate::SegmentSpec::capsule_half_height_m`] and [`crate::SegmentSpec::capsule_in_body`].
    Capsule,
    /// A box (feet, toes, chest).
    Box {
        /// Half extents along the box's own axes, metres: x across the body, y up, z forward
        /// (in the reference pose).
        half_extents_m: Vec3,
        /// Rotation from the box's frame to the body frame.
        rotation: Quat,
    },
}

impl SegmentShape {
    /// A box as rapier's rounded box: the inner box's half extents and the rounding radius
    /// (the outer extents are `half_extents_m`); `None` for a capsule.
    pub fn rounded_box(&self) -> Option<(Vec3, f32)> {
        match self {
            Self::Box { half_extents_m, .. } => Some(rounded(*half_extents_m)),
            Self::Capsule => None,
        }
    }
}

/// A box in the world of the reference pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WorldBox {
    pub centre: Vec3,
    pub rotation: Quat,
    pub half_extents: Vec3,
}

impl WorldBox {
    /// A box with axes `x` (across), `y` (up) and `forward` orthonormalised from them.
    fn spanning(centre: Vec3, across: Vec3, up: Vec3, half_extents: Vec3) -> Option<Self> {
        let y = up.try_normalize()?;
        let x = (across - y * across.dot(y)).try_normalize()?;
        let z = x.cross(y);
        let rotation = Quat::from_mat3(&Mat3::from_cols(x, y, z)).normalize();
        (half_extents.min_element() > 1e-4).then_some(Self {
            centre,
            rotation,
            half_extents,
        })
    }
}

/// The box of a foot whose capsule axis runs heel to toe, level (`axis`, the capsule's two
/// end-ball centres, `radius` its radius): the capsule's own length and height, the sole flat
/// at its underside, as broad as a foot of a body `height_m` tall.
pub(crate) fn foot_box(axis: [Vec3; 2], radius: f32, height_m: f32) -> Option<WorldBox> {
    let along = axis[1] - axis[0];
    let forward = Vec3::new(along.x, 0.0, along.z).try_normalize()?;
    let length = along.length() + 2.0 * radius;
    let half_width = 0.5 * FOOT_BREADTH_FRACTION * height_m;
    WorldBox::spanning(
        (axis[0] + axis[1]) * 0.5,
        Vec3::Y.cross(forward),
        Vec3::Y,
        Vec3::new(half_width, radius, 0.5 * length),
    )
}

/// The box of a toe segment from the ball (`bone[0]`) to the toe tip (`bone[1]`), horizontal,
/// its underside level with the foot's sole (`sole_y`), a toe capsule's diameter thick and as
/// broad as the foot.
pub(crate) fn toe_box(bone: [Vec3; 2], sole_y: f32, height_m: f32) -> Option<WorldBox> {
    let ahead = Vec3::new(bone[1].x - bone[0].x, 0.0, bone[1].z - bone[0].z);
    let length = ahead.length();
    let forward = ahead.try_normalize()?;
    let half_height = SegmentKind::LeftToe.radius_fraction_of_height() * height_m;
    let half_width = 0.5 * FOOT_BREADTH_FRACTION * height_m;
    let start = Vec3::new(bone[0].x, sole_y + half_height, bone[0].z);
    WorldBox::spanning(
        start + forward * (0.5 * length),
        Vec3::Y.cross(forward),
        Vec3::Y,
        Vec3::new(half_width, half_height, 0.5 * length),
    )
}

/// The chest box: along the chest's bone (`bone`, from its joint to the neck) and as deep as
/// its capsule (`radius`), reaching the upper arms' capsules where they hang from the two
/// shoulder joints (`arm_radius` inside each), so the arms hang at its sides and a hand still
/// fits under an arm.
pub(crate) fn chest_box(
    bone: [Vec3; 2],
    radius: f32,
    shoulders: [Vec3; 2],
    arm_radius: f32,
) -> Option<WorldBox> {
    let up = bone[1] - bone[0];
    let across = shoulders[0] - shoulders[1];
    let axis = up.try_normalize()?;
    let half_width = 0.5 * (across - axis * across.dot(axis)).length() - arm_radius;
    WorldBox::spanning(
        (bone[0] + bone[1]) * 0.5,
        across,
        up,
        Vec3::new(half_width.max(radius), 0.5 * up.length(), radius),
    )
}

/// How much of a box's smallest half extent its edges are rounded by: sharp corners of a light
/// toe caught the floor and flicked it (a falling CMU character's toe reached 20 m/s).
const BORDER_FRACTION: f32 = 0.3;

/// A box of `half_extents` as rapier's rounded box: the inner box's half extents and the
/// rounding radius (the outer extents stay `half_extents`).
fn rounded(half_extents: Vec3) -> (Vec3, f32) {
    let border = BORDER_FRACTION * half_extents.min_element();
    (half_extents - Vec3::splat(border), border)
}

/// Principal moments of a solid box of `mass_kg` with `half_extents_m`, about its centre in
/// its own axes, kg·m².
pub(crate) fn box_inertia(mass_kg: f64, half_extents_m: Vec3) -> Vec3 {
    let [x, y, z] = (half_extents_m * 2.0).as_dvec3().to_array().map(|e| e * e);
    let k = mass_kg / 12.0;
    Vec3::new(
        (k * (y + z)) as f32,
        (k * (x + z)) as f32,
        (k * (x + y)) as f32,
    )
}

/// The eight corners of a box of `half_extents` (in its own frame).
pub(crate) fn box_corners(half_extents: Vec3) -> impl Iterator<Item = Vec3> {
    (0..8).map(move |i| {
        let sign = |bit: u32| if i & (1 << bit) == 0 { -1.0 } else { 1.0 };
        half_extents * Vec3::new(sign(0), sign(1), sign(2))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cube_has_equal_moments() {
        let i = box_inertia(6.0, Vec3::splat(0.5));
        assert!((i - Vec3::splat(1.0)).abs().max_element() < 1e-6, "{i}");
    }

    #[test]
    fn a_foot_box_is_flat_under_its_axis_and_points_forward() {
        let axis = [Vec3::new(0.1, 0.03, -0.05), Vec3::new(0.1, 0.03, 0.15)];
        let b = foot_box(axis, 0.03, 1.7).unwrap();
        let lowest = box_corners(b.half_extents)
            .map(|c| (b.centre + b.rotation * c).y)
            .fold(f32::INFINITY, f32::min);
        assert!(lowest.abs() < 1e-6, "{lowest}");
        assert!((b.rotation * Vec3::Z).distance(Vec3::Z) < 1e-6);
        assert!((b.half_extents.z - 0.13).abs() < 1e-6);
    }
}
