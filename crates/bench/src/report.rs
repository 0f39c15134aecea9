//! The built-in benchmark of `kdcap bench`: medians of the controller, physics, full step and
//! mocap frame, and the real-time capacity.

use kdcap_mocap::monotonic_now_s;
use kdcap_scene::{Scene, median};
use serde::Serialize;

use crate::{Machine, SceneFixture, StandingCharacter, substeps_per_frame};

/// Why the benchmark could not run.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// A fixture failed to build.
    #[error("building the benchmark world failed: {0}")]
    Build(String),
    /// The scene has no character to copy.
    #[error("the scene has no character to benchmark")]
    EmptyScene,
}

/// How long to measure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BenchOptions {
    /// Steps timed per figure.
    pub steps: usize,
    /// Steps run (untimed) before timing, after the fixture settled.
    pub warmup_steps: usize,
    /// The largest character count tried for the real-time capacity.
    pub max_characters: usize,
}

impl BenchOptions {
    /// The full run: 2 s simulated per figure, up to 512 characters.
    pub const FULL: Self = Self {
        steps: 960,
        warmup_steps: 240,
        max_characters: 512,
    };
    /// A quick run (seconds): 0.1 s per figure, up to 4 characters.
    pub const QUICK: Self = Self {
        steps: 48,
        warmup_steps: 24,
        max_characters: 4,
    };
}

/// One point of the scaling curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ScalingPoint {
    /// Characters in the world.
    pub characters: usize,
    /// Median wall time of one step of the whole world, µs.
    pub step_us: f64,
}

/// The figures of `kdcap bench` (JSON field names are stable).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenchReport {
    /// Median KD controller step for one standing character (read-out, `u_K`, `u_D`), µs.
    pub controller_step_us: f64,
    /// Median rapier step for one standing character under the controller, µs.
    pub physics_step_us: f64,
    /// Median step of the default scene (source, conditioning, controller, physics,
    /// metrics), µs.
    pub full_step_us: f64,
    /// Median 120 Hz mocap frame of the default scene (all its physics substeps), µs.
    pub mocap_frame_us: f64,
    /// The largest number of characters whose median step fits in one physics step of wall
    /// time (real time at 120 Hz mocap, one core); 0 when not even one does.
    pub max_realtime_characters: usize,
    /// Whether `max_realtime_characters` is only a lower bound: the run's largest count
    /// ([`BenchOptions::max_characters`]) still kept up.
    pub max_realtime_characters_capped: bool,
    /// The physics step, seconds (the real-time budget per step).
    pub physics_dt_s: f64,
    /// Physics substeps per mocap frame.
    pub substeps_per_frame: usize,
    /// Every character count measured on the way to `max_realtime_characters`.
    pub scaling: Vec<ScalingPoint>,
    /// Steps timed per figure.
    pub steps: usize,
    /// The machine.
    pub machine: Machine,
}

impl BenchReport {
    /// The report as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// The report as a text table.
    pub fn table(&self) -> String {
        use std::fmt::Write as _;
        let mut t = String::new();
        let _ = writeln!(
            t,
            "machine: {} ({} cores)",
            self.machine.cpu_model, self.machine.cores
        );
        let _ = writeln!(
            t,
            "dt {:.6} s, {} substeps per 120 Hz frame, {} steps per figure",
            self.physics_dt_s, self.substeps_per_frame, self.steps
        );
        let _ = writeln!(t, "{:<26} {:>12}", "figure", "median");
        for (name, us) in [
            ("controller_step_us", self.controller_step_us),
            ("physics_step_us", self.physics_step_us),
            ("full_step_us", self.full_step_us),
            ("mocap_frame_us", self.mocap_frame_us),
        ] {
            let _ = writeln!(t, "{name:<26} {us:>9.2} µs");
        }
        let capacity = if self.max_realtime_characters_capped {
            format!(
                "≥ {} (the run's largest count)",
                self.max_realtime_characters
            )
        } else {
            self.max_realtime_characters.to_string()
        };
        let _ = writeln!(t, "{:<26} {capacity:>12}", "max_realtime_characters");
        for p in &self.scaling {
            let _ = writeln!(
                t,
                "  {:>3} characters: {:>9.1} µs per step ({:.2}× real time)",
                p.characters,
                p.step_us,
                self.physics_dt_s * 1e6 / p.step_us
            );
        }
        t
    }
}

/// Times `step` `steps` times after `warmup` untimed calls; the median, µs.
fn median_us(steps: usize, warmup: usize, mut step: impl FnMut()) -> f64 {
    for _ in 0..warmup {
        step();
    }
    let mut samples = Vec::with_capacity(steps);
    for _ in 0..steps {
        let t0 = monotonic_now_s();
        step();
        samples.push((monotonic_now_s() - t0) * 1e6);
    }
    median(&mut samples)
}

/// The controller and the physics step of one standing character, medians in µs.
fn standing_figures(options: &BenchOptions) -> Result<(f64, f64), BenchError> {
    let mut s = StandingCharacter::new(0.0)?;
    for _ in 0..options.warmup_steps {
        s.full_step();
    }
    let mut controller = Vec::with_capacity(options.steps);
    let mut physics = Vec::with_capacity(options.steps);
    for _ in 0..options.steps {
        let t0 = monotonic_now_s();
        std::hint::black_box(s.controller_step());
        let t1 = monotonic_now_s();
        s.physics_step();
        let t2 = monotonic_now_s();
        controller.push((t1 - t0) * 1e6);
        physics.push((t2 - t1) * 1e6);
    }
    Ok((median(&mut controller), median(&mut physics)))
}

/// Median step of `scene` with `characters` copies of its first character, µs.
fn scene_step_us(
    scene: &Scene,
    characters: usize,
    options: &BenchOptions,
) -> Result<f64, BenchError> {
    let mut f = SceneFixture::new(scene, characters)?;
    Ok(median_us(options.steps, options.warmup_steps, || f.step()))
}

/// Runs the benchmark on `scene` (normally `scenes/default.ron`).
pub fn run(scene: &Scene, options: &BenchOptions) -> Result<BenchReport, BenchError> {
    let (controller_step_us, physics_step_us) = standing_figures(options)?;
    let mut one = SceneFixture::new(scene, 1)?;
    let dt = one.world.dt_s();
    let substeps = substeps_per_frame(dt);
    let full_step_us = median_us(options.steps, options.warmup_steps, || one.step());
    let frames = options.steps.div_ceil(substeps).max(8);
    let mocap_frame_us = median_us(frames, options.warmup_steps / substeps, || one.frame());
    drop(one);

    let budget_us = dt * 1e6;
    let mut scaling = vec![ScalingPoint {
        characters: 1,
        step_us: full_step_us,
    }];
    let measure = |n: usize, scaling: &mut Vec<ScalingPoint>| -> Result<bool, BenchError> {
        let step_us = scene_step_us(scene, n, options)?;
        scaling.push(ScalingPoint {
            characters: n,
            step_us,
        });
        Ok(step_us <= budget_us)
    };
    // Doubling, then bisection between the last count that kept up and the first that did not.
    let (mut good, mut bad) = if full_step_us <= budget_us {
        (1, None)
    } else {
        (0, Some(1))
    };
    while bad.is_none() && good < options.max_characters {
        let n = (good * 2).min(options.max_characters);
        if measure(n, &mut scaling)? {
            good = n;
        } else {
            bad = Some(n);
        }
    }
    if let Some(mut bad) = bad {
        while bad - good > 1 {
            let mid = good + (bad - good) / 2;
            if measure(mid, &mut scaling)? {
                good = mid;
            } else {
                bad = mid;
            }
        }
    }
    scaling.sort_by_key(|p| p.characters);
    Ok(BenchReport {
        controller_step_us,
        physics_step_us,
        full_step_us,
        mocap_frame_us,
        max_realtime_characters: good,
        max_realtime_characters_capped: bad.is_none() && good > 0,
        physics_dt_s: dt,
        substeps_per_frame: substeps,
        scaling,
        steps: options.steps,
        machine: Machine::detect(),
    })
}
