//! The mannequin's input: one segment per skin joint, as plain data.

use glam::{Mat4, Quat, Vec3};
use kdcap_physics::CharacterSpec;

/// A capsule in its segment's frame: its axis runs along the capsule frame's +Y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Capsule {
    /// Centre of the capsule in the segment frame, metres.
    pub centre: Vec3,
    /// Rotation from the capsule frame (axis along +Y) to the segment frame.
    pub rotation: Quat,
    /// Radius, metres.
    pub radius: f32,
    /// Half the length of the cylinder between the two half spheres, metres.
    pub half_height: f32,
}

/// One joint of the skin: a segment and its shape.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// The joint's name (the glTF node's, a renderer's label).
    pub name: String,
    /// The parent segment's index, lower than this segment's; `None` for the root.
    pub parent: Option<usize>,
    /// The segment frame's origin in model space at the rest (bind) pose, metres: where it
    /// joins its parent.
    pub rest_translation: Vec3,
    /// The segment frame's rotation in model space at the rest pose.
    pub rest_rotation: Quat,
    /// Its shape, in the segment frame.
    pub capsule: Capsule,
}

impl Segment {
    /// Model space from the segment frame at the rest pose.
    pub fn rest_matrix(&self) -> Mat4 {
        Mat4::from_rotation_translation(self.rest_rotation, self.rest_translation)
    }

    /// The capsule the mannequin's surface is made around: the segment's, except that an end
    /// which reaches its joint with the parent (a limb's, the head's) is lengthened by the
    /// radius, so the half sphere is centred on the joint and covers it as a ball joint
    /// covers a mannequin's, instead of pinching the surface to a point there.
    pub fn surface(&self) -> Capsule {
        let c = self.capsule;
        if self.parent.is_none() {
            return c;
        }
        let axis = c.rotation * Vec3::Y;
        let reach = c.half_height + c.radius;
        // The segment frame's origin is the joint with the parent.
        let ends = [c.centre - axis * reach, c.centre + axis * reach];
        let Some(sign) = [-1.0_f32, 1.0]
            .into_iter()
            .zip(ends)
            .find(|(_, end)| end.length() < JOINT_END_RADII * c.radius)
            .map(|(sign, _)| sign)
        else {
            return c;
        };
        Capsule {
            centre: c.centre + axis * (sign * 0.5 * c.radius),
            half_height: c.half_height + 0.5 * c.radius,
            ..c
        }
    }

    /// The surface capsule's centre in model space at the rest pose.
    pub(crate) fn rest_centre(&self) -> Vec3 {
        self.rest_translation + self.rest_rotation * self.surface().centre
    }
}

/// How close to the joint, in radii, a capsule's end counts as reaching it.
const JOINT_END_RADII: f32 = 0.5;

/// Why segments make no mannequin.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MannequinError {
    /// There is nothing to build.
    #[error("a mannequin needs at least one segment")]
    Empty,
    /// More segments than a 16-bit joint index can name.
    #[error("{0} segments: a mannequin has at most 65536")]
    TooMany(usize),
    /// A parent index is not that of an earlier segment.
    #[error("segment {index} (`{name}`): parent {parent} is not an earlier segment")]
    BadParent {
        /// The segment.
        index: usize,
        /// Its name.
        name: String,
        /// The parent index given.
        parent: usize,
    },
    /// A transform or dimension is not finite, a radius not positive or a half height negative.
    #[error(
        "segment {index} (`{name}`): its rest transform and capsule must be finite, with a \
         positive radius and a half height ≥ 0"
    )]
    BadShape {
        /// The segment.
        index: usize,
        /// Its name.
        name: String,
    },
}

/// Checks what [`crate::Mannequin::build`] relies on.
pub(crate) fn validate(segments: &[Segment]) -> Result<(), MannequinError> {
    if segments.is_empty() {
        return Err(MannequinError::Empty);
    }
    if segments.len() > usize::from(u16::MAX) + 1 {
        return Err(MannequinError::TooMany(segments.len()));
    }
    for (index, s) in segments.iter().enumerate() {
        if let Some(parent) = s.parent
            && parent >= index
        {
            return Err(MannequinError::BadParent {
                index,
                name: s.name.clone(),
                parent,
            });
        }
        let c = &s.capsule;
        let finite = s.rest_translation.is_finite()
            && s.rest_rotation.is_finite()
            && c.centre.is_finite()
            && c.rotation.is_finite()
            && c.radius.is_finite()
            && c.half_height.is_finite();
        if !finite || c.radius <= 0.0 || c.half_height < 0.0 {
            return Err(MannequinError::BadShape {
                index,
                name: s.name.clone(),
            });
        }
    }
    Ok(())
}

/// The segments of a physics character, one per rigid body in its order (pelvis first), named
/// by their kind (`pelvis`, `left_forearm`…), at its reference layout: the skin of the
/// simulated bodies, whose joint matrices are the bodies' world poses.
pub fn segments_of(spec: &CharacterSpec) -> Vec<Segment> {
    spec.segments
        .iter()
        .enumerate()
        .map(|(i, s)| Segment {
            name: s.kind.name().to_owned(),
            parent: s.parent,
            rest_translation: spec.reference_layout.origins_m[i],
            rest_rotation: spec.reference_layout.rotations[i],
            capsule: Capsule {
                centre: s.com_in_body_m,
                rotation: s.capsule_in_body,
                radius: s.radius_m,
                half_height: s.capsule_half_height_m,
            },
        })
        .collect()
}
