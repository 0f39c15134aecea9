//! The body parts of the character: their kinds, the anthropometric mass table and the capsule
//! radius table.

use serde::{Deserialize, Serialize};

/// Left or right.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Side {
    /// The performer's left.
    Left,
    /// The performer's right.
    Right,
}

impl Side {
    /// Both sides, left first (the order of per-hand arrays).
    pub const BOTH: [Self; 2] = [Self::Left, Self::Right];

    /// 0 for the left side, 1 for the right.
    pub fn index(self) -> usize {
        match self {
            Self::Left => 0,
            Self::Right => 1,
        }
    }

    /// `"left"` or `"right"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Left => "left",
            Self::Right => "right",
        }
    }

    /// The hand on this side.
    pub fn hand(self) -> SegmentKind {
        match self {
            Self::Left => SegmentKind::LeftHand,
            Self::Right => SegmentKind::RightHand,
        }
    }
}

/// One body part of the simulated character (one rigid body each).
///
/// The order of the variants is the order in which a [`crate::CharacterSpec`] lists its
/// segments: parents before children, the pelvis (the root) first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[non_exhaustive]
pub enum SegmentKind {
    /// The pelvis, root of the character (de Leva's lower trunk).
    Pelvis,
    /// The abdomen / lower back (de Leva's middle trunk).
    Abdomen,
    /// The chest (de Leva's upper trunk), including the base of the neck.
    Chest,
    /// Head and neck.
    Head,
    /// Left upper arm.
    LeftUpperArm,
    /// Left forearm.
    LeftForearm,
    /// Left hand (fingers merged).
    LeftHand,
    /// Right upper arm.
    RightUpperArm,
    /// Right forearm.
    RightForearm,
    /// Right hand (fingers merged).
    RightHand,
    /// Left thigh.
    LeftThigh,
    /// Left shin (de Leva's shank).
    LeftShin,
    /// Left foot.
    LeftFoot,
    /// Left toes (optional).
    LeftToe,
    /// Right thigh.
    RightThigh,
    /// Right shin.
    RightShin,
    /// Right foot.
    RightFoot,
    /// Right toes (optional).
    RightToe,
}

/// Share of the de Leva foot mass that goes to the toe segment when toes are built. The table
/// has no separate toe segment; this split is our assumption (the foot and toe together keep
/// the table's foot fraction).
pub const TOE_SHARE_OF_FOOT: f64 = 0.2;

impl SegmentKind {
    /// Every kind, in character order.
    pub const ALL: [Self; 18] = [
        Self::Pelvis,
        Self::Abdomen,
        Self::Chest,
        Self::Head,
        Self::LeftUpperArm,
        Self::LeftForearm,
        Self::LeftHand,
        Self::RightUpperArm,
        Self::RightForearm,
        Self::RightHand,
        Self::LeftThigh,
        Self::LeftShin,
        Self::LeftFoot,
        Self::LeftToe,
        Self::RightThigh,
        Self::RightShin,
        Self::RightFoot,
        Self::RightToe,
    ];

    /// The snake-case name used in JSON output, mapping files and error messages.
    pub fn name(self) -> &'static str {
        match self {
            Self::Pelvis => "pelvis",
            Self::Abdomen => "abdomen",
            Self::Chest => "chest",
            Self::Head => "head",
            Self::LeftUpperArm => "left_upper_arm",
            Self::LeftForearm => "left_forearm",
            Self::LeftHand => "left_hand",
            Self::RightUpperArm => "right_upper_arm",
            Self::RightForearm => "right_forearm",
            Self::RightHand => "right_hand",
            Self::LeftThigh => "left_thigh",
            Self::LeftShin => "left_shin",
            Self::LeftFoot => "left_foot",
            Self::LeftToe => "left_toe",
            Self::RightThigh => "right_thigh",
            Self::RightShin => "right_shin",
            Self::RightFoot => "right_foot",
            Self::RightToe => "right_toe",
        }
    }

    /// The kind called `name` (as [`SegmentKind::name`] spells it).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The side of a limb segment; `None` for the trunk and head.
    pub fn side(self) -> Option<Side> {
        match self {
            Self::LeftUpperArm
            | Self::LeftForearm
            | Self::LeftHand
            | Self::LeftThigh
            | Self::LeftShin
            | Self::LeftFoot
            | Self::LeftToe => Some(Side::Left),
            Self::RightUpperArm
            | Self::RightForearm
            | Self::RightHand
            | Self::RightThigh
            | Self::RightShin
            | Self::RightFoot
            | Self::RightToe => Some(Side::Right),
            Self::Pelvis | Self::Abdomen | Self::Chest | Self::Head => None,
        }
    }

    /// Whether the character can be built without this segment (toes are optional).
    pub fn is_optional(self) -> bool {
        matches!(self, Self::LeftToe | Self::RightToe)
    }

    /// Whether this is a foot (for per-limb servo multipliers and contact logic).
    pub fn is_foot(self) -> bool {
        matches!(
            self,
            Self::LeftFoot | Self::RightFoot | Self::LeftToe | Self::RightToe
        )
    }

    /// The segment this one hangs from in the reference topology; `None` for the pelvis.
    pub fn expected_parent(self) -> Option<Self> {
        Some(match self {
            Self::Pelvis => return None,
            Self::Abdomen | Self::LeftThigh | Self::RightThigh => Self::Pelvis,
            Self::Chest => Self::Abdomen,
            Self::Head | Self::LeftUpperArm | Self::RightUpperArm => Self::Chest,
            Self::LeftForearm => Self::LeftUpperArm,
            Self::LeftHand => Self::LeftForearm,
            Self::RightForearm => Self::RightUpperArm,
            Self::RightHand => Self::RightForearm,
            Self::LeftShin => Self::LeftThigh,
            Self::LeftFoot => Self::LeftShin,
            Self::LeftToe => Self::LeftFoot,
            Self::RightShin => Self::RightThigh,
            Self::RightFoot => Self::RightShin,
            Self::RightToe => Self::RightFoot,
        })
    }

    /// The child segment whose joint ends this segment's bone (the capsule runs from this
    /// segment's joint to that child's joint); `None` for end segments (head, hands, toes, and
    /// feet without toes), whose bone runs to the farthest merged point.
    pub fn primary_child(self) -> Option<Self> {
        Some(match self {
            Self::Pelvis => Self::Abdomen,
            Self::Abdomen => Self::Chest,
            Self::Chest => Self::Head,
            Self::LeftUpperArm => Self::LeftForearm,
            Self::LeftForearm => Self::LeftHand,
            Self::RightUpperArm => Self::RightForearm,
            Self::RightForearm => Self::RightHand,
            Self::LeftThigh => Self::LeftShin,
            Self::LeftShin => Self::LeftFoot,
            Self::LeftFoot => Self::LeftToe,
            Self::RightThigh => Self::RightShin,
            Self::RightShin => Self::RightFoot,
            Self::RightFoot => Self::RightToe,
            Self::Head | Self::LeftHand | Self::RightHand | Self::LeftToe | Self::RightToe => {
                return None;
            }
        })
    }

    /// Segment mass as a fraction of total body mass, from de Leva (1996), "Adjustments to
    /// Zatsiorsky-Seluyanov's segment inertia parameters", J. Biomechanics 29(9):1223–1230,
    /// Table 4, male column: head 6.94 %, upper trunk 15.96 %, middle trunk 16.33 %, lower
    /// trunk 11.17 %, upper arm 2.71 %, forearm 1.62 %, hand 0.61 %, thigh 14.16 %, shank
    /// 4.33 %, foot 1.37 % (the fractions sum to 1). With `with_toes`, the foot's share is split
    /// between foot and toe by [`TOE_SHARE_OF_FOOT`].
    pub fn de_leva_mass_fraction(self, with_toes: bool) -> f64 {
        const FOOT: f64 = 0.0137;
        match self {
            Self::Pelvis => 0.1117,
            Self::Abdomen => 0.1633,
            Self::Chest => 0.1596,
            Self::Head => 0.0694,
            Self::LeftUpperArm | Self::RightUpperArm => 0.0271,
            Self::LeftForearm | Self::RightForearm => 0.0162,
            Self::LeftHand | Self::RightHand => 0.0061,
            Self::LeftThigh | Self::RightThigh => 0.1416,
            Self::LeftShin | Self::RightShin => 0.0433,
            Self::LeftFoot | Self::RightFoot if with_toes => FOOT * (1.0 - TOE_SHARE_OF_FOOT),
            Self::LeftFoot | Self::RightFoot => FOOT,
            Self::LeftToe | Self::RightToe => FOOT * TOE_SHARE_OF_FOOT,
        }
    }

    /// Capsule radius as a fraction of the character's standing height (our table, chosen so
    /// that the capsules of a standing character do not overlap except at their joints).
    pub fn radius_fraction_of_height(self) -> f32 {
        match self {
            Self::Pelvis => 0.055,
            Self::Abdomen | Self::Head => 0.052,
            Self::Chest => 0.058,
            Self::LeftUpperArm | Self::RightUpperArm => 0.027,
            Self::LeftForearm | Self::RightForearm => 0.021,
            Self::LeftHand | Self::RightHand | Self::LeftFoot | Self::RightFoot => 0.02,
            Self::LeftThigh | Self::RightThigh => 0.038,
            Self::LeftShin | Self::RightShin => 0.028,
            Self::LeftToe | Self::RightToe => 0.014,
        }
    }
}

impl std::fmt::Display for SegmentKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mass_fractions_sum_to_one_with_and_without_toes() {
        for with_toes in [false, true] {
            let sum: f64 = SegmentKind::ALL
                .iter()
                .filter(|k| with_toes || !k.is_optional())
                .map(|k| k.de_leva_mass_fraction(with_toes))
                .sum();
            assert!((sum - 1.0).abs() < 1e-12, "sum {sum} with_toes {with_toes}");
        }
    }

    #[test]
    fn names_round_trip() {
        for kind in SegmentKind::ALL {
            assert_eq!(SegmentKind::from_name(kind.name()), Some(kind));
        }
    }

    #[test]
    fn expected_parents_precede_children() {
        for (i, kind) in SegmentKind::ALL.iter().enumerate() {
            if let Some(parent) = kind.expected_parent() {
                let p = SegmentKind::ALL.iter().position(|k| *k == parent).unwrap();
                assert!(p < i, "{kind} before its parent {parent}");
            }
        }
    }
}
