//! Gain sets on disk: the four gains and the per-segment multipliers, as RON.

use std::path::{Path, PathBuf};

use kdcap_kd::{ClassMultipliers, Gains, limb_class};
use kdcap_physics::SegmentKind;
use serde::{Deserialize, Serialize};

use crate::sim::CharacterView;

/// A saved gain set: gains plus the multiplier of each segment, by segment name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GainSet {
    /// kp, dp, kq, dq.
    pub gains: Gains,
    /// `(segment name, multiplier)`; segments the character lacks are ignored on load.
    #[serde(default)]
    pub multipliers: Vec<(String, f32)>,
}

/// Why a gain set could not be saved or loaded.
#[derive(Debug, thiserror::Error)]
pub enum GainFileError {
    /// Reading or writing the file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The file is not a valid gain set.
    #[error("{path}:{line}:{col}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column.
        col: usize,
        /// What is wrong.
        message: String,
    },
    /// A value is out of range (negative, not finite).
    #[error("{path}: {message}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Which field and why.
        message: String,
    },
}

impl GainSet {
    /// The gain set a character runs with now.
    pub fn of(character: &CharacterView) -> Self {
        Self {
            gains: character.gains,
            multipliers: character
                .bodies
                .iter()
                .map(|b| (b.name.clone(), b.multiplier))
                .collect(),
        }
    }

    /// The gain set of `gains` with every segment's multiplier from its limb class in
    /// `multipliers` (every segment kind named: a character lacking some ignores them on load).
    pub fn from_classes(gains: Gains, multipliers: &ClassMultipliers) -> Self {
        Self {
            gains,
            multipliers: SegmentKind::ALL
                .into_iter()
                .map(|k| (k.name().to_owned(), multipliers.of(limb_class(k))))
                .collect(),
        }
    }

    /// Writes the set to `path` as pretty RON.
    pub fn save(&self, path: &Path) -> Result<(), GainFileError> {
        let text =
            ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default()).map_err(|e| {
                GainFileError::Invalid {
                    path: path.to_owned(),
                    message: e.to_string(),
                }
            })?;
        std::fs::write(path, text).map_err(|source| GainFileError::Io {
            path: path.to_owned(),
            source,
        })
    }

    /// Reads and checks a set from `path`.
    pub fn load(path: &Path) -> Result<Self, GainFileError> {
        let text = std::fs::read_to_string(path).map_err(|source| GainFileError::Io {
            path: path.to_owned(),
            source,
        })?;
        let set: Self = ron::from_str(&text).map_err(|e| GainFileError::Parse {
            path: path.to_owned(),
            line: e.position.line,
            col: e.position.col,
            message: e.code.to_string(),
        })?;
        set.gains.validate().map_err(|e| GainFileError::Invalid {
            path: path.to_owned(),
            message: e.to_string(),
        })?;
        if let Some((name, value)) = set
            .multipliers
            .iter()
            .find(|(_, v)| !v.is_finite() || *v < 0.0)
        {
            return Err(GainFileError::Invalid {
                path: path.to_owned(),
                message: format!("multiplier of `{name}` is {value} (must be finite and >= 0)"),
            });
        }
        Ok(set)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_and_rejects_bad_files_with_position() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("gains.ron");
        let set = GainSet {
            gains: Gains::preset("giant").unwrap(),
            multipliers: vec![("l_foot".to_owned(), 125.0), ("head".to_owned(), 2.5)],
        };
        set.save(&path).unwrap();
        assert_eq!(GainSet::load(&path).unwrap(), set);

        std::fs::write(&path, "(gains: (kp: 1, dp: 2, kq: 3, dq: 4), bogus: 1)").unwrap();
        let err = GainSet::load(&path).unwrap_err().to_string();
        assert!(
            err.contains("gains.ron:1:") && err.contains("bogus"),
            "{err}"
        );

        std::fs::write(&path, "(gains: (kp: -1.0, dp: 2, kq: 3, dq: 4))").unwrap();
        let err = GainSet::load(&path).unwrap_err().to_string();
        assert!(err.contains("kp") && err.contains("negative"), "{err}");

        let missing = GainSet::load(&dir.path().join("none.ron")).unwrap_err();
        assert!(matches!(missing, GainFileError::Io { .. }));

        let classes = GainSet::from_classes(Gains::default(), &ClassMultipliers::default());
        let of = |name: &str| {
            classes
                .multipliers
                .iter()
                .find(|(n, _)| n == name)
                .map(|m| m.1)
        };
        assert_eq!(
            (of("left_toe"), of("right_shin"), of("chest")),
            (Some(125.0), Some(25.0), Some(1.0))
        );
    }
}
