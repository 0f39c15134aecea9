//! The errors of the KD controller's configuration.

/// A bad gain, multiplier, preset or mode.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KdError {
    /// A gain (or a `--set` item) that is unknown, unparsable, negative or not finite.
    #[error("gain `{field}`: {reason}")]
    BadGain {
        /// The gain's name as written (`kp`, …, or the offending item).
        field: String,
        /// Why it was rejected.
        reason: String,
    },
    /// A multiplier that is negative or not finite.
    #[error("multiplier `{field}`: {value} must be finite and ≥ 0")]
    BadMultiplier {
        /// Which multiplier.
        field: String,
        /// The rejected value.
        value: f32,
    },
    /// A body index past the character's bodies.
    #[error("body {body} is out of range (the character has {count} bodies)")]
    BodyOutOfRange {
        /// The index given.
        body: usize,
        /// The number of bodies.
        count: usize,
    },
    /// A preset name that is not in the paper's table.
    #[error("unknown gain preset `{name}` (expected default, balloon, stapler, giant or glider)")]
    UnknownPreset {
        /// The name given.
        name: String,
    },
    /// A servo or damping mode name that does not exist.
    #[error("{field} mode `{value}` is unknown (expected {expected})")]
    UnknownMode {
        /// `servo` or `damping`.
        field: &'static str,
        /// The name given.
        value: String,
        /// The valid names.
        expected: &'static str,
    },
}
