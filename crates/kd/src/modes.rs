//! How the servos are integrated and what they damp.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::KdError;

/// How a PD servo is turned into a force for one physics step: the physics crate's servo
/// form itself (`stable`, the default, or the paper's `explicit`), under the controller's name.
pub use kdcap_physics::ServoForm as ServoMode;

/// What the servos' damping term acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DampingMode {
    /// Damps the velocity error against the performance: `dp·(ṗ̂ − ṗ)`, `dq·(q̇̂ − q̇)`.
    #[default]
    Relative,
    /// The paper's literal form: `−dp·ṗ`, `−dq·q̇` (a moving character lags by about dp·v/kp).
    Absolute,
}

impl DampingMode {
    /// The name on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::Relative => "relative",
            Self::Absolute => "absolute",
        }
    }
}

impl fmt::Display for DampingMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for DampingMode {
    type Err = KdError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "relative" => Ok(Self::Relative),
            "absolute" => Ok(Self::Absolute),
            other => Err(KdError::UnknownMode {
                field: "damping",
                value: other.to_owned(),
                expected: "relative or absolute",
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_defaults() {
        for m in [ServoMode::Stable, ServoMode::Explicit] {
            assert_eq!(m.name().parse::<ServoMode>().unwrap(), m);
        }
        for m in [DampingMode::Relative, DampingMode::Absolute] {
            assert_eq!(m.name().parse::<DampingMode>().unwrap(), m);
        }
        assert_eq!(ServoMode::default(), ServoMode::Stable);
        assert_eq!(DampingMode::default(), DampingMode::Relative);
        let err = "implicit".parse::<ServoMode>().unwrap_err().to_string();
        assert!(err.contains("servo") && err.contains("implicit"), "{err}");
    }
}
