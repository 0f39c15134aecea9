//! Performance scripts: a RON list of timed, parametric actions.
//!
//! ```ron
//! [
//!     (at: 0.0, action: Idle()),
//!     (at: 3.0, action: Reach(hand: Right, target: (-0.3, 1.3, 0.45))),
//!     (at: 6.0, action: End),
//! ]
//! ```
//!
//! Positions are world coordinates in metres (Y up); the performer starts standing at the
//! origin facing +Z, its left on +X. Angles are degrees in files (yaw 0 = facing +Z, 90 =
//! facing +X). Each action starts at `at` (seconds), is cross-faded in over `blend_s` and lasts
//! until the next entry; the last entry must be `End`, whose `at` is the script's duration.

use glam::Vec3;
use serde::Deserialize;

use crate::ScriptError;

/// Which hand(s) an arm action uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum Hands {
    /// The left hand only.
    Left,
    /// The right hand only.
    Right,
    /// Both hands, side by side around the target.
    Both,
}

impl Hands {
    /// Whether hand `side` (0 = left, 1 = right) takes part.
    pub fn uses(self, side: usize) -> bool {
        match self {
            Self::Left => side == 0,
            Self::Right => side == 1,
            Self::Both => true,
        }
    }
}

/// One foot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum Foot {
    /// The left foot.
    Left,
    /// The right foot.
    Right,
}

impl Foot {
    /// The side index (0 = left, 1 = right).
    pub fn side(self) -> usize {
        match self {
            Self::Left => 0,
            Self::Right => 1,
        }
    }
}

/// One parametric action of the stand-in performer.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Action {
    /// Standing: breathing and a slow weight shift from foot to foot.
    Idle {
        /// Breaths per second.
        #[serde(default = "default_breath_hz")]
        breath_hz: f32,
        /// Amplitude of the side-to-side weight shift of the pelvis, metres.
        #[serde(default = "default_sway_m")]
        sway_m: f32,
    },
    /// Walking along a heading until the next action, then standing with the feet together.
    Walk {
        /// Walking speed, metres per second (at most [`MAX_WALK_SPEED_M_S`]).
        speed_m_s: f32,
        /// Direction of travel (and facing), degrees of yaw.
        heading_deg: f32,
    },
    /// Stepping in place to a new facing.
    Turn {
        /// The new facing, degrees of yaw (world, not relative).
        facing_deg: f32,
    },
    /// Squatting: the pelvis drops by `depth_m`, the trunk leans forward to balance.
    Crouch {
        /// How far the pelvis drops, metres.
        depth_m: f32,
    },
    /// A hand (or both) to a world target by two-bone IK; held there.
    Reach {
        /// Which hand(s).
        hands: Hands,
        /// The target, world metres.
        target: Vec3,
    },
    /// A forehand swing: wind up to the side, strike through `through` at `speed_m_s`, follow
    /// through across the body; repeated `repeat` times.
    Swing {
        /// The striking hand (`Both` swings with both together).
        hands: Hands,
        /// The point the hand passes through, world metres.
        through: Vec3,
        /// Hand speed at the target, metres per second.
        speed_m_s: f32,
        /// Number of swings.
        #[serde(default = "default_repeat")]
        repeat: u32,
    },
    /// A straight punch from a guard position through `through`, and back; repeated.
    Punch {
        /// The punching hand.
        hands: Hands,
        /// The point the fist passes through, world metres.
        through: Vec3,
        /// Fist speed at the target, metres per second.
        speed_m_s: f32,
        /// Number of punches.
        #[serde(default = "default_repeat")]
        repeat: u32,
    },
    /// Both hands grip `grip` and draw it to `to` over `pull_s` seconds, then hold it there
    /// (pulling a rope, pressing a handle down, lifting something up).
    Pull {
        /// Where the hands take hold, world metres.
        grip: Vec3,
        /// Where the held point ends, world metres.
        to: Vec3,
        /// Duration of the draw, seconds (after the hands have reached the grip).
        #[serde(default = "default_pull_s")]
        pull_s: f32,
    },
    /// Arm(s) raised above the head.
    HoldUp {
        /// Which hand(s).
        hands: Hands,
    },
    /// One foot raised straight up by `height_m`, the weight on the other.
    LiftFoot {
        /// The raised foot.
        foot: Foot,
        /// How far the foot rises, metres.
        height_m: f32,
    },
    /// One step of one foot, relative to the current facing; the weight moves between the feet.
    Step {
        /// The stepping foot.
        foot: Foot,
        /// Forward displacement, metres (negative: back).
        #[serde(default)]
        forward_m: f32,
        /// Sideways displacement to the performer's left, metres (negative: right).
        #[serde(default)]
        left_m: f32,
    },
    /// The end of the performance; `at` is the duration.
    End,
}

impl Action {
    /// The action's name as written in scripts.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Idle { .. } => "Idle",
            Self::Walk { .. } => "Walk",
            Self::Turn { .. } => "Turn",
            Self::Crouch { .. } => "Crouch",
            Self::Reach { .. } => "Reach",
            Self::Swing { .. } => "Swing",
            Self::Punch { .. } => "Punch",
            Self::Pull { .. } => "Pull",
            Self::HoldUp { .. } => "HoldUp",
            Self::LiftFoot { .. } => "LiftFoot",
            Self::Step { .. } => "Step",
            Self::End => "End",
        }
    }
}

/// The fastest walk the performer does, metres per second.
pub const MAX_WALK_SPEED_M_S: f32 = 1.4;
/// The fastest hand the performer swings, metres per second (keeps every joint under 5 cm per
/// frame at 120 Hz).
pub const MAX_HAND_SPEED_M_S: f32 = 5.0;
/// The longest performance a script may describe, seconds (one hour).
pub const MAX_DURATION_S: f32 = 3600.0;
/// The default cross-fade into an action, seconds.
pub const DEFAULT_BLEND_S: f32 = 0.6;

fn default_breath_hz() -> f32 {
    0.25
}
fn default_sway_m() -> f32 {
    0.02
}
fn default_repeat() -> u32 {
    1
}
fn default_pull_s() -> f32 {
    1.5
}
fn default_blend_s() -> f32 {
    DEFAULT_BLEND_S
}

/// One timed entry of a script.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScriptEntry {
    /// Start time, seconds from the start of the performance.
    pub at: f32,
    /// What the performer does from then on.
    pub action: Action,
    /// Cross-fade from the previous action, seconds.
    #[serde(default = "default_blend_s")]
    pub blend_s: f32,
}

/// A parsed, validated performance script.
#[derive(Debug, Clone, PartialEq)]
pub struct Script {
    /// The entries, in time order; the last is `End`.
    pub entries: Vec<ScriptEntry>,
}

impl Script {
    /// Parses and validates a RON script. Syntax errors carry ron's line and column; invalid
    /// values name the entry (1-based), its time and the field.
    pub fn from_ron(text: &str) -> Result<Self, ScriptError> {
        let entries: Vec<ScriptEntry> = ron::from_str(text).map_err(|err| ScriptError::Syntax {
            line: err.position.line,
            column: err.position.col,
            message: err.code.to_string(),
        })?;
        let script = Self { entries };
        script.validate()?;
        Ok(script)
    }

    /// The performance's duration in seconds (the `End` entry's time).
    pub fn duration_s(&self) -> f32 {
        self.entries.last().map_or(0.0, |e| e.at)
    }

    fn validate(&self) -> Result<(), ScriptError> {
        let Some(last) = self.entries.last() else {
            return Err(ScriptError::Empty);
        };
        if last.action != Action::End {
            return Err(invalid(
                self.entries.len() - 1,
                last,
                "action",
                "the last entry must be `End` (its `at` is the duration)",
            ));
        }
        let mut previous_at = f32::NEG_INFINITY;
        for (i, entry) in self.entries.iter().enumerate() {
            if !(entry.at.is_finite() && (0.0..=MAX_DURATION_S).contains(&entry.at)) {
                return Err(invalid(
                    i,
                    entry,
                    "at",
                    &format!("must be a time in [0, {MAX_DURATION_S}] s"),
                ));
            }
            if entry.at <= previous_at {
                return Err(invalid(
                    i,
                    entry,
                    "at",
                    "entries must be in increasing time order",
                ));
            }
            previous_at = entry.at;
            if !(entry.blend_s.is_finite() && entry.blend_s > 0.0 && entry.blend_s <= 5.0) {
                return Err(invalid(i, entry, "blend_s", "must be in (0, 5] seconds"));
            }
            if i + 1 < self.entries.len() && entry.action == Action::End {
                return Err(invalid(i, entry, "action", "`End` must be the last entry"));
            }
            validate_action(i, entry)?;
        }
        Ok(())
    }
}

fn validate_action(i: usize, entry: &ScriptEntry) -> Result<(), ScriptError> {
    let range = |field: &'static str, value: f32, lo: f32, hi: f32| {
        if value.is_finite() && value >= lo && value <= hi {
            Ok(())
        } else {
            Err(invalid(
                i,
                entry,
                field,
                &format!("must be in [{lo}, {hi}], got {value}"),
            ))
        }
    };
    let point = |field: &'static str, p: Vec3| {
        if p.is_finite() && p.y >= 0.0 && p.length() < 1.0e3 {
            Ok(())
        } else {
            Err(invalid(
                i,
                entry,
                field,
                "must be a finite point above the floor (y >= 0)",
            ))
        }
    };
    match &entry.action {
        Action::Idle { breath_hz, sway_m } => {
            range("breath_hz", *breath_hz, 0.0, 1.0)?;
            range("sway_m", *sway_m, 0.0, 0.06)
        }
        Action::Walk {
            speed_m_s,
            heading_deg,
        } => {
            range("speed_m_s", *speed_m_s, 0.1, MAX_WALK_SPEED_M_S)?;
            range("heading_deg", *heading_deg, -3600.0, 3600.0)
        }
        Action::Turn { facing_deg } => range("facing_deg", *facing_deg, -3600.0, 3600.0),
        Action::Crouch { depth_m } => range("depth_m", *depth_m, 0.0, 0.45),
        Action::Reach { target, .. } => point("target", *target),
        Action::Swing {
            through,
            speed_m_s,
            repeat,
            ..
        }
        | Action::Punch {
            through,
            speed_m_s,
            repeat,
            ..
        } => {
            point("through", *through)?;
            range("speed_m_s", *speed_m_s, 0.5, MAX_HAND_SPEED_M_S)?;
            if (1..=100).contains(repeat) {
                Ok(())
            } else {
                Err(invalid(i, entry, "repeat", "must be in 1..=100"))
            }
        }
        Action::Pull { grip, to, pull_s } => {
            point("grip", *grip)?;
            point("to", *to)?;
            range("pull_s", *pull_s, 0.2, 60.0)
        }
        Action::HoldUp { .. } | Action::End => Ok(()),
        Action::LiftFoot { height_m, .. } => range("height_m", *height_m, 0.0, 0.4),
        Action::Step {
            forward_m, left_m, ..
        } => {
            range("forward_m", *forward_m, -0.5, 0.6)?;
            range("left_m", *left_m, -0.4, 0.4)
        }
    }
}

fn invalid(index: usize, entry: &ScriptEntry, field: &'static str, reason: &str) -> ScriptError {
    ScriptError::Invalid {
        entry: index + 1,
        at_s: entry.at,
        action: entry.action.name(),
        field,
        reason: reason.to_owned(),
    }
}
