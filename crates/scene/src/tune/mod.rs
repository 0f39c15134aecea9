//! Gain auto-tuning: the operator states the intent as a [`Goal`] (measured quantities), and a
//! search over kp, dp, kq, dq and the class multipliers finds gains that meet it, by
//! deterministic headless runs of the scene ([`Evaluator`]).
//!
//! The search is a Nelder–Mead simplex ([`NelderMead`]) over the logarithms of the
//! parameters, each scaled into `[0, 1]` by its range. Nelder–Mead needs no gradient (a run's
//! outcome has none worth the name: a fall is a step) and few evaluations in eight dimensions.
//! A candidate's runs (with and without the goal's push) and each batch of candidates (the
//! initial simplex, a shrink) run in parallel; results are gathered in order, so the outcome
//! depends on the seed alone.

mod evaluate;
mod goal;
mod nelder_mead;

pub use evaluate::{Candidate, Evaluation, Evaluator, Measures};
pub use goal::{Goal, PARAMETERS, PushGoal, Range, Ranges, start_values};
pub use nelder_mead::NelderMead;

use serde::{Deserialize, Serialize};

use crate::SceneError;

/// Where a search stands, after each batch.
#[derive(Debug, Clone, PartialEq)]
pub struct Progress<'a> {
    /// Candidates evaluated so far.
    pub evaluated: usize,
    /// The budget.
    pub budget: usize,
    /// The best candidate so far.
    pub best: &'a Evaluation,
}

/// A finished search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TuneReport {
    /// The seed of the search.
    pub seed: u64,
    /// The budget, candidates.
    pub budget: usize,
    /// The search range of each parameter, by name.
    pub ranges: Vec<(String, Range)>,
    /// The scene's own gains, evaluated first.
    pub start: Evaluation,
    /// The best candidate (the start when nothing beat it).
    pub best: Evaluation,
    /// Every candidate in evaluation order, the start first.
    pub candidates: Vec<Evaluation>,
    /// Wall-clock seconds of the search (measured only).
    pub wall_seconds: f64,
}

impl TuneReport {
    /// The report as pretty JSON.
    pub fn to_json(&self) -> String {
        // Plain numbers, strings and bools: serialising cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

/// Maps the free parameters between box units and values: `low·(high/low)^u`.
struct Space {
    ranges: [Range; 8],
    start: [f32; 8],
    free: Vec<usize>,
    scope: kdcap_kd::MultiplierScope,
}

impl Space {
    fn to_unit(&self, values: &[f32; 8]) -> Vec<f64> {
        self.free
            .iter()
            .map(|&i| {
                let (low, high) = self.ranges[i];
                let v = f64::from(values[i].clamp(low, high));
                (v / f64::from(low)).ln() / (f64::from(high) / f64::from(low)).ln()
            })
            .collect()
    }

    fn candidate(&self, unit: &[f64]) -> Candidate {
        let mut values = self.start;
        for (&i, &u) in self.free.iter().zip(unit) {
            let (low, high) = (f64::from(self.ranges[i].0), f64::from(self.ranges[i].1));
            values[i] = (low * (high / low).powf(u.clamp(0.0, 1.0))) as f32;
        }
        Candidate::from_values(values, self.scope)
    }
}

/// Searches gains for `evaluator`'s goal with `search`, calling `progress` after each batch.
/// The start (the scene's gains, as given) is the first candidate; a parameter whose range is
/// empty (a zero gain with no range in the goal, or `low == high`) stays fixed.
pub fn tune(
    evaluator: &Evaluator<'_>,
    goal: &Goal,
    search: &NelderMead,
    mut progress: impl FnMut(Progress<'_>),
) -> Result<TuneReport, SceneError> {
    let clock = std::time::Instant::now();
    let start = evaluator.start();
    let start_values = start_values(&start.gains, &start.multipliers);
    let ranges = goal.ranges.resolve(&start.gains, &start.multipliers);
    let free = (0..8)
        .filter(|&i| ranges[i].0 > 0.0 && ranges[i].0 < ranges[i].1)
        .collect();
    let space = Space {
        ranges,
        start: start_values,
        free,
        scope: start.multipliers.scope,
    };
    let mut candidates: Vec<Evaluation> = Vec::new();
    let mut best: Option<usize> = None;
    let unit_start = space.to_unit(&start_values);
    search.minimise(&unit_start, |points| {
        let batch: Vec<Candidate> = if candidates.is_empty() {
            // The start is evaluated exactly as given (not as its clamped image).
            std::iter::once(start)
                .chain(points[1..].iter().map(|p| space.candidate(p)))
                .collect()
        } else {
            points.iter().map(|p| space.candidate(p)).collect()
        };
        let evaluations = evaluator.evaluate(&batch)?;
        let costs = evaluations.iter().map(|e| e.cost).collect();
        for e in evaluations {
            candidates.push(e);
            let i = candidates.len() - 1;
            if best.is_none_or(|b| candidates[i].cost < candidates[b].cost) {
                best = Some(i);
            }
        }
        if let Some(b) = best {
            progress(Progress {
                evaluated: candidates.len(),
                budget: search.budget,
                best: &candidates[b],
            });
        }
        Ok::<_, SceneError>(costs)
    })?;
    let (Some(first), Some(b)) = (candidates.first().cloned(), best) else {
        return Err(SceneError::BadOption {
            field: "--budget".to_owned(),
            reason: "no candidate was evaluated".to_owned(),
        });
    };
    Ok(TuneReport {
        seed: search.seed,
        budget: search.budget,
        ranges: PARAMETERS
            .iter()
            .zip(ranges)
            .map(|(n, r)| ((*n).to_owned(), r))
            .collect(),
        start: first,
        best: candidates[b].clone(),
        candidates,
        wall_seconds: clock.elapsed().as_secs_f64(),
    })
}
