//! A deterministic Nelder–Mead search in the unit box `[0, 1]ⁿ`, its points handed out in
//! batches so that a batch's evaluations can run in parallel.
//!
//! The seed only shapes the initial simplex (each axis's step size and sign); the rest is the
//! textbook method (reflection 1, expansion 2, contraction ½, shrink ½) with ties broken by
//! evaluation order, so the same seed and costs give the same points whatever ran them.

/// The search's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NelderMead {
    /// Seeds the initial simplex.
    pub seed: u64,
    /// The most points evaluated, the start included.
    pub budget: usize,
    /// The initial simplex's step along each axis, in box units (jittered by ±25 %).
    pub initial_step: f64,
    /// Stop when every vertex lies within this of the best (box units).
    pub tolerance: f64,
}

impl Default for NelderMead {
    fn default() -> Self {
        Self {
            seed: 1,
            budget: 60,
            initial_step: 0.2,
            tolerance: 1e-3,
        }
    }
}

/// `SplitMix64`: a tiny, well-mixed generator, enough to jitter a simplex reproducibly.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn clamp_unit(x: Vec<f64>) -> Vec<f64> {
    x.into_iter().map(|v| v.clamp(0.0, 1.0)).collect()
}

/// `a + t·(b − a)`, clamped into the box.
fn along(a: &[f64], b: &[f64], t: f64) -> Vec<f64> {
    clamp_unit(a.iter().zip(b).map(|(a, b)| a + t * (b - a)).collect())
}

impl NelderMead {
    /// Minimises from `start` (box units). `evaluate` gets each batch of points and returns
    /// their costs in order; it is called with at most `budget` points in all. Returns every
    /// point evaluated with its cost, in evaluation order.
    pub fn minimise<E>(
        &self,
        start: &[f64],
        mut evaluate: impl FnMut(&[Vec<f64>]) -> Result<Vec<f64>, E>,
    ) -> Result<Vec<(Vec<f64>, f64)>, E> {
        let n = start.len();
        let mut history: Vec<(Vec<f64>, f64)> = Vec::new();
        let mut run = |points: Vec<Vec<f64>>, history: &mut Vec<(Vec<f64>, f64)>| {
            let costs = evaluate(&points)?;
            let first = history.len();
            history.extend(points.into_iter().zip(costs));
            Ok::<_, E>(first)
        };
        let budget = self.budget.max(1);
        // The initial simplex: the start and one step along each axis.
        let mut rng = SplitMix64(self.seed);
        let mut simplex_points = vec![clamp_unit(start.to_vec())];
        for axis in 0..n.min(budget - 1) {
            let mut p = simplex_points[0].clone();
            let step = self.initial_step * (0.75 + 0.5 * rng.next_unit());
            let sign = if rng.next_unit() < 0.5 { -1.0 } else { 1.0 };
            let mut v = p[axis] + sign * step;
            if !(0.0..=1.0).contains(&v) {
                v = p[axis] - sign * step;
            }
            p[axis] = v.clamp(0.0, 1.0);
            simplex_points.push(p);
        }
        let first = run(simplex_points, &mut history)?;
        if n == 0 || history.len() < n + 1 {
            return Ok(history);
        }
        // Vertices as indices into the history.
        let mut simplex: Vec<usize> = (first..=first + n).collect();
        loop {
            simplex.sort_by(|&a, &b| history[a].1.total_cmp(&history[b].1).then(a.cmp(&b)));
            let best = simplex[0];
            let worst = simplex[n];
            let spread = simplex.iter().skip(1).fold(0.0_f64, |m, &v| {
                history[v]
                    .0
                    .iter()
                    .zip(&history[best].0)
                    .fold(m, |m, (a, b)| m.max((a - b).abs()))
            });
            if spread < self.tolerance || history.len() >= budget {
                return Ok(history);
            }
            let mut centroid = vec![0.0; n];
            for &v in &simplex[..n] {
                for (c, x) in centroid.iter_mut().zip(&history[v].0) {
                    *c += x / n as f64;
                }
            }
            let worst_point = history[worst].0.clone();
            let (f_best, f_second, f_worst) =
                (history[best].1, history[simplex[n - 1]].1, history[worst].1);
            let r = run(vec![along(&centroid, &worst_point, -1.0)], &mut history)?;
            let f_r = history[r].1;
            if f_r < f_best {
                if history.len() >= budget {
                    simplex[n] = r;
                    continue;
                }
                let e = run(vec![along(&centroid, &worst_point, -2.0)], &mut history)?;
                simplex[n] = if history[e].1 < f_r { e } else { r };
                continue;
            }
            if f_r < f_second {
                simplex[n] = r;
                continue;
            }
            if history.len() >= budget {
                return Ok(history);
            }
            let (towards, f_towards) = if f_r < f_worst {
                (history[r].0.clone(), f_r)
            } else {
                (worst_point, f_worst)
            };
            let c = run(vec![along(&centroid, &towards, 0.5)], &mut history)?;
            if history[c].1 < f_towards {
                simplex[n] = c;
                continue;
            }
            // Shrink towards the best: n new points, one batch.
            let room = budget.saturating_sub(history.len());
            if room < n {
                return Ok(history);
            }
            let best_point = history[best].0.clone();
            let points = simplex[1..]
                .iter()
                .map(|&v| along(&best_point, &history[v].0, 0.5))
                .collect();
            let first = run(points, &mut history)?;
            for (k, slot) in simplex[1..].iter_mut().enumerate() {
                *slot = first + k;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bowl(points: &[Vec<f64>]) -> Vec<f64> {
        points
            .iter()
            .map(|p| {
                p.iter()
                    .enumerate()
                    .map(|(i, x)| (x - 0.3 - 0.1 * i as f64).powi(2))
                    .sum()
            })
            .collect()
    }

    fn best(history: &[(Vec<f64>, f64)]) -> (Vec<f64>, f64) {
        history
            .iter()
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .cloned()
            .unwrap_or_default()
    }

    #[test]
    fn finds_a_bowls_minimum_within_budget_and_in_the_box() {
        let search = NelderMead {
            budget: 400,
            ..NelderMead::default()
        };
        let mut batches = Vec::new();
        let history = search
            .minimise(&[0.9, 0.9, 0.9], |p| {
                batches.push(p.len());
                Ok::<_, ()>(bowl(p))
            })
            .unwrap_or_default();
        assert!(history.len() <= 400);
        assert_eq!(batches[0], 4, "the initial simplex is one batch");
        let (x, f) = best(&history);
        assert!(f < 1e-5, "{x:?} {f}");
        assert!(
            history
                .iter()
                .flat_map(|h| &h.0)
                .all(|v| (0.0..=1.0).contains(v))
        );
    }

    #[test]
    fn the_same_seed_gives_the_same_points_and_another_seed_other_ones() {
        let run = |seed| {
            NelderMead {
                seed,
                budget: 30,
                ..NelderMead::default()
            }
            .minimise(&[0.5, 0.5], |p| Ok::<_, ()>(bowl(p)))
            .unwrap_or_default()
        };
        assert_eq!(run(7), run(7));
        assert_ne!(run(7)[1].0, run(8)[1].0);
        assert_eq!(run(7).len(), 30);
    }

    #[test]
    fn errors_stop_the_search() {
        let out = NelderMead::default().minimise(&[0.5], |_| Err::<Vec<f64>, _>("no"));
        assert_eq!(out, Err("no"));
    }
}
