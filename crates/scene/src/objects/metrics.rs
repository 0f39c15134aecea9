//! What a run measures of each object (`report.json`'s `objects`).

use glam::Vec3;
use serde::{Deserialize, Serialize};

/// One object's figures over the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectReport {
    /// The object's name in the scene.
    pub name: String,
    /// Largest speed of its centre of mass at any step, m/s.
    pub max_speed_mps: f64,
    /// Highest centre-of-mass height above the ground at any step, metres.
    pub max_height_m: f64,
    /// Distance from its starting centre of mass to its last one, metres.
    pub displacement_m: f64,
    /// For a slalom gate: whether (and when) the watched object passed it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gate: Option<GateReport>,
}

/// Whether a gate was passed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GateReport {
    /// The object the gate watches.
    pub watch: String,
    /// Whether it passed.
    pub passed: bool,
    /// When it first passed, simulated seconds.
    pub passed_at_s: Option<f64>,
}

/// Running figures of one object.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ObjectMetrics {
    start_m: Vec3,
    last_m: Vec3,
    max_speed_m_per_s: f32,
    max_height_m: f32,
}

impl ObjectMetrics {
    pub(crate) fn new(start_m: Vec3) -> Self {
        Self {
            start_m,
            last_m: start_m,
            max_speed_m_per_s: 0.0,
            max_height_m: start_m.y,
        }
    }

    /// Records one step: centre of mass (world, m) and its velocity (m/s); non-finite
    /// values are skipped.
    pub(crate) fn record(&mut self, com_m: Vec3, velocity_m_per_s: Vec3) {
        if !(com_m.is_finite() && velocity_m_per_s.is_finite()) {
            return;
        }
        self.last_m = com_m;
        self.max_height_m = self.max_height_m.max(com_m.y);
        self.max_speed_m_per_s = self.max_speed_m_per_s.max(velocity_m_per_s.length());
    }

    pub(crate) fn report(&self, name: &str, gate: Option<GateReport>) -> ObjectReport {
        ObjectReport {
            name: name.to_owned(),
            max_speed_mps: f64::from(self.max_speed_m_per_s),
            max_height_m: f64::from(self.max_height_m),
            displacement_m: f64::from(self.start_m.distance(self.last_m)),
            gate,
        }
    }
}
