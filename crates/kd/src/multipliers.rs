//! Per-segment multipliers of the kinematic servo (paper §4.3): the lower body feels a multiple
//! of the gains so the ground's support reaches the character through its legs.

use serde::{Deserialize, Serialize};

use crate::KdError;

/// Which part of the leg a segment is, for the paper's default multipliers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LimbClass {
    /// A foot (toes included): 125× by default.
    Foot,
    /// A shin: 25× by default.
    LowerLeg,
    /// A thigh: 5× by default.
    UpperLeg,
    /// Every other segment: 1×.
    Other,
}

/// What a multiplier scales.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MultiplierScope {
    /// The whole Cartesian servo of the segment (kp and dp terms) — the paper's reading.
    #[default]
    Whole,
    /// Only the stiffness kp; damping stays at dp.
    KpOnly,
}

/// The multiplier per limb class; a scene file's `multipliers` entry.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ClassMultipliers {
    /// Feet (paper: 125).
    pub feet: f32,
    /// Lower legs (paper: 25).
    pub lower_legs: f32,
    /// Upper legs (paper: 5).
    pub upper_legs: f32,
    /// Every other segment (paper: 1).
    pub others: f32,
    /// What the multipliers scale.
    pub scope: MultiplierScope,
}

impl Default for ClassMultipliers {
    fn default() -> Self {
        Self {
            feet: 125.0,
            lower_legs: 25.0,
            upper_legs: 5.0,
            others: 1.0,
            scope: MultiplierScope::Whole,
        }
    }
}

impl ClassMultipliers {
    /// The multiplier of `class`.
    pub fn of(&self, class: LimbClass) -> f32 {
        match class {
            LimbClass::Foot => self.feet,
            LimbClass::LowerLeg => self.lower_legs,
            LimbClass::UpperLeg => self.upper_legs,
            LimbClass::Other => self.others,
        }
    }

    /// Checks every value is finite and ≥ 0; the error names the field.
    pub fn validate(&self) -> Result<(), KdError> {
        for (field, value) in [
            ("feet", self.feet),
            ("lower_legs", self.lower_legs),
            ("upper_legs", self.upper_legs),
            ("others", self.others),
        ] {
            check_multiplier(field, value)?;
        }
        Ok(())
    }
}

/// One multiplier per body of a character, editable at any time.
#[derive(Debug, Clone, PartialEq)]
pub struct Multipliers {
    values: Vec<f32>,
    /// What the multipliers scale.
    pub scope: MultiplierScope,
}

impl Multipliers {
    /// Multipliers for bodies of the given classes (in body order) from a class table.
    pub fn from_classes(classes: &[LimbClass], table: &ClassMultipliers) -> Self {
        Self {
            values: classes.iter().map(|&c| table.of(c)).collect(),
            scope: table.scope,
        }
    }

    /// Every body at 1×.
    pub fn uniform(body_count: usize) -> Self {
        Self {
            values: vec![1.0; body_count],
            scope: MultiplierScope::Whole,
        }
    }

    /// The multiplier of body `body` (1 for an index out of range).
    pub fn get(&self, body: usize) -> f32 {
        self.values.get(body).copied().unwrap_or(1.0)
    }

    /// Sets body `body`'s multiplier; errors on an index out of range or a bad value.
    pub fn set(&mut self, body: usize, value: f32) -> Result<(), KdError> {
        check_multiplier("multiplier", value)?;
        let count = self.values.len();
        let slot = self
            .values
            .get_mut(body)
            .ok_or(KdError::BodyOutOfRange { body, count })?;
        *slot = value;
        Ok(())
    }

    /// All multipliers in body order.
    pub fn as_slice(&self) -> &[f32] {
        &self.values
    }

    /// The factors `(on kp, on dp)` for body `body` under the current scope.
    pub fn factors(&self, body: usize) -> (f32, f32) {
        let s = self.get(body);
        match self.scope {
            MultiplierScope::Whole => (s, s),
            MultiplierScope::KpOnly => (s, 1.0),
        }
    }
}

fn check_multiplier(field: &str, value: f32) -> Result<(), KdError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(KdError::BadMultiplier {
            field: field.to_owned(),
            value,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LEG: [LimbClass; 4] = [
        LimbClass::Other,
        LimbClass::UpperLeg,
        LimbClass::LowerLeg,
        LimbClass::Foot,
    ];

    #[test]
    fn paper_defaults_per_class() {
        let m = Multipliers::from_classes(&LEG, &ClassMultipliers::default());
        assert_eq!(m.as_slice(), &[1.0, 5.0, 25.0, 125.0]);
        assert_eq!(m.factors(3), (125.0, 125.0));
    }

    #[test]
    fn kp_only_scope_leaves_damping_alone() {
        let table = ClassMultipliers {
            scope: MultiplierScope::KpOnly,
            ..ClassMultipliers::default()
        };
        let m = Multipliers::from_classes(&LEG, &table);
        assert_eq!(m.factors(3), (125.0, 1.0));
    }

    #[test]
    fn editable_and_checked() {
        let mut m = Multipliers::uniform(2);
        m.set(1, 7.0).unwrap();
        assert_eq!(m.get(1), 7.0);
        assert!(matches!(
            m.set(2, 1.0),
            Err(KdError::BodyOutOfRange { body: 2, count: 2 })
        ));
        assert!(m.set(0, f32::NAN).is_err());
        assert!(m.set(0, -1.0).is_err());
        assert_eq!(m.get(0), 1.0);
    }

    #[test]
    fn class_table_validation_names_the_field() {
        let table = ClassMultipliers {
            lower_legs: -2.0,
            ..ClassMultipliers::default()
        };
        assert!(
            table
                .validate()
                .unwrap_err()
                .to_string()
                .contains("lower_legs")
        );
    }
}
