//! The report of a headless run (`report.json`). Field names are a stable interface: other tools
//! read them. Every field is documented in `docs/report.md`.

use serde::{Deserialize, Serialize};

/// What one headless run measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Report {
    /// One entry per character, in scene order.
    pub characters: Vec<CharacterReport>,
    /// Simulated time, seconds.
    pub sim_seconds: f64,
    /// Physics step, seconds.
    pub physics_dt: f64,
    /// Physics steps taken.
    pub steps: u64,
    /// Wall-clock time the run took, seconds (measured only; it never drives the simulation).
    pub wall_seconds: f64,
    /// `sim_seconds / wall_seconds`.
    pub realtime_factor: f64,
    /// Median time of one controller step (targets, state read-out, `u_K`, `u_D` for all
    /// characters), microseconds.
    pub controller_us_median: f64,
    /// Median time of one physics step (rapier), microseconds.
    pub physics_us_median: f64,
    /// Hex hash of the final simulation state (bit patterns of every body's pose and velocity).
    pub state_hash: String,
    /// One entry per scene object (removed ones first, then the scene's in order).
    #[serde(default)]
    pub objects: Vec<crate::ObjectReport>,
    /// Object commands refused during the run (an unknown object, an object without that
    /// control).
    #[serde(default)]
    pub object_refusals: Vec<crate::objects::ObjectRefusal>,
}

/// What one run measured for one character.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CharacterReport {
    /// The character's name in the scene.
    pub name: String,
    /// Joints of the skeleton the character was built on (its source's).
    #[serde(default)]
    pub joints: u64,
    /// RMS over all bodies and steps of |p̂ − p|, metres.
    pub tracking_rms_m: f64,
    /// Largest |p̂ − p| of any body at any step, metres.
    pub tracking_max_m: f64,
    /// RMS over steps of the root (pelvis) body's |p̂ − p|, metres.
    pub root_rms_m: f64,
    /// RMS over all non-root joints and steps of the angle between q̂ and q, radians.
    pub joint_rms_rad: f64,
    /// Whether the character went down while its performance did not: its pelvis far below
    /// the performance's, or lying while the performance is upright, for more than 0.5 s.
    pub fell: bool,
    /// When the first fall began, seconds of simulation time (`None`, and absent from the
    /// JSON, when it did not fall).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fell_at_s: Option<f64>,
    /// Steps at which a non-finite state, target or servo output was met (and not applied).
    pub nan_events: u64,
    /// Largest linear speed of any body's centre of mass at any step, m/s.
    pub max_body_speed_mps: f64,
    /// Highest pelvis centre-of-mass height above the ground over the run, metres.
    pub pelvis_max_height_m: f64,
    /// Median area of the support polygon over the steps, m².
    pub support_area_m2_median: f64,
    /// Median signed balance margin over the steps with support, metres (negative: the COM
    /// projection outside the support polygon).
    pub balance_margin_m_median: f64,
    /// Share of the steps with the COM projection outside the support (or no support).
    pub com_outside_fraction: f64,
    /// Impacts above the contact-blending threshold (counted whether or not blending is on).
    pub impacts: u64,
    /// Every grasp attempt: hand, object, mode, start and end times, refusal reason.
    pub grasps: Vec<kdcap_contact::GraspRecord>,
    /// Times the simulation watchdog found the character diverged and reset it.
    #[serde(default)]
    pub watchdog_resets: u64,
    /// Seconds the live source gave no good sample for longer than 0.1 s.
    #[serde(default)]
    pub stale_seconds: f64,
    /// Samples or datagrams rejected before they could drive the character, per reason.
    #[serde(default)]
    pub samples_rejected: crate::SampleRejections,
    /// Samples that passed every check and drove the character (the start pose a live
    /// source holds until its stream begins not counted).
    #[serde(default)]
    pub samples_accepted: u64,
    /// Source discontinuities bridged (re-anchored and eased in, never teleported): loop
    /// seams, restarts, switched sources, gaps, jumps no performer makes in one frame.
    #[serde(default)]
    pub discontinuities_bridged: u64,
    /// The height added to the performance so that its floor (the lowest sole of a still foot
    /// over the last 2 s) lies on the ground, at the end of the run, metres (up positive;
    /// `root.offset_m` comes on top).
    #[serde(default)]
    pub ground_offset_m: f64,
    /// Median over the steps of the simulated soles' lowest point above the ground, metres.
    #[serde(default)]
    pub sole_height_median_m: f64,
    /// Share of the samples and feet with the foot planted: its target turned sole-flat on
    /// the floor because it stood still there (0 with `plant_feet: false`).
    #[serde(default)]
    pub feet_planted_fraction: f64,
    /// T- or A-pose reference frames at the start of the clip that were skipped.
    #[serde(default)]
    pub reference_frames_skipped: u64,
}

impl Report {
    /// The report as pretty JSON.
    pub fn to_json(&self) -> String {
        // Serialising plain numbers, strings and bools cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// The entry of the character called `name`.
    pub fn character(&self, name: &str) -> Option<&CharacterReport> {
        self.characters.iter().find(|c| c.name == name)
    }
}

/// Median of `samples` (sorted in place); 0 with none.
pub fn median(samples: &mut [f64]) -> f64 {
    if samples.is_empty() {
        return 0.0;
    }
    samples.sort_by(f64::total_cmp);
    let n = samples.len();
    if n % 2 == 1 {
        samples[n / 2]
    } else {
        0.5 * (samples[n / 2 - 1] + samples[n / 2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_has_exactly_the_documented_fields() {
        let report = Report {
            characters: vec![CharacterReport {
                name: "a".into(),
                tracking_rms_m: 0.01,
                tracking_max_m: 0.1,
                root_rms_m: 0.02,
                joint_rms_rad: 0.1,
                fell: true,
                fell_at_s: Some(2.5),
                nan_events: 0,
                max_body_speed_mps: 2.0,
                pelvis_max_height_m: 1.0,
                support_area_m2_median: 0.02,
                balance_margin_m_median: 0.03,
                com_outside_fraction: 0.0,
                impacts: 1,
                grasps: vec![kdcap_contact::GraspRecord {
                    hand: "right".into(),
                    object: "box".into(),
                    mode: kdcap_contact::GraspMode::Soft,
                    start_s: 0.5,
                    end_s: Some(1.0),
                    refused_reason: None,
                }],
                watchdog_resets: 0,
                stale_seconds: 0.0,
                samples_rejected: crate::SampleRejections::default(),
                samples_accepted: 0,
                discontinuities_bridged: 0,
                joints: 0,
                ground_offset_m: -0.05,
                sole_height_median_m: 0.001,
                feet_planted_fraction: 0.4,
                reference_frames_skipped: 1,
            }],
            sim_seconds: 1.0,
            physics_dt: 1.0 / 480.0,
            steps: 480,
            wall_seconds: 0.1,
            realtime_factor: 10.0,
            controller_us_median: 1.0,
            physics_us_median: 20.0,
            state_hash: "00".into(),
            objects: vec![crate::ObjectReport {
                name: "ball".into(),
                max_speed_mps: 2.0,
                max_height_m: 1.5,
                displacement_m: 0.3,
                gate: None,
            }],
            object_refusals: vec![crate::objects::ObjectRefusal {
                at_s: 1.0,
                object: "kite".into(),
                reason: "object: no object `kite` in the scene".into(),
            }],
        };
        let value: serde_json::Value = serde_json::from_str(&report.to_json()).unwrap();
        let mut keys: Vec<_> = value.as_object().unwrap().keys().cloned().collect();
        keys.sort();
        assert_eq!(
            keys,
            [
                "characters",
                "controller_us_median",
                "object_refusals",
                "objects",
                "physics_dt",
                "physics_us_median",
                "realtime_factor",
                "sim_seconds",
                "state_hash",
                "steps",
                "wall_seconds"
            ]
        );
        let mut ckeys: Vec<_> = value["characters"][0]
            .as_object()
            .unwrap()
            .keys()
            .cloned()
            .collect();
        ckeys.sort();
        assert_eq!(
            ckeys,
            [
                "balance_margin_m_median",
                "com_outside_fraction",
                "discontinuities_bridged",
                "feet_planted_fraction",
                "fell",
                "fell_at_s",
                "grasps",
                "ground_offset_m",
                "impacts",
                "joint_rms_rad",
                "joints",
                "max_body_speed_mps",
                "name",
                "nan_events",
                "pelvis_max_height_m",
                "reference_frames_skipped",
                "root_rms_m",
                "samples_accepted",
                "samples_rejected",
                "sole_height_median_m",
                "stale_seconds",
                "support_area_m2_median",
                "tracking_max_m",
                "tracking_rms_m",
                "watchdog_resets"
            ]
        );
        // The documentation lists every field.
        let doc = include_str!("../../../docs/report.md");
        let okeys: Vec<String> = value["objects"][0]
            .as_object()
            .unwrap()
            .keys()
            .cloned()
            .chain(["gate".to_owned()])
            .collect();
        for key in keys.iter().chain(&ckeys).chain(&okeys) {
            assert!(
                doc.contains(&format!("`{key}`")),
                "docs/report.md lacks `{key}`"
            );
        }
        let back: Report = serde_json::from_str(&report.to_json()).unwrap();
        assert_eq!(back, report);
    }

    #[test]
    fn median_of_odd_even_and_empty() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), 2.5);
        assert_eq!(median(&mut []), 0.0);
    }
}
