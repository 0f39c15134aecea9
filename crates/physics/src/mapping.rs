//! Which mocap joint starts which segment: name conventions (CMU, Biovision, Mixamo, the
//! built-in stand-in skeleton) and optional mapping files for any other skeleton.

use std::collections::BTreeMap;
use std::path::Path;

use kdcap_mocap::Skeleton;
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

/// Candidate joint names per limb segment, left side; the right side swaps `Left` for
/// `Right`. Listed most specific first: Mixamo's `LeftShoulder` is the collar bone while CMU's
/// is the upper arm, so `LeftArm` must win where both exist.
fn limb_candidates(kind: SegmentKind) -> &'static [&'static str] {
    use SegmentKind as K;
    match kind {
        K::LeftUpperArm | K::RightUpperArm => &["LeftArm", "LeftUpArm", "LeftShoulder"],
        K::LeftForearm | K::RightForearm => &["LeftForeArm", "LeftElbow", "LeftLowArm"],
        K::LeftHand | K::RightHand => &["LeftHand", "LeftWrist"],
        K::LeftThigh | K::RightThigh => &["LeftUpLeg", "LeftHip", "LeftThigh"],
        K::LeftShin | K::RightShin => &["LeftLeg", "LeftKnee", "LeftShin", "LeftLowLeg"],
        K::LeftFoot | K::RightFoot => &["LeftFoot", "LeftAnkle"],
        K::LeftToe | K::RightToe => &["LeftToeBase", "LeftToe", "LeftForeFoot"],
        K::Pelvis | K::Abdomen | K::Chest | K::Head => &[],
    }
}

/// Head (+neck) segment: the first neck joint, else the head joint.
const HEAD_CANDIDATES: [&str; 3] = ["Neck", "Neck1", "Head"];

/// A joint name without a namespace prefix (`mixamorig:LeftArm` → `LeftArm`).
fn bare_name(name: &str) -> &str {
    name.rsplit(':').next().unwrap_or(name)
}

fn find_by_names(skeleton: &Skeleton, names: &[String]) -> Option<usize> {
    names.iter().find_map(|n| {
        skeleton
            .joints
            .iter()
            .position(|j| bare_name(&j.name).eq_ignore_ascii_case(n))
    })
}

fn limb_names(kind: SegmentKind) -> Vec<String> {
    let side = match kind.side() {
        Some(crate::Side::Right) => "Right",
        _ => "Left",
    };
    limb_candidates(kind)
        .iter()
        .map(|n| n.replacen("Left", side, 1))
        .collect()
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
    for kind in SegmentKind::ALL {
        if found.contains_key(&kind) || kind.side().is_none() {
            continue;
        }
        if let Some(j) = find_by_names(skeleton, &limb_names(kind)) {
            found.insert(kind, j);
        }
    }
    if let std::collections::btree_map::Entry::Vacant(entry) = found.entry(SegmentKind::Head) {
        let names: Vec<String> = HEAD_CANDIDATES.iter().map(|s| (*s).to_owned()).collect();
        if let Some(j) = find_by_names(skeleton, &names) {
            entry.insert(j);
        }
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
