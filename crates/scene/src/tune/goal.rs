//! The tuning goal file: what the operator wants of the gains, as measured quantities.

use std::path::{Path, PathBuf};

use glam::Vec3;
use kdcap_kd::{ClassMultipliers, Gains};
use kdcap_physics::SegmentKind;
use serde::{Deserialize, Serialize};

use crate::SceneError;

/// What the tuned gains must achieve (a `goal.ron`; `docs/tuning.md` describes the fields).
///
/// The tracking RMS of the run without the push is minimised; every other entry is a
/// constraint the tuned gains must meet.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Goal {
    /// Simulated seconds of each evaluation run.
    pub seconds: f64,
    /// A push on one segment, measured against the same run without it.
    #[serde(default)]
    pub push: Option<PushGoal>,
    /// The most either foot may be moved (horizontally) by the push, metres.
    #[serde(default)]
    pub max_feet_displacement_m: Option<f32>,
    /// The most the joint angle error (RMS over joints and steps of the run without the push)
    /// may be, radians: keeps a search for position tracking from stiffening the Cartesian
    /// servo at the joints' expense.
    #[serde(default)]
    pub max_joint_rms_rad: Option<f64>,
    /// Whether the character may fall (default: no).
    #[serde(default)]
    pub allow_fall: bool,
    /// Whether the watchdog may reset the character (default: no).
    #[serde(default)]
    pub allow_watchdog_resets: bool,
    /// Whether every servo must stay within its stability limit (default: yes).
    #[serde(default = "yes")]
    pub respect_stability: bool,
    /// The search ranges; a parameter left out searches a factor of 4 either side of the
    /// scene's value (a zero value stays zero).
    #[serde(default)]
    pub ranges: Ranges,
}

fn yes() -> bool {
    true
}

/// A push: `force_n` on `segment` for `duration_s` from `at_s`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PushGoal {
    /// The segment pushed, by its name (`chest`, `pelvis`, `left_hand`, …).
    #[serde(default = "chest")]
    pub segment: String,
    /// When the push starts, seconds of simulation time.
    pub at_s: f64,
    /// How long it lasts, seconds.
    pub duration_s: f64,
    /// The force, world axes (y up), newtons.
    pub force_n: (f32, f32, f32),
    /// The pushed segment must deviate at least this far from the unpushed run, metres
    /// (compliance: the push must show).
    #[serde(default)]
    pub min_deviation_m: f32,
    /// Within this long after the push ends the segment must be back within
    /// `recovered_within_m` of the unpushed run, seconds.
    pub recover_within_s: f64,
    /// How close counts as recovered, metres (default 2 cm).
    #[serde(default = "two_cm")]
    pub recovered_within_m: f32,
}

fn chest() -> String {
    SegmentKind::Chest.name().to_owned()
}

fn two_cm() -> f32 {
    0.02
}

impl PushGoal {
    /// The force as a vector.
    pub fn force(&self) -> Vec3 {
        Vec3::new(self.force_n.0, self.force_n.1, self.force_n.2)
    }

    /// When the push ends, seconds.
    pub fn end_s(&self) -> f64 {
        self.at_s + self.duration_s
    }
}

/// A search range `(low, high)`; `low == high` fixes the parameter.
pub type Range = (f32, f32);

/// The search range of each tuned parameter (`None`: around the scene's value).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Ranges {
    /// kp, s⁻².
    pub kp: Option<Range>,
    /// dp, s⁻¹.
    pub dp: Option<Range>,
    /// kq, s⁻².
    pub kq: Option<Range>,
    /// dq, s⁻¹.
    pub dq: Option<Range>,
    /// The feet's multiplier.
    pub feet: Option<Range>,
    /// The lower legs' multiplier.
    pub lower_legs: Option<Range>,
    /// The upper legs' multiplier.
    pub upper_legs: Option<Range>,
    /// Every other segment's multiplier.
    pub others: Option<Range>,
}

/// The names of the tuned parameters, in [`Ranges::resolve`]'s order.
pub const PARAMETERS: [&str; 8] = [
    "kp",
    "dp",
    "kq",
    "dq",
    "feet",
    "lower_legs",
    "upper_legs",
    "others",
];

/// The largest multiplier a range may reach (what a multiplier command accepts).
const MAX_MULTIPLIER: f32 = 1000.0;
/// The largest gain a range may reach.
const MAX_GAIN: f32 = 1.0e5;

impl Ranges {
    /// The range of every parameter of [`PARAMETERS`], starting from `gains` and `multipliers`.
    pub fn resolve(&self, gains: &Gains, multipliers: &ClassMultipliers) -> [Range; 8] {
        let start = start_values(gains, multipliers);
        let given = self.as_array();
        let mut out = [(0.0, 0.0); 8];
        for (i, slot) in out.iter_mut().enumerate() {
            let cap = if i < 4 { MAX_GAIN } else { MAX_MULTIPLIER };
            *slot = given[i].unwrap_or((start[i] / 4.0, (start[i] * 4.0).min(cap)));
        }
        out
    }

    fn as_array(&self) -> [Option<Range>; 8] {
        [
            self.kp,
            self.dp,
            self.kq,
            self.dq,
            self.feet,
            self.lower_legs,
            self.upper_legs,
            self.others,
        ]
    }
}

/// The parameters of [`PARAMETERS`] as `gains` and `multipliers` hold them.
pub fn start_values(gains: &Gains, multipliers: &ClassMultipliers) -> [f32; 8] {
    [
        gains.kp,
        gains.dp,
        gains.kq,
        gains.dq,
        multipliers.feet,
        multipliers.lower_legs,
        multipliers.upper_legs,
        multipliers.others,
    ]
}

impl Goal {
    /// Reads and checks a goal file.
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        let text = crate::file_limits::read_scene_text(path)?;
        Self::parse(&text, path)
    }

    /// Parses and checks goal text; `origin` names it in errors.
    pub fn parse(text: &str, origin: &Path) -> Result<Self, SceneError> {
        let goal: Self = crate::file_limits::ron_options()
            .from_str(text)
            .map_err(|e| SceneError::Syntax {
                path: origin.to_owned(),
                line: e.position.line,
                col: e.position.col,
                message: crate::file_limits::syntax_message(&e.code),
            })?;
        goal.validate()
            .map_err(|(field, reason)| invalid(origin, field, reason))?;
        Ok(goal)
    }

    /// Checks values serde can't; the error is `(field path, reason)`.
    fn validate(&self) -> Result<(), (String, String)> {
        let field = |f: &str| f.to_owned();
        if !(self.seconds.is_finite() && self.seconds > 0.0 && self.seconds <= 600.0) {
            return Err((
                field("seconds"),
                format!("{} must be in (0, 600]", self.seconds),
            ));
        }
        if let Some(feet) = self.max_feet_displacement_m
            && !(feet.is_finite() && feet >= 0.0)
        {
            return Err((
                field("max_feet_displacement_m"),
                format!("{feet} must be finite and ≥ 0"),
            ));
        }
        if let Some(joint) = self.max_joint_rms_rad
            && !(joint.is_finite() && joint > 0.0)
        {
            return Err((
                field("max_joint_rms_rad"),
                format!("{joint} must be finite and > 0"),
            ));
        }
        if let Some(push) = &self.push {
            push.validate(self.seconds)
                .map_err(|(f, reason)| (format!("push.{f}"), reason))?;
        }
        for (name, range) in PARAMETERS.iter().zip(self.ranges.as_array()) {
            let Some((low, high)) = range else { continue };
            let cap = if name.len() == 2 {
                MAX_GAIN
            } else {
                MAX_MULTIPLIER
            };
            if !(low.is_finite() && high.is_finite() && low > 0.0 && low <= high && high <= cap) {
                return Err((
                    format!("ranges.{name}"),
                    format!("({low}, {high}) must have 0 < low ≤ high ≤ {cap}"),
                ));
            }
        }
        Ok(())
    }
}

impl PushGoal {
    fn validate(&self, seconds: f64) -> Result<(), (String, String)> {
        if SegmentKind::from_name(&self.segment).is_none() {
            let names: Vec<&str> = SegmentKind::ALL.iter().map(|k| k.name()).collect();
            return Err((
                "segment".to_owned(),
                format!(
                    "no segment `{}` (one of {})",
                    self.segment,
                    names.join(", ")
                ),
            ));
        }
        if !(self.at_s.is_finite() && self.at_s >= 0.0 && self.at_s < seconds) {
            return Err((
                "at_s".to_owned(),
                format!("{} must be in [0, seconds = {seconds})", self.at_s),
            ));
        }
        if !(self.duration_s.is_finite() && self.duration_s > 0.0 && self.end_s() <= seconds) {
            return Err((
                "duration_s".to_owned(),
                format!(
                    "{} must be > 0 and end by seconds = {seconds}",
                    self.duration_s
                ),
            ));
        }
        if !self.force().is_finite() || self.force().length() > 1.0e5 {
            return Err((
                "force_n".to_owned(),
                "must be finite and at most 100 kN".to_owned(),
            ));
        }
        for (name, value) in [
            ("min_deviation_m", self.min_deviation_m),
            ("recovered_within_m", self.recovered_within_m),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err((name.to_owned(), format!("{value} must be finite and ≥ 0")));
            }
        }
        if !(self.recover_within_s.is_finite() && self.recover_within_s >= 0.0) {
            return Err((
                "recover_within_s".to_owned(),
                format!("{} must be finite and ≥ 0", self.recover_within_s),
            ));
        }
        Ok(())
    }
}

fn invalid(path: &Path, field: String, reason: String) -> SceneError {
    SceneError::Invalid {
        path: PathBuf::from(path),
        field,
        reason,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Goal, SceneError> {
        Goal::parse(text, Path::new("goal.ron"))
    }

    const PUSH: &str = "(seconds: 4, push: (at_s: 1, duration_s: 0.1, force_n: (200, 0, 0), \
                        min_deviation_m: 0.05, recover_within_s: 1.5), max_feet_displacement_m: 0.03)";

    #[test]
    fn a_goal_parses_with_defaults() {
        let goal = parse(PUSH).unwrap_or_else(|e| panic!("{e}"));
        let push = goal.push.clone().unwrap_or_else(|| panic!("no push"));
        assert_eq!(push.segment, "chest");
        assert_eq!(push.recovered_within_m, 0.02);
        assert!(goal.respect_stability && !goal.allow_fall);
        let ranges = goal
            .ranges
            .resolve(&Gains::default(), &ClassMultipliers::default());
        assert_eq!(ranges[0], (40.0, 640.0));
        assert_eq!(ranges[4], (31.25, 500.0));
    }

    #[test]
    fn bad_values_name_their_field_path() {
        for (text, field) in [
            ("(seconds: -1)", "seconds"),
            (
                "(seconds: 4, push: (segment: \"tail\", at_s: 1, duration_s: 0.1, force_n: (1, 0, 0), recover_within_s: 1))",
                "push.segment",
            ),
            (
                "(seconds: 4, push: (at_s: 3.95, duration_s: 0.1, force_n: (1, 0, 0), recover_within_s: 1))",
                "push.duration_s",
            ),
            (
                "(seconds: 4, push: (at_s: 1, duration_s: 0.1, force_n: (inf, 0, 0), recover_within_s: 1))",
                "push.force_n",
            ),
            ("(seconds: 4, ranges: (kq: (500, 100)))", "ranges.kq"),
            ("(seconds: 4, ranges: (feet: (0, 100)))", "ranges.feet"),
            (
                "(seconds: 4, max_feet_displacement_m: -0.1)",
                "max_feet_displacement_m",
            ),
        ] {
            match parse(text) {
                Ok(goal) => panic!("{text} parsed: {goal:?}"),
                Err(e) => {
                    assert!(
                        matches!(&e, SceneError::Invalid { field: f, .. } if f == field),
                        "{e}"
                    );
                    assert!(e.to_string().starts_with("goal.ron: "), "{e}");
                }
            }
        }
        let syntax = parse("(seconds: 4, bogus: 1)")
            .map(|_| ())
            .map_err(|e| e.to_string());
        assert!(
            matches!(&syntax, Err(m) if m.contains("goal.ron:1:") && m.contains("bogus")),
            "{syntax:?}"
        );
    }
}
