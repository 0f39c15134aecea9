//! Joint-naming conventions of common skeletons, in one place: which joint plays which
//! humanoid part, which side a joint is on, and its mirror partner's name.
//!
//! Every reader of joint names derives from here: the character's segments (`kdcap-physics`),
//! VMC's bone names ([`crate::vmc::BoneMap`]), the mirror root modifier, the preview's colours
//! and the grasping hands. The conventions known (see `docs/skeletons.md` for the table):
//!
//! - **CMU** (both the 3ds Max export: `LeftHip LeftKnee LeftAnkle LeftToe`, `LeftCollar
//!   LeftShoulder LeftElbow LeftWrist`, and cgspeed's: `LeftUpLeg LeftLeg LeftFoot LeftToeBase`,
//!   `LeftShoulder LeftArm LeftForeArm LeftHand`), and CMU's ASF names (`lfemur ltibia lfoot
//!   ltoes`, `lclavicle lhumerus lradius lhand`);
//! - **Mixamo**: the cgspeed names behind a `mixamorig:` namespace, with `HeadTop_End`, eyes,
//!   toe ends and finger joints (which ride on the hand);
//! - **`MocapBank` / `MotionBuilder` style**: `Hips Chest Chest2`, `Collar Shoulder Elbow Wrist`,
//!   `Hip Knee Ankle`, sided by `L`/`R` or `Left`/`Right` prefixes or `_L`/`_R` suffixes;
//! - **Unity / VMC humanoid**: `LeftUpperLeg LeftLowerLeg LeftFoot LeftToes`, `LeftShoulder
//!   LeftUpperArm LeftLowerArm LeftHand`, `Spine Chest UpperChest Neck Head`;
//! - **Blender**: `thigh.L shin.L foot.L toe.L`, `shoulder.L upper_arm.L forearm.L hand.L`.
//!
//! Names compare without ASCII case, separators (`_ . - space`) or a namespace up to the last
//! `:`. A limb's parts are found from the hand or foot upward, each an ancestor of the part found
//! below it and not already taken: so CMU's `LeftShoulder` (below `LeftCollar`) becomes the upper
//! arm, while Mixamo's `LeftShoulder` (above `LeftArm`) is the clavicle.

use crate::Skeleton;

/// Left or right, the performer's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Side {
    /// The performer's left.
    Left,
    /// The performer's right.
    Right,
}

impl Side {
    /// The other side.
    #[must_use]
    pub fn other(self) -> Self {
        match self {
            Self::Left => Self::Right,
            Self::Right => Self::Left,
        }
    }

    /// `"Left"` or `"Right"`.
    pub fn word(self) -> &'static str {
        match self {
            Self::Left => "Left",
            Self::Right => "Right",
        }
    }
}

/// One part of a limb, on either side (Unity humanoid names, without the side).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Limb {
    /// The clavicle (Unity `Shoulder`).
    Shoulder,
    /// Shoulder joint to elbow.
    UpperArm,
    /// Elbow to wrist.
    LowerArm,
    /// The hand, from the wrist (fingers ride on it).
    Hand,
    /// Hip joint to knee.
    UpperLeg,
    /// Knee to ankle.
    LowerLeg,
    /// The foot, from the ankle.
    Foot,
    /// The toes, from the ball of the foot.
    Toes,
}

impl Limb {
    /// Every limb part, from the far end of each limb up (the order parts are looked for).
    pub const FROM_THE_END: [Self; 8] = [
        Self::Hand,
        Self::LowerArm,
        Self::UpperArm,
        Self::Shoulder,
        Self::Toes,
        Self::Foot,
        Self::LowerLeg,
        Self::UpperLeg,
    ];

    /// Unity's name without the side.
    pub fn name(self) -> &'static str {
        match self {
            Self::Shoulder => "Shoulder",
            Self::UpperArm => "UpperArm",
            Self::LowerArm => "LowerArm",
            Self::Hand => "Hand",
            Self::UpperLeg => "UpperLeg",
            Self::LowerLeg => "LowerLeg",
            Self::Foot => "Foot",
            Self::Toes => "Toes",
        }
    }

    /// The part below this one in the limb, if any (`UpperArm` → `LowerArm`).
    fn below(self) -> Option<Self> {
        match self {
            Self::Shoulder => Some(Self::UpperArm),
            Self::UpperArm => Some(Self::LowerArm),
            Self::LowerArm => Some(Self::Hand),
            Self::UpperLeg => Some(Self::LowerLeg),
            Self::LowerLeg => Some(Self::Foot),
            Self::Foot => Some(Self::Toes),
            Self::Hand | Self::Toes => None,
        }
    }

    /// The names (without the side) that play this part, preferred first; they compare
    /// without case or separators.
    pub fn part_names(self) -> &'static [&'static str] {
        match self {
            Self::Shoulder => &["Collar", "Clavicle", "Shoulder"],
            Self::UpperArm => &["UpperArm", "Arm", "UpArm", "Humerus", "Shoulder"],
            Self::LowerArm => &["LowerArm", "ForeArm", "Elbow", "LowArm", "Radius"],
            Self::Hand => &["Wrist", "Hand"],
            Self::UpperLeg => &["UpperLeg", "UpLeg", "Thigh", "Femur", "Hip"],
            Self::LowerLeg => &["LowerLeg", "Leg", "Shin", "Knee", "LowLeg", "Tibia", "Calf"],
            Self::Foot => &["Ankle", "Foot"],
            Self::Toes => &["ToeBase", "Toes", "Toe", "ForeFoot", "Ball"],
        }
    }
}

/// A Unity / VMC humanoid bone.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum HumanoidBone {
    /// The root: the pelvis.
    Hips,
    /// The lowest spine joint (lower back).
    Spine,
    /// The chest.
    Chest,
    /// The upper chest.
    UpperChest,
    /// The neck.
    Neck,
    /// The head.
    Head,
    /// A limb part on one side.
    Limb(Side, Limb),
}

/// The trunk bones and the names that play them, preferred first.
const TRUNK: [(HumanoidBone, &[&str]); 6] = [
    (HumanoidBone::Hips, &["hips", "hip", "pelvis", "root"]),
    (HumanoidBone::Spine, &["spine", "lowerback", "abdomen"]),
    (HumanoidBone::Chest, &["chest", "spine1"]),
    (
        HumanoidBone::UpperChest,
        &["upperchest", "chest2", "spine2"],
    ),
    (HumanoidBone::Neck, &["neck", "lowerneck", "neck1"]),
    (HumanoidBone::Head, &["head"]),
];

impl HumanoidBone {
    /// Every bone: the trunk, then each side's limb parts.
    pub fn all() -> impl Iterator<Item = Self> {
        TRUNK.iter().map(|(bone, _)| *bone).chain(
            [Side::Left, Side::Right]
                .into_iter()
                .flat_map(|side| Limb::FROM_THE_END.map(|limb| Self::Limb(side, limb))),
        )
    }

    /// Unity's (and VMC's) name of the bone: `Hips`, `LeftUpperArm`.
    pub fn unity_name(self) -> String {
        match self {
            Self::Limb(side, limb) => format!("{}{}", side.word(), limb.name()),
            Self::Hips => "Hips".into(),
            Self::Spine => "Spine".into(),
            Self::Chest => "Chest".into(),
            Self::UpperChest => "UpperChest".into(),
            Self::Neck => "Neck".into(),
            Self::Head => "Head".into(),
        }
    }

    /// The bone whose Unity name is `name` (exact spelling).
    pub fn from_unity_name(name: &str) -> Option<Self> {
        Self::all().find(|bone| bone.unity_name() == name)
    }

    /// The side of a limb bone; `None` for the trunk.
    pub fn side(self) -> Option<Side> {
        match self {
            Self::Limb(side, _) => Some(side),
            _ => None,
        }
    }
}

/// A common skeleton convention, as [`Convention::spell`] writes its bone names (the tests of
/// every reader synthesize clips on each; `docs/skeletons.md` has the table).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Convention {
    /// CMU's 3ds Max BVH export (the CMU clips): `LeftHip LeftKnee LeftAnkle LeftToe`,
    /// `LeftCollar LeftShoulder LeftElbow LeftWrist`.
    Cmu,
    /// cgspeed's CMU conversion: `LeftUpLeg LeftLeg LeftFoot LeftToeBase`, `LeftShoulder LeftArm
    /// LeftForeArm LeftHand`, `LowerBack Spine1`.
    Cgspeed,
    /// Mixamo: the cgspeed limb names behind `mixamorig:`.
    Mixamo,
    /// `MocapBank` / `MotionBuilder` style: `Hips Chest Chest2`, `LCollar LShoulder LElbow LWrist`,
    /// `LHip LKnee LAnkle`, no toes.
    MocapBank,
    /// Unity's humanoid names, as VMC sends them.
    Unity,
    /// Blender's `.L`/`.R`: `thigh.L shin.L foot.L toe.L`, `shoulder.L upper_arm.L forearm.L
    /// hand.L`.
    Blender,
}

impl Convention {
    /// Every convention.
    pub const ALL: [Self; 6] = [
        Self::Cmu,
        Self::Cgspeed,
        Self::Mixamo,
        Self::MocapBank,
        Self::Unity,
        Self::Blender,
    ];

    /// The convention's short name: `cmu`, `cgspeed`, `mixamo`, `mocapbank`, `unity`,
    /// `blender`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Cmu => "cmu",
            Self::Cgspeed => "cgspeed",
            Self::Mixamo => "mixamo",
            Self::MocapBank => "mocapbank",
            Self::Unity => "unity",
            Self::Blender => "blender",
        }
    }

    /// The convention called `name` (as [`Convention::name`] spells it).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }

    /// Whether the convention's skeletons have toe joints.
    pub fn has_toes(self) -> bool {
        self != Self::MocapBank
    }

    /// How the convention names `bone` (the spine's `Chest` is the joint above the lower back).
    pub fn spell(self, bone: HumanoidBone) -> String {
        match bone {
            HumanoidBone::Limb(side, limb) => self.spell_limb(side, limb),
            trunk => self.spell_trunk(trunk).to_owned(),
        }
    }

    fn spell_trunk(self, bone: HumanoidBone) -> &'static str {
        use HumanoidBone as B;
        match (self, bone) {
            (Self::Cmu, B::Spine) => "lowerback",
            (Self::Cgspeed, B::Spine) => "LowerBack",
            (Self::Cgspeed, B::Chest) => "Spine1",
            (Self::Mixamo, B::Chest) => "mixamorig:Spine1",
            (Self::Mixamo, B::Hips) => "mixamorig:Hips",
            (Self::Mixamo, B::Spine) => "mixamorig:Spine",
            (Self::Mixamo, B::Neck) => "mixamorig:Neck",
            (Self::Mixamo, B::Head) => "mixamorig:Head",
            (Self::Mixamo, B::UpperChest) => "mixamorig:Spine2",
            (Self::MocapBank, B::Spine) => "Chest",
            (Self::MocapBank, B::Chest) => "Chest2",
            (Self::Blender, B::Hips) => "hips",
            (Self::Blender, B::Spine) => "spine",
            (Self::Blender, B::Chest) => "chest",
            (Self::Blender, B::Neck) => "neck",
            (Self::Blender, B::Head) => "head",
            (_, B::Hips) => "Hips",
            (_, B::Spine) => "Spine",
            (_, B::Chest) => "Chest",
            (_, B::UpperChest) => "UpperChest",
            (_, B::Neck) => "Neck",
            (_, B::Head | B::Limb(..)) => "Head",
        }
    }

    fn spell_limb(self, side: Side, limb: Limb) -> String {
        use Limb as L;
        let word = side.word();
        let letter = &word[..1];
        let part = match (self, limb) {
            (Self::Cmu | Self::MocapBank, L::Shoulder) => "Collar",
            (Self::Cmu | Self::MocapBank, L::UpperArm) => "Shoulder",
            (Self::Cmu | Self::MocapBank, L::LowerArm) => "Elbow",
            (Self::Cmu | Self::MocapBank, L::Hand) => "Wrist",
            (Self::Cmu | Self::MocapBank, L::UpperLeg) => "Hip",
            (Self::Cmu | Self::MocapBank, L::LowerLeg) => "Knee",
            (Self::Cmu | Self::MocapBank, L::Foot) => "Ankle",
            (Self::Cmu | Self::MocapBank, L::Toes) => "Toe",
            (Self::Cgspeed | Self::Mixamo, L::UpperArm) => "Arm",
            (Self::Cgspeed | Self::Mixamo, L::LowerArm) => "ForeArm",
            (Self::Cgspeed | Self::Mixamo, L::UpperLeg) => "UpLeg",
            (Self::Cgspeed | Self::Mixamo, L::LowerLeg) => "Leg",
            (Self::Cgspeed | Self::Mixamo, L::Toes) => "ToeBase",
            (Self::Blender, L::Shoulder) => "shoulder",
            (Self::Blender, L::UpperArm) => "upper_arm",
            (Self::Blender, L::LowerArm) => "forearm",
            (Self::Blender, L::Hand) => "hand",
            (Self::Blender, L::UpperLeg) => "thigh",
            (Self::Blender, L::LowerLeg) => "shin",
            (Self::Blender, L::Foot) => "foot",
            (Self::Blender, L::Toes) => "toe",
            (_, limb) => limb.name(),
        };
        match self {
            Self::Mixamo => format!("mixamorig:{word}{part}"),
            Self::MocapBank => format!("{letter}{part}"),
            Self::Blender => format!("{part}.{letter}"),
            Self::Cmu | Self::Cgspeed | Self::Unity => format!("{word}{part}"),
        }
    }
}

/// A joint name without its namespace (`mixamorig:LeftArm` → `LeftArm`).
pub fn bare_name(name: &str) -> &str {
    name.rsplit(':').next().unwrap_or(name)
}

fn is_separator(c: char) -> bool {
    matches!(c, '_' | '.' | '-' | ' ')
}

/// Lower case without separators.
fn squashed(text: &str) -> String {
    text.chars()
        .filter(|c| !is_separator(*c))
        .map(|c| c.to_ascii_lowercase())
        .collect()
}

/// Every reading of a joint name as a side (or none) and a side-free part name, lower case
/// without separators: `LeftUpLeg` → (left, `upleg`); `thigh.L` → (left, `thigh`); `lfemur` →
/// (left, `femur`); `Hip_R` → (right, `hip`); `Chest2` → (none, `chest2`).
fn readings(name: &str) -> Vec<(Option<Side>, String)> {
    let bare = bare_name(name);
    let whole = squashed(bare);
    let mut out = vec![(None, whole.clone())];
    if let Some((rig, last)) = bare.rsplit_once('_')
        && rig.ends_with(|c: char| c.is_ascii_digit())
    {
        // A numbered rig prefix (`Character1_Hips`).
        out.push((None, squashed(last)));
    }
    for (side, word, letter) in [(Side::Left, "left", 'l'), (Side::Right, "right", 'r')] {
        let lower = bare.to_ascii_lowercase();
        // `Left…` anywhere (`Character1_LeftUpLeg`), `L…`, `…L`, `…Left`.
        if let Some(at) = lower.find(word) {
            out.push((Some(side), squashed(&bare[at + word.len()..])));
        }
        if let Some(rest) = whole.strip_prefix(letter) {
            out.push((Some(side), rest.to_owned()));
        }
        for suffix in [word.to_owned(), letter.to_string()] {
            if let Some(stem) = whole.strip_suffix(suffix.as_str()) {
                out.push((Some(side), stem.to_owned()));
            }
        }
    }
    out
}

/// Whether some reading of `name` is `side` with one of `part_names`; the best rank found.
fn rank(name: &str, side: Option<Side>, part_names: &[&str]) -> Option<usize> {
    readings(name)
        .iter()
        .filter(|(s, _)| *s == side)
        .filter_map(|(_, part)| part_names.iter().position(|n| n.eq_ignore_ascii_case(part)))
        .min()
}

/// The side a joint's name says it is on, by any convention of the module doc; `None` for a
/// name without a side.
pub fn name_side(name: &str) -> Option<Side> {
    let bare = bare_name(name);
    let lower = bare.to_ascii_lowercase();
    let capital_after = |rest: &str| {
        rest.chars()
            .next()
            .is_some_and(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || is_separator(c))
    };
    for (side, word, letter) in [(Side::Left, "Left", 'L'), (Side::Right, "Right", 'R')] {
        let lower_word = word.to_ascii_lowercase();
        let starts_word = lower.starts_with(&lower_word);
        let has_word = bare.contains(word);
        let letter_prefix = bare.strip_prefix(letter).is_some_and(capital_after);
        let suffix = bare
            .char_indices()
            .rev()
            .find(|(_, c)| is_separator(*c))
            .is_some_and(|(at, _)| {
                let tail = lower[at + 1..].to_owned();
                tail == lower_word
                    || tail.len() == 1 && tail.starts_with(letter.to_ascii_lowercase())
            });
        if starts_word || has_word || letter_prefix || suffix {
            return Some(side);
        }
    }
    // Unseparated letters on known part names: `lhumerus`, `HipL`.
    let all_parts = Limb::FROM_THE_END
        .iter()
        .flat_map(|l| l.part_names().iter());
    let parts: Vec<&str> = all_parts.copied().collect();
    [Side::Left, Side::Right]
        .into_iter()
        .find(|&side| rank(name, Some(side), &parts).is_some())
}

/// The name of `name`'s mirror partner: the same name with its side swapped in the same
/// spelling (`LeftArm` ↔ `RightArm`, `mixamorig:LeftHand` ↔ `mixamorig:RightHand`, `LHipJoint`
/// ↔ `RHipJoint`, `thigh.L` ↔ `thigh.R`, `lfemur` ↔ `rfemur`); `None` for a name without a side.
pub fn mirrored_name(name: &str) -> Option<String> {
    let side = name_side(name)?;
    let (from, to) = (side.word(), side.other().word());
    let swaps = [
        (from.to_owned(), to.to_owned()),
        (from.to_ascii_lowercase(), to.to_ascii_lowercase()),
        (from.to_ascii_uppercase(), to.to_ascii_uppercase()),
    ];
    for (a, b) in &swaps {
        if let Some(at) = name.find(a.as_str()) {
            return Some(format!("{}{b}{}", &name[..at], &name[at + a.len()..]));
        }
    }
    let prefix_len = name.len() - bare_name(name).len();
    let (namespace, bare) = name.split_at(prefix_len);
    let (letter, other) = (from.as_bytes()[0] as char, to.as_bytes()[0] as char);
    // The other side's letter in the case of the one it replaces.
    let swapped = |c: char| {
        if c.is_ascii_uppercase() {
            other
        } else {
            other.to_ascii_lowercase()
        }
    };
    let first = bare.chars().next()?;
    if first.eq_ignore_ascii_case(&letter) {
        return Some(format!("{namespace}{}{}", swapped(first), &bare[1..]));
    }
    let last = bare.chars().next_back()?;
    if last.eq_ignore_ascii_case(&letter) {
        let stem = &bare[..bare.len() - 1];
        return Some(format!("{namespace}{stem}{}", swapped(last)));
    }
    None
}

/// The side of every joint: its name's, else its parent's (a finger joint without a side in
/// its name is on its hand's side).
pub fn joint_sides(skeleton: &Skeleton) -> Vec<Option<Side>> {
    let mut sides: Vec<Option<Side>> = Vec::with_capacity(skeleton.joint_count());
    for joint in &skeleton.joints {
        let inherited = joint.parent.and_then(|p| sides.get(p).copied().flatten());
        sides.push(name_side(&joint.name).or(inherited));
    }
    sides
}

/// Which joint of one skeleton plays each humanoid bone.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HumanoidMap {
    bones: Vec<(HumanoidBone, usize)>,
}

impl HumanoidMap {
    /// Finds the humanoid bones of `skeleton` by the conventions of the module doc.
    pub fn for_skeleton(skeleton: &Skeleton) -> Self {
        let mut taken = vec![false; skeleton.joint_count()];
        let mut bones = Vec::new();
        for (bone, names) in TRUNK {
            if let Some(j) = best_joint(skeleton, &taken, None, names, |_| true) {
                taken[j] = true;
                bones.push((bone, j));
            }
        }
        for side in [Side::Left, Side::Right] {
            for limb in Limb::FROM_THE_END {
                let below = limb.below().and_then(|b| {
                    bones
                        .iter()
                        .find(|(bone, _)| *bone == HumanoidBone::Limb(side, b))
                        .map(|(_, j)| *j)
                });
                let above_below = |j: usize| below.is_none_or(|b| is_ancestor(skeleton, j, b));
                let found =
                    best_joint(skeleton, &taken, Some(side), limb.part_names(), above_below);
                if let Some(j) = found {
                    taken[j] = true;
                    bones.push((HumanoidBone::Limb(side, limb), j));
                }
            }
        }
        Self { bones }
    }

    /// The joint that plays `bone`, if the skeleton has one.
    pub fn joint(&self, bone: HumanoidBone) -> Option<usize> {
        self.bones.iter().find(|(b, _)| *b == bone).map(|(_, j)| *j)
    }

    /// The bone `joint` plays, if any.
    pub fn bone(&self, joint: usize) -> Option<HumanoidBone> {
        self.bones
            .iter()
            .find(|(_, j)| *j == joint)
            .map(|(b, _)| *b)
    }

    /// Every bone found, with its joint.
    pub fn bones(&self) -> &[(HumanoidBone, usize)] {
        &self.bones
    }

    /// The bones in `wanted` that the skeleton lacks, as Unity names (for error messages).
    pub fn missing(&self, wanted: &[HumanoidBone]) -> Vec<String> {
        wanted
            .iter()
            .filter(|b| self.joint(**b).is_none())
            .map(|b| b.unity_name())
            .collect()
    }
}

/// The joint, not taken and passing `fits`, whose name best plays a part (the preferred name
/// first, the joint nearest the root among equals).
fn best_joint(
    skeleton: &Skeleton,
    taken: &[bool],
    side: Option<Side>,
    names: &[&str],
    fits: impl Fn(usize) -> bool,
) -> Option<usize> {
    skeleton
        .joints
        .iter()
        .enumerate()
        .filter(|(j, _)| !taken[*j] && fits(*j))
        .filter_map(|(j, joint)| Some((rank(&joint.name, side, names)?, depth(skeleton, j), j)))
        .min()
        .map(|(_, _, j)| j)
}

fn depth(skeleton: &Skeleton, joint: usize) -> usize {
    let mut d = 0;
    let mut j = skeleton.joints[joint].parent;
    while let Some(p) = j {
        d += 1;
        j = skeleton.joints[p].parent;
    }
    d
}

/// Whether `ancestor` is a strict ancestor of `joint`.
fn is_ancestor(skeleton: &Skeleton, ancestor: usize, joint: usize) -> bool {
    let mut j = skeleton.joints[joint].parent;
    while let Some(p) = j {
        if p == ancestor {
            return true;
        }
        j = skeleton.joints[p].parent;
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sides_of_every_convention() {
        for (name, side) in [
            ("LeftUpLeg", Some(Side::Left)),
            ("mixamorig:RightHandIndex1", Some(Side::Right)),
            ("LHipJoint", Some(Side::Left)),
            ("RThumb", Some(Side::Right)),
            ("L_Knee", Some(Side::Left)),
            ("thigh.L", Some(Side::Left)),
            ("Hip_R", Some(Side::Right)),
            ("lfemur", Some(Side::Left)),
            ("rhand", Some(Side::Right)),
            ("AnkleL", Some(Side::Left)),
            ("Character1_RightArm", Some(Side::Right)),
            ("lowerback", None),
            ("LowerNeck", None),
            ("Root", None),
            ("HeadTop_End", None),
            ("Chest2", None),
        ] {
            assert_eq!(name_side(name), side, "{name}");
        }
    }

    #[test]
    fn mirrored_names_keep_the_spelling() {
        for (name, partner) in [
            ("LeftArm", "RightArm"),
            ("mixamorig:RightHandIndex1", "mixamorig:LeftHandIndex1"),
            ("LHipJoint", "RHipJoint"),
            ("thigh.L", "thigh.R"),
            ("Hip_R", "Hip_L"),
            ("lfemur", "rfemur"),
            ("AnkleL", "AnkleR"),
        ] {
            assert_eq!(mirrored_name(name).as_deref(), Some(partner), "{name}");
        }
        assert_eq!(mirrored_name("Chest2"), None);
    }

    /// A chain skeleton: each joint the child of the previous one, except where `parent`
    /// names another.
    fn skeleton(joints: &[(&str, Option<usize>)]) -> Skeleton {
        Skeleton {
            joints: joints
                .iter()
                .map(|(name, parent)| crate::Joint {
                    name: (*name).into(),
                    parent: *parent,
                    offset: glam::Vec3::Y,
                    channels: vec![],
                    end_site: None,
                })
                .collect(),
        }
    }

    #[test]
    fn shoulder_is_the_clavicle_or_the_upper_arm_by_what_lies_below() {
        let name = |s: &Skeleton, m: &HumanoidMap, limb| {
            m.joint(HumanoidBone::Limb(Side::Left, limb))
                .map(|j| s.joints[j].name.clone())
        };
        // `MocapBank` / CMU: Collar, Shoulder, Elbow, Wrist.
        let s = skeleton(&[
            ("Hips", None),
            ("LCollar", Some(0)),
            ("LShoulder", Some(1)),
            ("LElbow", Some(2)),
            ("LWrist", Some(3)),
        ]);
        let m = HumanoidMap::for_skeleton(&s);
        assert_eq!(name(&s, &m, Limb::Shoulder).as_deref(), Some("LCollar"));
        assert_eq!(name(&s, &m, Limb::UpperArm).as_deref(), Some("LShoulder"));
        assert_eq!(name(&s, &m, Limb::Hand).as_deref(), Some("LWrist"));
        // Mixamo: Shoulder, Arm, ForeArm, Hand, and a finger named like the hand.
        let s = skeleton(&[
            ("mixamorig:Hips", None),
            ("mixamorig:LeftShoulder", Some(0)),
            ("mixamorig:LeftArm", Some(1)),
            ("mixamorig:LeftForeArm", Some(2)),
            ("mixamorig:LeftHand", Some(3)),
            ("mixamorig:LeftHandIndex1", Some(4)),
        ]);
        let m = HumanoidMap::for_skeleton(&s);
        assert_eq!(
            name(&s, &m, Limb::Shoulder).as_deref(),
            Some("mixamorig:LeftShoulder")
        );
        assert_eq!(
            name(&s, &m, Limb::UpperArm).as_deref(),
            Some("mixamorig:LeftArm")
        );
        assert_eq!(
            name(&s, &m, Limb::Hand).as_deref(),
            Some("mixamorig:LeftHand")
        );
        assert_eq!(m.joint(HumanoidBone::Hips), Some(0));
        // Only a shoulder above the elbow: it is the upper arm.
        let s = skeleton(&[
            ("Hips", None),
            ("Shoulder_L", Some(0)),
            ("Elbow_L", Some(1)),
            ("Wrist_L", Some(2)),
        ]);
        let m = HumanoidMap::for_skeleton(&s);
        assert_eq!(name(&s, &m, Limb::UpperArm).as_deref(), Some("Shoulder_L"));
        assert_eq!(name(&s, &m, Limb::Shoulder), None);
        assert_eq!(
            m.missing(&[HumanoidBone::Limb(Side::Left, Limb::Shoulder)]),
            ["LeftShoulder"]
        );
    }

    #[test]
    fn finger_joints_take_their_hands_side() {
        let s = skeleton(&[
            ("Hips", None),
            ("hand.R", Some(0)),
            ("index_01", Some(1)),
            ("Spine", Some(0)),
        ]);
        assert_eq!(
            joint_sides(&s),
            [None, Some(Side::Right), Some(Side::Right), None]
        );
    }

    #[test]
    fn every_convention_is_read_back_bone_for_bone() {
        for convention in Convention::ALL {
            // A humanoid chain per limb, the trunk in a column, spelled by the convention.
            let mut joints: Vec<(String, Option<usize>)> = Vec::new();
            let trunk = [
                HumanoidBone::Hips,
                HumanoidBone::Spine,
                HumanoidBone::Chest,
                HumanoidBone::Neck,
                HumanoidBone::Head,
            ];
            for (i, bone) in trunk.into_iter().enumerate() {
                joints.push((convention.spell(bone), i.checked_sub(1)));
            }
            // The spine's joints are told apart by the chain they form (the segment mapping),
            // not by name: `MocapBank`'s `Chest Chest2` are VMC's `Chest UpperChest`.
            let mut expected: Vec<(HumanoidBone, usize)> = trunk
                .into_iter()
                .zip(0..)
                .filter(|(b, _)| !matches!(b, HumanoidBone::Spine | HumanoidBone::Chest))
                .collect();
            for side in [Side::Left, Side::Right] {
                let arm = [Limb::Shoulder, Limb::UpperArm, Limb::LowerArm, Limb::Hand];
                let leg = [Limb::UpperLeg, Limb::LowerLeg, Limb::Foot, Limb::Toes];
                for (chain, root) in [(&arm[..], 2), (&leg[..], 0)] {
                    let mut parent = root;
                    for &limb in chain {
                        if limb == Limb::Toes && !convention.has_toes() {
                            continue;
                        }
                        let bone = HumanoidBone::Limb(side, limb);
                        joints.push((convention.spell(bone), Some(parent)));
                        parent = joints.len() - 1;
                        expected.push((bone, parent));
                    }
                }
            }
            let named: Vec<(&str, Option<usize>)> =
                joints.iter().map(|(n, p)| (n.as_str(), *p)).collect();
            let s = skeleton(&named);
            let map = HumanoidMap::for_skeleton(&s);
            for (bone, joint) in expected {
                assert_eq!(
                    map.joint(bone),
                    Some(joint),
                    "{}: {bone:?} ({})",
                    convention.name(),
                    s.joints[joint].name
                );
                assert_eq!(
                    joint_sides(&s)[joint],
                    bone.side(),
                    "{}",
                    s.joints[joint].name
                );
            }
        }
    }
}
