//! The character description built from a mocap skeleton: segments, their geometry, mass and
//! inertia (no rapier objects yet; see [`crate::Character`] for those).

use glam::{DMat3, Quat, Vec3};
use kdcap_mocap::{Pose, Skeleton};

use crate::{SegmentKind, SegmentMapping};

/// Options for [`CharacterSpec::from_skeleton`].
#[derive(Debug, Clone)]
pub struct BuildOptions {
    /// Total body mass at scale 1, kilograms (default 70).
    pub total_mass_kg: f64,
    /// Uniform size factor (default 1): lengths scale by it, mass by its cube.
    pub scale: f32,
    /// Explicit start joints for some or all segments; the rest are found by name.
    pub mapping: Option<SegmentMapping>,
    /// The pose that lays out the rigid segments (default: the skeleton's rest pose). Joints
    /// merged into a segment are frozen as they are in this pose.
    pub reference_pose: Option<Pose>,
    /// Build toe segments where the skeleton has toe joints on both sides (default true).
    pub with_toes: bool,
    /// A pose in which the performer stands on flat feet (for instance a clip's first
    /// frame): a foot whose reference pose gives it no heel-to-toe sole (its far point not
    /// ahead of and below the ankle) and that is down in this pose gets its sole laid level
    /// under it as it stands here. Feet that have a sole in the reference pose keep that one.
    /// Default: the reference pose.
    pub standing_pose: Option<Pose>,
    /// Feet, toes and chest as boxes (default true); false keeps a capsule for every segment
    /// (the shapes before the boxes, for comparisons).
    pub boxes: bool,
}

impl Default for BuildOptions {
    fn default() -> Self {
        Self {
            total_mass_kg: 70.0,
            scale: 1.0,
            mapping: None,
            reference_pose: None,
            with_toes: true,
            standing_pose: None,
            boxes: true,
        }
    }
}

/// Why a character can't be built from a skeleton.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BuildError {
    /// No joint was found for these required segments.
    #[error(
        "the skeleton lacks segments: {} (docs/skeletons.md lists the names known; a mapping \
         file can name the start joints)",
        missing_with_names(.missing)
    )]
    MissingSegments {
        /// The segments that could not be found.
        missing: Vec<SegmentKind>,
    },
    /// The mapping names a joint the skeleton does not have.
    #[error("the mapping gives joint `{joint}` for {segment}, but the skeleton has no such joint")]
    UnknownJoint {
        /// The segment.
        segment: SegmentKind,
        /// The joint name from the mapping.
        joint: String,
    },
    /// A segment's start joint does not hang below the expected parent segment.
    #[error("{segment} (joint `{joint}`) hangs from {found}, expected {expected}")]
    UnexpectedParent {
        /// The segment.
        segment: SegmentKind,
        /// Its start joint.
        joint: String,
        /// The parent it should have.
        expected: SegmentKind,
        /// The parent it has (`none` when it is not below the pelvis).
        found: String,
    },
    /// A segment has (almost) no length.
    #[error("{segment} (joint `{joint}`) has no length: nothing lies beyond its joint")]
    DegenerateSegment {
        /// The segment.
        segment: SegmentKind,
        /// Its start joint.
        joint: String,
    },
    /// A numeric parameter is out of range.
    #[error("{name} must be a positive finite number, got {value}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The reference pose does not fit the skeleton.
    #[error("the reference pose has {got} joints (skeleton: {expected}) or non-finite values")]
    BadReferencePose {
        /// Joints in the skeleton.
        expected: usize,
        /// Joints in the pose.
        got: usize,
    },
}

/// Each missing segment with the joint names that would have started it.
fn missing_with_names(kinds: &[SegmentKind]) -> String {
    kinds
        .iter()
        .map(|k| {
            format!(
                "{} (named {})",
                k.name(),
                crate::mapping::convention_names(*k)
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// One rigid segment of the character.
///
/// The body frame has its origin at the segment's joint (the start joint's position) and the
/// orientation of the segment's frame joint in the reference pose; so the body's world
/// rotation, for any mocap pose, is the world rotation of the frame joint in that pose.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentSpec {
    /// Which body part.
    pub kind: SegmentKind,
    /// Index of the parent segment; `None` for the pelvis (index 0).
    pub parent: Option<usize>,
    /// Mocap joint at the segment's proximal end (the joint with the parent segment).
    pub start_joint: usize,
    /// The deepest mocap joint whose rotation turns this segment's bone; its world rotation is
    /// the segment's world rotation.
    pub frame_joint: usize,
    /// Mocap joints whose local rotations compose, in order, this segment's rotation relative
    /// to its parent segment: from below the deepest common ancestor of the parent's frame joint
    /// and this frame joint, down to this frame joint (for the root, from the mocap root).
    /// Zero-length and in-between joints are merged here. Where the parent's frame joint lies
    /// on another branch (CMU's `lowerneck` for the arms), the relative rotation also undoes
    /// the parent's joints below that ancestor.
    pub driving_joints: Vec<usize>,
    /// Every mocap joint that rides on this segment (start joint, merged joints, fingers).
    pub merged_joints: Vec<usize>,
    /// The joint with the parent, in the parent's body frame, metres (zero for the root).
    pub anchor_in_parent_m: Vec3,
    /// Centre of mass in the body frame, metres.
    pub com_in_body_m: Vec3,
    /// The bone's two ends in the body frame, metres (the capsule's axis runs along them).
    /// A foot's "bone" is its heel-to-toe axis, level under the ankle in the reference pose
    /// (the heel estimated behind the ankle; see the builder), not the ankle-to-toe bone.
    pub bone_in_body_m: [Vec3; 2],
    /// Bone length, metres.
    pub length_m: f32,
    /// Capsule radius, metres.
    pub radius_m: f32,
    /// Half the length of the capsule's cylinder part, metres.
    pub capsule_half_height_m: f32,
    /// Rotation from the capsule's frame (its axis along +Y) to the body frame.
    pub capsule_in_body: Quat,
    /// The collision shape, centred on the COM: a capsule, or for the feet, toes and chest a
    /// box ([`crate::SegmentShape`]). The capsule fields above describe a box segment's
    /// capsule only as it would have been (its bone and thickness, for drawing a stick figure).
    pub shape: crate::SegmentShape,
    /// Mass, kilograms (de Leva fraction × total mass × scale³).
    pub mass_kg: f64,
    /// Principal moments of inertia about the COM, in the shape's frame (a capsule's: Y = its
    /// axis; a box's own axes), kg·m².
    pub principal_inertia_kg_m2: Vec3,
}

impl SegmentSpec {
    /// The inertia tensor about the COM in the body frame, kg·m² (f64, exactly symmetric up
    /// to rounding).
    pub fn inertia_in_body_kg_m2(&self) -> DMat3 {
        let r = DMat3::from_quat(self.shape_in_body().as_dquat());
        r * DMat3::from_diagonal(self.principal_inertia_kg_m2.as_dvec3()) * r.transpose()
    }

    /// Rotation from the collision shape's frame to the body frame.
    pub fn shape_in_body(&self) -> Quat {
        match self.shape {
            crate::SegmentShape::Capsule => self.capsule_in_body,
            crate::SegmentShape::Box { rotation, .. } => rotation,
        }
    }

    /// The lowest point of the collision shape with the body at `origin` and `rotation`
    /// (world), y, metres.
    pub fn lowest_point_y_m(&self, origin: Vec3, rotation: Quat) -> f32 {
        let centre = origin + rotation * self.com_in_body_m;
        let to_world = rotation * self.shape_in_body();
        match self.shape.rounded_box() {
            None => {
                let axis = to_world * Vec3::Y * self.capsule_half_height_m;
                (centre.y - axis.y.abs()) - self.radius_m
            }
            Some((inner, border)) => {
                crate::shapes::box_corners(inner)
                    .map(|c| (centre + to_world * c).y)
                    .fold(f32::INFINITY, f32::min)
                    - border
            }
        }
    }
}

/// The character built from a skeleton: segments in parent-first order, pelvis first.
///
/// Joint `j` (for `j ≥ 1`) is the ball joint between segment `j` and its parent; there is one
/// joint per non-root segment, indexed like the child segment.
#[derive(Debug, Clone, PartialEq)]
pub struct CharacterSpec {
    /// The segments, parents first; index 0 is the pelvis.
    pub segments: Vec<SegmentSpec>,
    /// Metres per skeleton unit, character scale included.
    pub metres_per_unit: f32,
    /// The character scale.
    pub scale: f32,
    /// Total mass, kilograms (sum of the segment masses).
    pub total_mass_kg: f64,
    /// Standing height estimated from the rest pose, metres.
    pub height_m: f32,
    /// The skeleton the character was built from (in its own units).
    pub skeleton: Skeleton,
    /// World pose of every segment in the reference pose.
    pub reference_layout: crate::SegmentPoses,
}

impl CharacterSpec {
    /// Number of segments (rigid bodies).
    pub fn segment_count(&self) -> usize {
        self.segments.len()
    }

    /// Number of ball joints (segments minus the root).
    pub fn joint_count(&self) -> usize {
        self.segments.len().saturating_sub(1)
    }

    /// Index of the segment of `kind`, if built.
    pub fn find(&self, kind: SegmentKind) -> Option<usize> {
        self.segments.iter().position(|s| s.kind == kind)
    }

    /// Builds the character for `skeleton`, whose units are `unit_scale_m` metres.
    pub fn from_skeleton(
        skeleton: &Skeleton,
        unit_scale_m: f32,
        options: &BuildOptions,
    ) -> Result<Self, BuildError> {
        crate::builder::build(skeleton, unit_scale_m, options)
    }
}
