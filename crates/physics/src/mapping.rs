//! Which mocap joint starts which segment: the naming conventions of [`kdcap_mocap::naming`]
//! (CMU, Mixamo, `MocapBank` / `MotionBuilder`, Unity / VMC, Blender, the built-in stand-in
//! skeleton; see `docs/skeletons.md`) and optional mapping files for any other skeleton.

use std::collections::BTreeMap;
use std::path::Path;

use kdcap_mocap::Skeleton;
use kdcap_mocap::naming::{HumanoidBone, HumanoidMap, Limb, Side};
use serde::{Deserialize, Serialize};

use crate::SegmentKind;

/// An explicit choice of the mocap joint that starts each segment (the joint at the segment's
/// proximal end, whose rotation turns the segment's bone).
///
/// Kinds that are not listed are found by the name conventions of [`detect_start_joints`].
/// As a RON file:
/// ```ron
/// (start_joints: { Pelvis: "root", LeftThigh: "lfemur", LeftShin: "ltibia" })
/// ```
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentMapping {
    /// Mocap joint name per segment kind.
    pub start_joints: BTreeMap<SegmentKind, String>,
}

/// A mapping file that can't be read or parsed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MappingError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// The text is not a valid mapping.
    #[error("{origin}:{line}:{col}: {message}")]
    Parse {
        /// File path or `<string>`.
        origin: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        col: usize,
        /// What is wrong.
        message: String,
    },
}

impl SegmentMapping {
    /// Parses a mapping from RON text; `origin` names the source in errors.
    pub fn from_ron_str(text: &str, origin: &str) -> Result<Self, MappingError> {
        ron::from_str(text).map_err(|err| MappingError::Parse {
            origin: origin.to_owned(),
            line: err.position.line,
            col: err.position.col,
            message: err.code.to_string(),
        })
    }

    /// Reads a mapping from a RON file.
    pub fn from_ron_file(path: &Path) -> Result<Self, MappingError> {
        let text = std::fs::read_to_string(path).map_err(|source| MappingError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Self::from_ron_str(&text, &path.display().to_string())
    }
}

/// The humanoid bone whose joint starts a limb or head segment (the trunk's come from the
/// spine chain).
fn bone_of(kind: SegmentKind) -> Option<HumanoidBone> {
    use SegmentKind as K;
    let side = match kind.side()? {
        crate::Side::Left => Side::Left,
        crate::Side::Right => Side::Right,
    };
    let limb = match kind {
        K::LeftUpperArm | K::RightUpperArm => Limb::UpperArm,
        K::LeftForearm | K::RightForearm => Limb::LowerArm,
        K::LeftHand | K::RightHand => Limb::Hand,
        K::LeftThigh | K::RightThigh => Limb::UpperLeg,
        K::LeftShin | K::RightShin => Limb::LowerLeg,
        K::LeftFoot | K::RightFoot => Limb::Foot,
        K::LeftToe | K::RightToe => Limb::Toes,
        K::Pelvis | K::Abdomen | K::Chest | K::Head => return None,
    };
    Some(HumanoidBone::Limb(side, limb))
}

/// The joint names that would start segment `kind` by the conventions of
/// [`kdcap_mocap::naming`], for error messages: `LeftForeArm / LeftElbow / forearm.L …`.
pub fn convention_names(kind: SegmentKind) -> String {
    let Some(HumanoidBone::Limb(side, limb)) = bone_of(kind) else {
        return match kind {
            SegmentKind::Head => "Neck / Head".to_owned(),
            _ => "the spine joints between the root and the neck".to_owned(),
        };
    };
    let names: Vec<String> = limb
        .part_names()
        .iter()
        .map(|part| format!("{}{part}", side.word()))
        .collect();
    let letter = &side.word()[..1];
    format!(
        "{}, or sided as {letter}…, ….{letter}, …_{letter}",
        names.join(" / ")
    )
}

/// The path of joint indices from `ancestor` (exclusive) down to `joint` (exclusive), or
/// `None` when `ancestor` is not an ancestor of `joint`.
pub(crate) fn path_between(
    skeleton: &Skeleton,
    ancestor: usize,
    joint: usize,
) -> Option<Vec<usize>> {
    let mut path = Vec::new();
    let mut current = skeleton.joints.get(joint)?.parent;
    while let Some(c) = current {
        if c == ancestor {
            path.reverse();
            return Some(path);
        }
        path.push(c);
        current = skeleton.joints[c].parent;
    }
    None
}

/// Finds the start joint of every segment: first from `mapping`, then by name conventions.
///
/// The pelvis is the root joint. The abdomen and chest come from the spine chain between the
/// root and the head joint: the abdomen starts at its first joint; the chest at the middle one of
/// the joints above the abdomen that are not zero-length (so CMU's `lowerback, Chest, Chest2`
/// gives `lowerback`/`Chest`, Mixamo's `Spine…Spine3` gives `Spine`/`Spine2`).
pub fn detect_start_joints(skeleton: &Skeleton, mapping: Option<&SegmentMapping>) -> StartJoints {
    let mut found = BTreeMap::new();
    let mut unknown = Vec::new();
    if let Some(mapping) = mapping {
        for (kind, name) in &mapping.start_joints {
            match skeleton.find(name) {
                Some(j) => {
                    found.insert(*kind, j);
                }
                None => unknown.push((*kind, name.clone())),
            }
        }
    }
    if !skeleton.joints.is_empty() {
        found.entry(SegmentKind::Pelvis).or_insert(0);
    }
    let humanoid = HumanoidMap::for_skeleton(skeleton);
    for kind in SegmentKind::ALL {
        if found.contains_key(&kind) {
            continue;
        }
        if let Some(j) = bone_of(kind).and_then(|bone| humanoid.joint(bone)) {
            found.insert(kind, j);
        }
    }
    if let std::collections::btree_map::Entry::Vacant(entry) = found.entry(SegmentKind::Head)
        && let Some(j) = humanoid
            .joint(HumanoidBone::Neck)
            .or_else(|| humanoid.joint(HumanoidBone::Head))
    {
        entry.insert(j);
    }
    detect_spine(skeleton, &mut found);
    let missing = SegmentKind::ALL
        .into_iter()
        .filter(|k| !k.is_optional() && !found.contains_key(k))
        .collect();
    StartJoints {
        found,
        missing,
        unknown,
    }
}

/// The result of [`detect_start_joints`].
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct StartJoints {
    /// Start joint per segment found.
    pub found: BTreeMap<SegmentKind, usize>,
    /// Required segments that were not found.
    pub missing: Vec<SegmentKind>,
    /// Mapping entries whose joint name the skeleton lacks.
    pub unknown: Vec<(SegmentKind, String)>,
}

fn detect_spine(skeleton: &Skeleton, found: &mut BTreeMap<SegmentKind, usize>) {
    let (Some(&pelvis), Some(&head)) = (
        found.get(&SegmentKind::Pelvis),
        found.get(&SegmentKind::Head),
    ) else {
        return;
    };
    let Some(chain) = path_between(skeleton, pelvis, head) else {
        return;
    };
    let abdomen = match found.get(&SegmentKind::Abdomen) {
        Some(&a) => a,
        None => match chain.first() {
            Some(&a) => {
                found.insert(SegmentKind::Abdomen, a);
                a
            }
            None => return,
        },
    };
    if found.contains_key(&SegmentKind::Chest) {
        return;
    }
    let above: Vec<usize> = chain
        .iter()
        .skip_while(|&&j| j != abdomen)
        .skip(1)
        .copied()
        .filter(|&j| skeleton.joints[j].offset.length_squared() > 0.0)
        .collect();
    if !above.is_empty() {
        found.insert(SegmentKind::Chest, above[(above.len() - 1) / 2]);
    }
}
