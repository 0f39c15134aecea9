//! A compiled performance: a script planned for a skeleton, sampled at any time.

use std::path::Path;

use kdcap_mocap::{Pose, Skeleton};

use crate::body::BodySolver;
use crate::plan::{Plan, compile};
use crate::skeleton::{Proportions, humanoid_skeleton};
use crate::{Script, ScriptError};

/// A script compiled for the built-in skeleton of a given height; [`Performance::pose_at`]
/// is a pure function of time.
#[derive(Debug, Clone, PartialEq)]
pub struct Performance {
    solver: BodySolver,
    plan: Plan,
}

impl Performance {
    /// Plans `script` for a performer `height_m` tall.
    pub fn new(script: &Script, height_m: f32) -> Result<Self, ScriptError> {
        if !(height_m.is_finite() && (0.5..=5.0).contains(&height_m)) {
            return Err(ScriptError::Height { height_m });
        }
        let body = Proportions::from_height(height_m);
        let plan = compile(script, body)?;
        Ok(Self {
            solver: BodySolver::new(humanoid_skeleton(height_m), body),
            plan,
        })
    }

    /// Parses and plans a RON script.
    pub fn from_ron(text: &str, height_m: f32) -> Result<Self, ScriptError> {
        Self::new(&Script::from_ron(text)?, height_m)
    }

    /// Reads, parses and plans a RON script file; errors name the file.
    pub fn from_file(path: &Path, height_m: f32) -> Result<Self, ScriptError> {
        let text = std::fs::read_to_string(path).map_err(|error| ScriptError::Io {
            path: path.to_owned(),
            error,
        })?;
        Self::from_ron(&text, height_m).map_err(|err| ScriptError::InFile {
            path: path.to_owned(),
            error: Box::new(err),
        })
    }

    /// The skeleton every pose is on (metres, Y up, facing +Z).
    pub fn skeleton(&self) -> &Skeleton {
        self.solver.skeleton()
    }

    /// The performance's duration, seconds.
    pub fn duration_s(&self) -> f64 {
        f64::from(self.plan.duration_s)
    }

    /// The pose at `time_s` seconds (clamped to `[0, duration]`).
    pub fn pose_at(&self, time_s: f64) -> Pose {
        let mut pose = Pose::rest(self.skeleton());
        self.pose_into(time_s, &mut pose);
        pose
    }

    /// The pose at `time_s` into `pose` (reusing its storage).
    pub fn pose_into(&self, time_s: f64, pose: &mut Pose) {
        self.solver.pose_into(&self.plan, time_s as f32, pose);
    }

    /// The time intervals (seconds) in which foot `side` (0 = left, 1 = right) is planted: on
    /// the floor and still.
    pub fn stance_intervals(&self, side: usize) -> Vec<(f64, f64)> {
        self.plan.feet[side % 2]
            .planted_intervals(self.plan.duration_s)
            .into_iter()
            .map(|(a, b)| (f64::from(a), f64::from(b)))
            .collect()
    }

    /// The body proportions of the performer.
    pub fn proportions(&self) -> Proportions {
        self.solver.proportions()
    }

    /// Poses sampled at `rate_hz` from 0 to the duration inclusive.
    pub fn sample(&self, rate_hz: f64) -> Vec<Pose> {
        let frames = (self.duration_s() * rate_hz).floor() as usize + 1;
        (0..frames)
            .map(|i| self.pose_at(i as f64 / rate_hz))
            .collect()
    }
}
