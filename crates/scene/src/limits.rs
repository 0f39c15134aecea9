//! The physical ranges every number from a scene file, a command file, a command or a run
//! option must be in before it reaches the physics, and the rules for names: one place, used
//! by the scene parser, the command parser and the CLI's flags (the table in
//! `scenes/README.md` lists the same values).
//!
//! Past these ranges rapier and parry misbehave (a box with half extents of 1e20 m panics in
//! parry's EPA), the run never ends (a step of 1e-9 s) or the numbers are no longer about a
//! person in a room (a character at scale 1e6, an object at 1e38 m).
//!
//! ```
//! use kdcap_scene::limits;
//! assert!(limits::OBJECT_SIZE_M.check(0.1).is_ok());
//! assert_eq!(
//!     limits::OBJECT_SIZE_M.check(1e20).unwrap_err().to_string(),
//!     "1e20 is outside [0.001, 1000] m"
//! );
//! assert!(limits::check_name("gate_1").is_ok());
//! assert!(limits::check_name("evil\u{202e}txt").is_err());
//! ```

use glam::Vec3;

/// A closed range of a physical quantity, with its unit for messages (the lower end is open
/// where `open_below`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// The smallest value allowed (excluded where `open_below`).
    pub min: f64,
    /// The largest value allowed.
    pub max: f64,
    /// Whether `min` itself is refused.
    pub open_below: bool,
    /// The unit, for messages (`m`, `s`).
    pub unit: &'static str,
}

impl Range {
    const fn closed(min: f64, max: f64, unit: &'static str) -> Self {
        Self {
            min,
            max,
            open_below: false,
            unit,
        }
    }

    /// Whether `value` is in the range (NaN is not).
    pub fn contains(&self, value: f64) -> bool {
        let above = if self.open_below {
            value > self.min
        } else {
            value >= self.min
        };
        above && value <= self.max
    }

    /// `Ok` for a value in the range; otherwise why not (`1e20 is outside [0.001, 1000] m`).
    pub fn check<T>(&self, value: T) -> Result<(), RangeError>
    where
        T: Into<f64> + Copy + std::fmt::Display + std::fmt::LowerExp,
    {
        if self.contains(value.into()) {
            return Ok(());
        }
        Err(RangeError {
            axis: None,
            value: readable(value),
            range: *self,
        })
    }

    /// [`Range::check`] of every component of `v` (`y: 1e38 is outside …`).
    pub fn check_vec3(&self, v: Vec3) -> Result<(), RangeError> {
        for (axis, value) in ["x", "y", "z"].into_iter().zip(v.to_array()) {
            self.check(value).map_err(|e| RangeError {
                axis: Some(axis),
                ..e
            })?;
        }
        Ok(())
    }
}

impl std::fmt::Display for Range {
    /// `[0.001, 1000] m`, `(0, 86400] s`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let open = if self.open_below { '(' } else { '[' };
        write!(f, "{open}{}, {}]", self.min, self.max)?;
        if !self.unit.is_empty() {
            write!(f, " {}", self.unit)?;
        }
        Ok(())
    }
}

/// A value outside its [`Range`] (or NaN).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{value} is outside {range}", axis.map(|a| format!("{a}: ")).unwrap_or_default())]
pub struct RangeError {
    /// The component of a vector that is out of range (`x`, `y`, `z`), if the value is one.
    pub axis: Option<&'static str>,
    /// The value as written in the message (exponent form where huge or tiny).
    pub value: String,
    /// The range it is outside.
    pub range: Range,
}

/// A UDP port that cannot be listened on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("{port} is not a port to listen on (use 1 to 65535)")]
pub struct PortError {
    /// The port (0).
    pub port: u16,
}

/// Why a character's or an object's name is refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NameError {
    /// Blank.
    #[error("must not be empty")]
    Empty,
    /// Longer than [`MAX_NAME_CHARS`].
    #[error("{chars} characters; a name has at most {MAX_NAME_CHARS}")]
    TooLong {
        /// Its length, characters.
        chars: usize,
    },
    /// Holds a control or bidirectional-text control character.
    #[error("holds the control character U+{:04X}; names are printable text", u32::from(*.character))]
    ControlCharacter {
        /// The first such character.
        character: char,
    },
}

/// `value` as written, in exponent form where it is huge or tiny (`1e20`, not twenty digits).
fn readable<T: Into<f64> + Copy + std::fmt::Display + std::fmt::LowerExp>(value: T) -> String {
    let magnitude = value.into().abs();
    if magnitude >= 1e6 || (magnitude > 0.0 && magnitude < 1e-3) {
        format!("{value:e}")
    } else {
        value.to_string()
    }
}

/// The physics step, seconds: 10 kHz to 50 Hz (`physics_dt_s`, `--dt`).
pub const PHYSICS_DT_S: Range = Range::closed(1e-4, 0.02, "s");

/// The length of a run, simulated seconds: at most a day (`--seconds`, a take's `seconds`).
pub const RUN_S: Range = Range {
    min: 0.0,
    max: 86_400.0,
    open_below: true,
    unit: "s",
};

/// When a command applies, simulated seconds (`at_s`): within a run's longest length.
pub const COMMAND_TIME_S: Range = Range::closed(0.0, 86_400.0, "s");

/// A size of an object: half extents, radii, rope lengths, metres (1 mm to 1 km).
pub const OBJECT_SIZE_M: Range = Range::closed(1e-3, 1e3, "m");

/// A capsule's half height (0: a sphere), metres.
pub const HALF_HEIGHT_M: Range = Range::closed(0.0, 1e3, "m");

/// A scale factor of a mesh or a buoyancy size (1/1000 to 1000).
pub const SHAPE_SCALE: Range = Range::closed(1e-3, 1e3, "");

/// Every coordinate of a position (objects, joint anchors, `Move`, a character's root
/// offset), world metres: within 10 km of the origin.
pub const POSITION_M: Range = Range::closed(-1e4, 1e4, "m");

/// Every component of an initial velocity, m/s (about three times the speed of sound).
pub const VELOCITY_M_PER_S: Range = Range::closed(-1e3, 1e3, "m/s");

/// A character's size factor: from 1/20 (a 9 cm figure) to 20 (a 35 m giant).
pub const CHARACTER_SCALE: Range = Range::closed(0.05, 20.0, "");

/// A character's mass at scale 1, kg.
pub const CHARACTER_MASS_KG: Range = Range::closed(1.0, 1e4, "kg");

/// An object's mass, kg (a gram to a thousand tonnes).
pub const OBJECT_MASS_KG: Range = Range::closed(1e-3, 1e6, "kg");

/// An object's density, kg/m³ (lighter than air to denser than osmium).
pub const DENSITY_KG_PER_M3: Range = Range::closed(1e-2, 1e5, "kg/m³");

/// Every component of a push's force, newtons (a heavy shove is a few hundred).
pub const PUSH_FORCE_N: Range = Range::closed(-1e5, 1e5, "N");

/// How long a push acts, seconds (at least one step; at most a minute).
pub const PUSH_S: Range = Range {
    min: 0.0,
    max: 60.0,
    open_below: true,
    unit: "s",
};

/// The longest name of a character or an object, characters.
pub const MAX_NAME_CHARS: usize = 64;

/// Checks a UDP port of a scene source: 0 (any port the OS picks) cannot be sent to.
pub fn check_port(port: u16) -> Result<(), PortError> {
    if port == 0 {
        return Err(PortError { port });
    }
    Ok(())
}

/// Checks a character's or an object's name: not blank, at most [`MAX_NAME_CHARS`]
/// characters, no control characters (NUL, newlines, escapes) and no bidirectional-text
/// controls (U+202E and its kind, which make a name print as another).
pub fn check_name(name: &str) -> Result<(), NameError> {
    if name.trim().is_empty() {
        return Err(NameError::Empty);
    }
    let chars = name.chars().count();
    if chars > MAX_NAME_CHARS {
        return Err(NameError::TooLong { chars });
    }
    if let Some(character) = name.chars().find(|&c| c.is_control() || is_bidi_control(c)) {
        return Err(NameError::ControlCharacter { character });
    }
    Ok(())
}

/// The Unicode bidirectional formatting characters (embeddings, overrides, isolates, marks).
fn is_bidi_control(c: char) -> bool {
    matches!(c, '\u{061C}' | '\u{200E}' | '\u{200F}' | '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_refuse_out_of_range_and_nan() {
        assert!(PHYSICS_DT_S.check(1.0 / 480.0).is_ok());
        assert_eq!(
            PHYSICS_DT_S.check(1e-9).unwrap_err().to_string(),
            "1e-9 is outside [0.0001, 0.02] s"
        );
        assert!(
            RUN_S
                .check(0.0)
                .unwrap_err()
                .to_string()
                .contains("(0, 86400] s")
        );
        assert!(RUN_S.check(86_400.0).is_ok());
        assert!(RUN_S.check(f64::NAN).is_err());
        assert!(OBJECT_SIZE_M.check(f32::INFINITY).is_err());
        assert_eq!(
            POSITION_M
                .check_vec3(Vec3::new(0.0, 1e38, 0.0))
                .unwrap_err()
                .to_string(),
            "y: 1e38 is outside [-10000, 10000] m"
        );
        assert!(CHARACTER_SCALE.check(1e6).is_err());
        assert!(SHAPE_SCALE.check(14.0).is_ok());
    }

    #[test]
    fn names_are_printable_and_short() {
        for good in ["actor", "gate_1", "Ünïcødé ok", "small/left"] {
            assert!(check_name(good).is_ok(), "{good}");
        }
        for bad in [
            "",
            "  ",
            "a\0b",
            "a\nb",
            "x\u{202E}gpj.exe",
            "\u{2066}a",
            "\u{1b}[31m",
        ] {
            assert!(check_name(bad).is_err(), "{bad:?}");
        }
        assert!(check_name(&"a".repeat(MAX_NAME_CHARS)).is_ok());
        assert!(check_name(&"a".repeat(MAX_NAME_CHARS + 1)).is_err());
        assert!(check_port(0).is_err() && check_port(9763).is_ok());
        assert_eq!(
            check_port(0).unwrap_err().to_string(),
            "0 is not a port to listen on (use 1 to 65535)"
        );
        assert_eq!(
            check_name("a\nb"),
            Err(NameError::ControlCharacter { character: '\n' })
        );
        assert_eq!(
            check_name("a\nb").unwrap_err().to_string(),
            "holds the control character U+000A; names are printable text"
        );
    }
}
