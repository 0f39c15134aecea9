//! The `--units` value shared by the `mocap` subcommands: a unit name or metres per unit.

use kdcap_mocap::units::{LengthUnit, UnitScale};

/// A unit given on the command line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitsArg(UnitScale);

impl UnitsArg {
    /// The scale it stands for.
    pub fn scale(self) -> UnitScale {
        self.0
    }
}

/// Parses `m`, `cm`, `mm`, `in`, `cmu` or a positive number of metres per unit.
pub fn parse_units(text: &str) -> Result<UnitsArg, String> {
    if let Some(unit) = LengthUnit::from_short_name(text) {
        return Ok(UnitsArg(UnitScale::from_unit(unit, false)));
    }
    match text.parse::<f64>() {
        Ok(m) if m.is_finite() && m > 0.0 => Ok(UnitsArg(UnitScale::explicit(m))),
        _ => Err(format!(
            "expected m, cm, mm, in, cmu or a positive number of metres per unit, got `{text}`"
        )),
    }
}
