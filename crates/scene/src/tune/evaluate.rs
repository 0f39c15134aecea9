//! One candidate's evaluation: the scene run headless with its gains, without and (for a push
//! goal) with the push, and the goal's quantities measured on the two runs.

use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use glam::Vec3;
use kdcap_kd::{ClassMultipliers, Gains};
use kdcap_physics::SegmentKind;
use serde::{Deserialize, Serialize};

use super::goal::{Goal, PushGoal};
use crate::{
    CharacterReport, Command, CommandList, GainOverrides, Run, RunObserver, RunOptions, Scene,
    SceneError, TimedCommand, World,
};

/// One point of the search: the four gains and the class multipliers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    /// kp, dp, kq, dq.
    pub gains: Gains,
    /// The multiplier per limb class.
    pub multipliers: ClassMultipliers,
}

impl Candidate {
    /// The candidate of the values in [`super::PARAMETERS`]' order, with `scope` kept.
    pub fn from_values(values: [f32; 8], scope: kdcap_kd::MultiplierScope) -> Self {
        let [kp, dp, kq, dq, feet, lower_legs, upper_legs, others] = values;
        Self {
            gains: Gains { kp, dp, kq, dq },
            multipliers: ClassMultipliers {
                feet,
                lower_legs,
                upper_legs,
                others,
                scope,
            },
        }
    }
}

/// What an evaluation measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Measures {
    /// The run without the push: RMS over bodies and steps of |p̂ − p|, metres.
    pub tracking_rms_m: f64,
    /// The run without the push: RMS joint angle error, radians.
    pub joint_rms_rad: f64,
    /// The largest distance of the pushed segment from where the unpushed run had it, metres.
    pub push_deviation_m: Option<f64>,
    /// Seconds after the push's end until the pushed segment stays within the goal's
    /// distance of the unpushed run; `None` when it never does before the run ends.
    pub recovery_s: Option<f64>,
    /// The largest horizontal distance of either foot from where the unpushed run had it,
    /// metres.
    pub feet_displacement_m: Option<f64>,
    /// Whether the character fell in either run.
    pub fell: bool,
    /// Watchdog resets over both runs.
    pub watchdog_resets: u64,
    /// The servos past their stability limit, named with segment and limit.
    pub unstable_servos: Vec<String>,
}

/// A candidate, what it measured, the goal's constraints it breaks and its cost.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// The gains evaluated.
    pub candidate: Candidate,
    /// What the runs measured.
    pub measures: Measures,
    /// Each constraint of the goal the candidate breaks, in words.
    pub violations: Vec<String>,
    /// The minimised cost: the tracking RMS (metres), plus 1 and the constraints' relative
    /// shortfalls when any is broken (so every feasible candidate beats every infeasible one).
    pub cost: f64,
}

impl Evaluation {
    /// Whether the candidate meets every constraint of the goal.
    pub fn feasible(&self) -> bool {
        self.violations.is_empty()
    }
}

/// Runs candidates of one character of one scene against a goal.
pub struct Evaluator<'a> {
    scene: &'a Scene,
    options: RunOptions,
    character: usize,
    goal: &'a Goal,
    threads: usize,
    start: Candidate,
    dt_s: f64,
}

/// What one run recorded.
struct RunRecord {
    report: CharacterReport,
    /// From the push's start: the pushed segment's centre of mass per step.
    pushed: Vec<Vec3>,
    /// From the push's start: each foot's centre of mass per step.
    feet: Vec<Vec<Vec3>>,
    unstable: Vec<String>,
}

impl<'a> Evaluator<'a> {
    /// An evaluator of character `character` (by name; `None`: the first) of `scene` run with
    /// `options` (clip or source overrides) for the goal's seconds on `threads` threads. The
    /// world is built once here, so a scene or goal that cannot run fails before any search.
    pub fn new(
        scene: &'a Scene,
        options: &RunOptions,
        character: Option<&str>,
        goal: &'a Goal,
        threads: usize,
    ) -> Result<Self, SceneError> {
        let character = match character {
            None => 0,
            Some(name) => scene
                .characters
                .iter()
                .position(|c| c.name == name)
                .ok_or_else(|| SceneError::BadOption {
                    field: "--character".to_owned(),
                    reason: format!(
                        "the scene has no character `{name}` (it has {})",
                        scene
                            .characters
                            .iter()
                            .map(|c| format!("`{}`", c.name))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                })?,
        };
        let options = RunOptions {
            seconds: Some(goal.seconds),
            ..options.clone()
        };
        let world = World::from_scene(scene, &options)?;
        let start = Candidate {
            gains: world.characters[character].controller.gains,
            multipliers: scene.characters[character].multipliers,
        };
        let evaluator = Self {
            scene,
            dt_s: world.dt_s(),
            options,
            character,
            goal,
            threads: threads.max(1),
            start,
        };
        if let Some(push) = &goal.push {
            evaluator.segments(&world, push)?;
        }
        Ok(evaluator)
    }

    /// The tuned character's index in the scene.
    pub fn character(&self) -> usize {
        self.character
    }

    /// The tuned character's gains and multipliers as the scene (with its options) has them.
    pub fn start(&self) -> Candidate {
        self.start
    }

    /// The pushed segment's and the feet's body indices in the tuned character.
    fn segments(&self, world: &World, push: &PushGoal) -> Result<(usize, Vec<usize>), SceneError> {
        let spec = world.characters[self.character].character.spec();
        let index_of = |kind: SegmentKind| spec.segments.iter().position(|s| s.kind == kind);
        let pushed = SegmentKind::from_name(&push.segment)
            .and_then(index_of)
            .ok_or_else(|| SceneError::Character {
                character: world.characters[self.character].name.clone(),
                reason: format!("the goal pushes `{}`, which it lacks", push.segment),
            })?;
        let feet = [SegmentKind::LeftFoot, SegmentKind::RightFoot]
            .into_iter()
            .filter_map(index_of)
            .collect();
        Ok((pushed, feet))
    }

    /// The scene with `candidate`'s gains and multipliers on the tuned character.
    fn scene_with(&self, candidate: &Candidate) -> Scene {
        let mut scene = self.scene.clone();
        let spec = &mut scene.characters[self.character];
        let g = candidate.gains;
        spec.gains = GainOverrides {
            kp: Some(g.kp),
            dp: Some(g.dp),
            kq: Some(g.kq),
            dq: Some(g.dq),
        };
        spec.multipliers = candidate.multipliers;
        scene
    }

    fn run(&self, candidate: &Candidate, pushed: bool) -> Result<RunRecord, SceneError> {
        let scene = self.scene_with(candidate);
        // The candidate's gains come through the scene: the run's own overrides would undo them.
        let options = RunOptions {
            preset: None,
            set: None,
            ..self.options.clone()
        };
        let mut world = World::from_scene(&scene, &options)?;
        let ci = self.character;
        let dt = world.dt_s();
        let unstable = if pushed {
            Vec::new()
        } else {
            crate::character_stability_warnings(&mut world.characters[ci], &world.physics, dt)
        };
        let mut probe = Probe {
            character: ci,
            record_from: u64::MAX,
            segments: (0, Vec::new()),
            step: 0,
            pushed: Vec::new(),
            feet: Vec::new(),
        };
        let mut commands = Vec::new();
        if let Some(push) = &self.goal.push {
            probe.segments = self.segments(&world, push)?;
            probe.feet = vec![Vec::new(); probe.segments.1.len()];
            probe.record_from = (push.at_s / dt).round() as u64;
            // The operator's own push command, so the tuned push is the one a scene or the GUI
            // gives (the reactions it starts included).
            if pushed {
                commands.push(TimedCommand {
                    at_s: push.at_s,
                    character: self.scene.characters[ci].name.clone(),
                    command: Command::Push {
                        segment: push.segment.clone(),
                        force_n: push.force(),
                        seconds: push.duration_s,
                    },
                });
            }
        }
        let commands = CommandList::new(commands, Path::new("tuning goal"));
        let report = Run::for_seconds(self.goal.seconds)
            .commands(&commands)
            .observer(&mut probe)
            .on(&mut world);
        let report = report
            .characters
            .get(ci)
            .cloned()
            .ok_or_else(|| SceneError::Character {
                character: self.scene.characters[ci].name.clone(),
                reason: "the run reported no such character".to_owned(),
            })?;
        Ok(RunRecord {
            report,
            pushed: probe.pushed,
            feet: probe.feet,
            unstable,
        })
    }

    /// Evaluates every candidate (its runs spread over the evaluator's threads); the results
    /// are in `candidates`' order and do not depend on which thread ran what.
    pub fn evaluate(&self, candidates: &[Candidate]) -> Result<Vec<Evaluation>, SceneError> {
        let runs_each = if self.goal.push.is_some() { 2 } else { 1 };
        let jobs: Vec<(usize, bool)> = (0..candidates.len())
            .flat_map(|i| (0..runs_each).map(move |r| (i, r == 1)))
            .collect();
        let records = parallel_map(&jobs, self.threads, |&(i, pushed)| {
            self.run(&candidates[i], pushed)
        });
        let mut records = records.into_iter();
        let mut out = Vec::with_capacity(candidates.len());
        for candidate in candidates {
            let plain = records.next().transpose()?;
            let pushed = if runs_each == 2 {
                records.next().transpose()?
            } else {
                None
            };
            let Some(plain) = plain else { break };
            out.push(self.judge(*candidate, &plain, pushed.as_ref()));
        }
        Ok(out)
    }

    /// The measures, violations and cost of a candidate from its runs.
    fn judge(
        &self,
        candidate: Candidate,
        plain: &RunRecord,
        pushed: Option<&RunRecord>,
    ) -> Evaluation {
        let goal = self.goal;
        let mut measures = Measures {
            tracking_rms_m: plain.report.tracking_rms_m,
            joint_rms_rad: plain.report.joint_rms_rad,
            push_deviation_m: None,
            recovery_s: None,
            feet_displacement_m: None,
            fell: plain.report.fell,
            watchdog_resets: plain.report.watchdog_resets,
            unstable_servos: plain.unstable.clone(),
        };
        let mut violations = Vec::new();
        let mut shortfall = 0.0;
        if let (Some(push), Some(run)) = (&goal.push, pushed) {
            measures.fell |= run.report.fell;
            measures.watchdog_resets += run.report.watchdog_resets;
            let dt = self.dt_s;
            let deviation: Vec<f64> = plain
                .pushed
                .iter()
                .zip(&run.pushed)
                .map(|(a, b)| f64::from(a.distance(*b)))
                .collect();
            let largest = deviation.iter().copied().fold(0.0, f64::max);
            measures.push_deviation_m = Some(largest);
            // Steps are recorded from the push's start; the recovery counts from its end.
            let last_out = deviation
                .iter()
                .rposition(|&d| d > f64::from(push.recovered_within_m));
            let recovered_at = match last_out {
                None => Some(push.at_s),
                Some(k) if k + 1 < deviation.len() => Some(push.at_s + (k + 1) as f64 * dt),
                Some(_) => None,
            };
            measures.recovery_s = recovered_at.map(|t| (t - push.end_s()).max(0.0));
            let feet = plain
                .feet
                .iter()
                .zip(&run.feet)
                .flat_map(|(a, b)| a.iter().zip(b))
                .map(|(a, b)| f64::from((*a - *b).with_y(0.0).length()))
                .fold(0.0, f64::max);
            measures.feet_displacement_m = Some(feet);
            let min_deviation = f64::from(push.min_deviation_m);
            if largest < min_deviation {
                violations.push(format!(
                    "the push moved the {} {largest:.3} m, less than {} m",
                    push.segment, push.min_deviation_m
                ));
                shortfall += (min_deviation - largest) / min_deviation.max(1e-3);
            }
            let remaining = goal.seconds - push.end_s();
            let recovery = measures
                .recovery_s
                .unwrap_or(remaining + push.recover_within_s);
            if measures
                .recovery_s
                .is_none_or(|r| r > push.recover_within_s)
            {
                violations.push(match measures.recovery_s {
                    Some(r) => format!(
                        "recovered in {r:.2} s, more than {} s",
                        push.recover_within_s
                    ),
                    None => "not recovered before the run ended".to_owned(),
                });
                shortfall += (recovery - push.recover_within_s) / push.recover_within_s.max(0.1);
            }
            if let Some(max) = goal.max_feet_displacement_m
                && feet > f64::from(max)
            {
                violations.push(format!("the feet moved {feet:.3} m, more than {max} m"));
                shortfall += (feet - f64::from(max)) / f64::from(max).max(0.01);
            }
        }
        if let Some(max) = goal.max_joint_rms_rad
            && measures.joint_rms_rad > max
        {
            violations.push(format!(
                "joint angle error {:.3} rad, more than {max} rad",
                measures.joint_rms_rad
            ));
            shortfall += (measures.joint_rms_rad - max) / max;
        }
        if measures.fell && !goal.allow_fall {
            violations.push("fell".to_owned());
            shortfall += 1.0;
        }
        if measures.watchdog_resets > 0 && !goal.allow_watchdog_resets {
            violations.push(format!("{} watchdog resets", measures.watchdog_resets));
            shortfall += measures.watchdog_resets as f64;
        }
        if goal.respect_stability && !measures.unstable_servos.is_empty() {
            violations.push(format!(
                "{} servos past their stability limit",
                measures.unstable_servos.len()
            ));
            shortfall += 0.1 * measures.unstable_servos.len() as f64;
        }
        let tracking = if measures.tracking_rms_m.is_finite() {
            measures.tracking_rms_m
        } else {
            1.0e3
        };
        let cost = if violations.is_empty() {
            tracking
        } else {
            tracking + 1.0 + shortfall
        };
        Evaluation {
            candidate,
            measures,
            violations,
            cost,
        }
    }
}

/// Sees a run: pushes in the push's window, records the pushed segment and the feet from its
/// start.
struct Probe {
    character: usize,
    /// The step from which the pushed segment and the feet are recorded (the push's start).
    record_from: u64,
    /// The pushed segment and the feet.
    segments: (usize, Vec<usize>),
    step: u64,
    pushed: Vec<Vec3>,
    feet: Vec<Vec<Vec3>>,
}

impl RunObserver for Probe {
    fn stepped(&mut self, world: &World) {
        self.step += 1;
        if self.step <= self.record_from {
            return;
        }
        let Some(c) = world.characters.get(self.character) else {
            return;
        };
        let com = |segment: usize| {
            c.character.bodies().get(segment).map_or(Vec3::ZERO, |h| {
                world.physics.rapier.bodies[*h].center_of_mass()
            })
        };
        self.pushed.push(com(self.segments.0));
        for (track, &foot) in self.feet.iter_mut().zip(&self.segments.1) {
            track.push(com(foot));
        }
    }
}

/// `f` over `items` on up to `threads` threads, results in `items`' order.
fn parallel_map<T: Sync, R: Send>(
    items: &[T],
    threads: usize,
    f: impl Fn(&T) -> R + Sync,
) -> Vec<R> {
    let next = AtomicUsize::new(0);
    let mut slots: Vec<Option<R>> = items.iter().map(|_| None).collect();
    std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads.clamp(1, items.len().max(1)))
            .map(|_| {
                scope.spawn(|| {
                    let mut done = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let Some(item) = items.get(i) else { break };
                        done.push((i, f(item)));
                    }
                    done
                })
            })
            .collect();
        for worker in workers {
            match worker.join() {
                Ok(done) => {
                    for (i, r) in done {
                        slots[i] = Some(r);
                    }
                }
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
    });
    slots.into_iter().flatten().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parallel_map_keeps_the_order() {
        let items: Vec<u64> = (0..37).collect();
        for threads in [1, 2, 5] {
            let out = parallel_map(&items, threads, |&i| i * i);
            assert_eq!(out, items.iter().map(|i| i * i).collect::<Vec<_>>());
        }
    }
}
