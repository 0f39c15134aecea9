//! The four KD gains, the paper's presets by name, and `kp=…,dq=…` overrides.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::{GainOverrides, KdError};

/// The KD controller's gains, read per unit mass (kp, dp) and per unit inertia (kq, dq).
///
/// `kp` in s⁻², `dp` in s⁻¹ (Cartesian servo, eq. 1); `kq` in s⁻², `dq` in s⁻¹ (joint servo,
/// eq. 2). All must be finite and non-negative.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gains {
    /// Cartesian stiffness per unit mass, s⁻².
    pub kp: f32,
    /// Cartesian damping per unit mass, s⁻¹.
    pub dp: f32,
    /// Joint stiffness per unit outboard inertia, s⁻².
    pub kq: f32,
    /// Joint damping per unit outboard inertia, s⁻¹.
    pub dq: f32,
}

impl Default for Gains {
    fn default() -> Self {
        GainPreset::Default.gains()
    }
}

impl Gains {
    /// The gains of a named preset (`default`, `balloon`, `stapler`, `giant`, `glider`).
    pub fn preset(name: &str) -> Result<Self, KdError> {
        Ok(name.parse::<GainPreset>()?.gains())
    }

    /// Checks that every gain is finite and non-negative; the error names the first bad field.
    pub fn validate(&self) -> Result<(), KdError> {
        for (field, value) in self.fields() {
            check_gain(field, value)?;
        }
        Ok(())
    }

    /// `(name, value)` of each gain, in the order kp, dp, kq, dq.
    pub fn fields(&self) -> [(&'static str, f32); 4] {
        [
            ("kp", self.kp),
            ("dp", self.dp),
            ("kq", self.kq),
            ("dq", self.dq),
        ]
    }

    /// Applies overrides written `kp=200,dq=12` (any subset, any order, spaces allowed) on top
    /// of `self`. Unknown names, missing `=`, values that are not finite non-negative numbers →
    /// an error naming the field and why; `self` is unchanged on error.
    pub fn with_overrides(self, text: &str) -> Result<Self, KdError> {
        Ok(GainOverrides::parse_with(text, check_gain)?.apply(self))
    }
}

pub(crate) fn check_gain(field: &str, value: f32) -> Result<(), KdError> {
    if !value.is_finite() {
        return Err(KdError::BadGain {
            field: field.to_owned(),
            reason: format!("{value} is not finite"),
        });
    }
    if value < 0.0 {
        return Err(KdError::BadGain {
            field: field.to_owned(),
            reason: format!("{value} is negative (gains must be ≥ 0)"),
        });
    }
    Ok(())
}

/// The gain presets of the paper's table (§6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum GainPreset {
    /// Every scene not listed below: 160 / 25 / 450 / 10.
    Default,
    /// In the air under a balloon: 0 / 0 / 200 / 2.
    Balloon,
    /// Holding the wind-up stapler: 200 / 25 / 450 / 10.
    Stapler,
    /// The giant: 420 / 50 / 1200 / 15.
    Giant,
    /// Riding the glider: 1000 / 125 / 450 / 10.
    Glider,
}

impl GainPreset {
    /// Every preset, in the paper's order.
    pub const ALL: [Self; 5] = [
        Self::Default,
        Self::Balloon,
        Self::Stapler,
        Self::Giant,
        Self::Glider,
    ];

    /// The preset's gains, as in the paper's table.
    pub fn gains(self) -> Gains {
        let (kp, dp, kq, dq) = match self {
            Self::Default => (160.0, 25.0, 450.0, 10.0),
            Self::Balloon => (0.0, 0.0, 200.0, 2.0),
            Self::Stapler => (200.0, 25.0, 450.0, 10.0),
            Self::Giant => (420.0, 50.0, 1200.0, 15.0),
            Self::Glider => (1000.0, 125.0, 450.0, 10.0),
        };
        Gains { kp, dp, kq, dq }
    }

    /// The preset's name as written in scene files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::Default => "default",
            Self::Balloon => "balloon",
            Self::Stapler => "stapler",
            Self::Giant => "giant",
            Self::Glider => "glider",
        }
    }
}

impl fmt::Display for GainPreset {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for GainPreset {
    type Err = KdError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| KdError::UnknownPreset { name: s.to_owned() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_match_the_papers_table() {
        let table = [
            ("default", [160.0, 25.0, 450.0, 10.0]),
            ("balloon", [0.0, 0.0, 200.0, 2.0]),
            ("stapler", [200.0, 25.0, 450.0, 10.0]),
            ("giant", [420.0, 50.0, 1200.0, 15.0]),
            ("glider", [1000.0, 125.0, 450.0, 10.0]),
        ];
        for (name, [kp, dp, kq, dq]) in table {
            assert_eq!(
                Gains::preset(name).unwrap(),
                Gains { kp, dp, kq, dq },
                "{name}"
            );
            assert_eq!(name.parse::<GainPreset>().unwrap().name(), name);
        }
        assert_eq!(Gains::default(), Gains::preset("default").unwrap());
    }

    #[test]
    fn unknown_preset_is_named() {
        let err = Gains::preset("moon").unwrap_err().to_string();
        assert!(err.contains("moon") && err.contains("glider"), "{err}");
    }

    #[test]
    fn overrides_replace_only_the_named_gains() {
        let g = Gains::default()
            .with_overrides(" kp = 0, dq=12.5 ")
            .unwrap();
        assert_eq!(
            g,
            Gains {
                kp: 0.0,
                dp: 25.0,
                kq: 450.0,
                dq: 12.5
            }
        );
        assert_eq!(
            Gains::default().with_overrides("").unwrap(),
            Gains::default()
        );
    }

    #[test]
    fn bad_overrides_name_the_field_and_why() {
        let cases = [
            ("kx=3", "kx", "unknown"),
            ("kp=abc", "kp", "not a number"),
            ("dp=-1", "dp", "negative"),
            ("kq=NaN", "kq", "not finite"),
            ("dq=inf", "dq", "not finite"),
            ("kp", "kp", "NAME=VALUE"),
        ];
        for (text, field, why) in cases {
            let err = Gains::default().with_overrides(text).unwrap_err();
            let KdError::BadGain { field: f, reason } = &err else {
                panic!("{text}: {err:?}");
            };
            assert_eq!(f, field, "{text}");
            assert!(reason.contains(why), "{text}: {reason}");
        }
    }

    #[test]
    fn validate_rejects_negative_and_non_finite() {
        let mut g = Gains::default();
        assert!(g.validate().is_ok());
        g.dq = f32::NAN;
        assert!(g.validate().unwrap_err().to_string().contains("dq"));
        g.dq = 1.0;
        g.kp = -3.0;
        assert!(g.validate().unwrap_err().to_string().contains("kp"));
    }
}
