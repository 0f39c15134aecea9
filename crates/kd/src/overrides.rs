//! Gain overrides: any subset of the four gains put on top of others, written `kp=200,dq=12`
//! on the command line and in command files, or as a struct in scene files.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::{Gains, KdError};

/// Gains to put on top of others: only the ones written change.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GainOverrides {
    /// Cartesian stiffness per unit mass, s⁻².
    pub kp: Option<f32>,
    /// Cartesian damping per unit mass, s⁻¹.
    pub dp: Option<f32>,
    /// Joint stiffness per unit inertia, s⁻².
    pub kq: Option<f32>,
    /// Joint damping per unit inertia, s⁻¹.
    pub dq: Option<f32>,
}

impl GainOverrides {
    /// Every gain of `gains` (replacing all four).
    pub fn all(gains: Gains) -> Self {
        Self {
            kp: Some(gains.kp),
            dp: Some(gains.dp),
            kq: Some(gains.kq),
            dq: Some(gains.dq),
        }
    }

    /// `base` with these overrides applied.
    pub fn apply(&self, base: Gains) -> Gains {
        Gains {
            kp: self.kp.unwrap_or(base.kp),
            dp: self.dp.unwrap_or(base.dp),
            kq: self.kq.unwrap_or(base.kq),
            dq: self.dq.unwrap_or(base.dq),
        }
    }

    /// Checks that every gain written is finite and non-negative; the error names the first
    /// bad field.
    pub fn validate(&self) -> Result<(), KdError> {
        for (field, value) in self.fields() {
            if let Some(value) = value {
                crate::gains::check_gain(field, value)?;
            }
        }
        Ok(())
    }

    /// [`GainOverrides::apply`] after [`GainOverrides::validate`].
    pub fn apply_checked(&self, base: Gains) -> Result<Gains, KdError> {
        self.validate()?;
        Ok(self.apply(base))
    }

    /// `(name, value)` of each gain, in the order kp, dp, kq, dq.
    fn fields(&self) -> [(&'static str, Option<f32>); 4] {
        [
            ("kp", self.kp),
            ("dp", self.dp),
            ("kq", self.kq),
            ("dq", self.dq),
        ]
    }

    fn slot(&mut self, name: &str) -> Option<&mut Option<f32>> {
        match name {
            "kp" => Some(&mut self.kp),
            "dp" => Some(&mut self.dp),
            "kq" => Some(&mut self.kq),
            "dq" => Some(&mut self.dq),
            _ => None,
        }
    }

    /// Reads `kp=200,dq=12` (any subset, any order, spaces allowed; a later one wins) calling
    /// `check(name, value)` on each value as it is read.
    pub(crate) fn parse_with(
        text: &str,
        check: impl Fn(&str, f32) -> Result<(), KdError>,
    ) -> Result<Self, KdError> {
        let mut out = Self::default();
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (name, value) = item.split_once('=').ok_or_else(|| KdError::BadGain {
                field: item.to_owned(),
                reason: "expected NAME=VALUE (kp, dp, kq or dq)".to_owned(),
            })?;
            let name = name.trim();
            let value_text = value.trim();
            let value: f32 = value_text.parse().map_err(|_| KdError::BadGain {
                field: name.to_owned(),
                reason: format!("`{value_text}` is not a number"),
            })?;
            let slot = out.slot(name).ok_or_else(|| KdError::BadGain {
                field: name.to_owned(),
                reason: "unknown gain (expected kp, dp, kq or dq)".to_owned(),
            })?;
            check(name, value)?;
            *slot = Some(value);
        }
        Ok(out)
    }
}

/// Reads the text form without checking the values (see [`GainOverrides::validate`]): a
/// command file holding `kp=-1` reads, and its check says why it cannot run.
impl FromStr for GainOverrides {
    type Err = KdError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::parse_with(s, |_, _| Ok(()))
    }
}

/// The text form, `kp=…,dp=…` with the gains written in that order; `{}` writes each `f32`
/// so that it reads back exactly.
impl fmt::Display for GainOverrides {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut first = true;
        for (name, value) in self.fields() {
            if let Some(value) = value {
                if !first {
                    f.write_str(",")?;
                }
                write!(f, "{name}={value}")?;
                first = false;
            }
        }
        Ok(())
    }
}

/// Serde in the text form (`Gains("kp=300,dq=20")` in a command file).
pub mod text_form {
    use serde::{Deserialize, Deserializer, Serializer};

    use super::GainOverrides;

    /// Writes `overrides` as its text.
    pub fn serialize<S: Serializer>(overrides: &GainOverrides, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(overrides)
    }

    /// Reads the text; a name or number that does not read is an error saying which.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<GainOverrides, D::Error> {
        let text = String::deserialize(d)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_form_reads_back_what_it_writes() {
        let o: GainOverrides = " dq = 12.5, kp=0.1 ".parse().unwrap();
        assert_eq!(
            o,
            GainOverrides {
                kp: Some(0.1),
                dq: Some(12.5),
                ..GainOverrides::default()
            }
        );
        assert_eq!(o.to_string(), "kp=0.1,dq=12.5");
        assert_eq!(o.to_string().parse::<GainOverrides>().unwrap(), o);
        let all = GainOverrides::all(Gains::default());
        assert_eq!(all.to_string(), "kp=160,dp=25,kq=450,dq=10");
        assert_eq!(GainOverrides::default().to_string(), "");
    }

    #[test]
    fn values_are_checked_apart_from_reading() {
        let o: GainOverrides = "kp=-1".parse().unwrap();
        let err = o.apply_checked(Gains::default()).unwrap_err().to_string();
        assert!(err.contains("kp") && err.contains("negative"), "{err}");
        let err = "kq=fast".parse::<GainOverrides>().unwrap_err().to_string();
        assert!(err.contains("kq") && err.contains("not a number"), "{err}");
    }
}
