//! Contact-driven temporal blending: an impact on a segment above a threshold softens the
//! kinematic servo of that segment and its limb chain by a factor, which eases back to full
//! strength over a recovery time — so the kinematic forces do not soak up the interaction
//! (the paper's §7) and the performance takes over again afterwards.

use kdcap_physics::CharacterSpec;
use serde::{Deserialize, Serialize};

use crate::{ColliderOwner, ContactReadout};

/// Settings of contact-driven blending (defaults documented per field).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImpactSettings {
    /// On or off (default off: the paper's behaviour).
    pub enabled: bool,
    /// Smallest normal impulse on one segment in one step that counts as an impact, N·s
    /// (default 0.5: a 0.5 kg ball at 1 m/s; standing and walking contacts stay below it).
    pub threshold_n_s: f32,
    /// Kinematic weight right after an impact (default 0.1: the servo at a tenth).
    pub factor: f32,
    /// Time to ease back to full weight, seconds (default 0.4).
    pub recovery_s: f32,
}

impl Default for ImpactSettings {
    fn default() -> Self {
        Self {
            enabled: false,
            threshold_n_s: 0.5,
            factor: 0.1,
            recovery_s: 0.4,
        }
    }
}

/// Per-segment kinematic weights driven by impacts, for one character.
#[derive(Debug, Clone)]
pub struct ImpactSoftener {
    /// The settings; may change between steps.
    pub settings: ImpactSettings,
    character: usize,
    /// Per segment, the segments its impact softens (itself, its limb's segments outboard
    /// and inboard up to the trunk).
    chains: Vec<Vec<usize>>,
    since_impact_s: Vec<f32>,
    weights: Vec<f32>,
    impacts: u64,
}

fn is_trunk(kind: kdcap_physics::SegmentKind) -> bool {
    kind.side().is_none()
}

impl ImpactSoftener {
    /// A softener for character number `character` built from `spec`.
    pub fn new(spec: &CharacterSpec, character: usize, settings: ImpactSettings) -> Self {
        let n = spec.segments.len();
        let mut chains = Vec::with_capacity(n);
        for (s, seg) in spec.segments.iter().enumerate() {
            let mut chain = vec![s];
            // Inboard along the limb (a trunk segment softens only itself and its limbs'
            // roots are not pulled in).
            let mut p = seg.parent;
            while let Some(i) = p {
                if is_trunk(spec.segments[i].kind) || is_trunk(seg.kind) {
                    break;
                }
                chain.push(i);
                p = spec.segments[i].parent;
            }
            // Outboard: every descendant on the same limb.
            for (d, other) in spec.segments.iter().enumerate().skip(s + 1) {
                let mut a = other.parent;
                while let Some(i) = a {
                    if i == s {
                        if !is_trunk(other.kind) && !is_trunk(seg.kind) {
                            chain.push(d);
                        }
                        break;
                    }
                    a = spec.segments[i].parent;
                }
            }
            chains.push(chain);
        }
        Self {
            settings,
            character,
            chains,
            since_impact_s: vec![f32::INFINITY; n],
            weights: vec![1.0; n],
            impacts: 0,
        }
    }

    /// The segments an impact on `segment` softens.
    pub fn chain(&self, segment: usize) -> &[usize] {
        self.chains.get(segment).map_or(&[], Vec::as_slice)
    }

    /// Impacts counted so far (steps in which a segment's impulse from outside the
    /// character crossed the threshold, per segment).
    pub fn impacts(&self) -> u64 {
        self.impacts
    }

    /// The kinematic weight of every segment now (1: untouched).
    pub fn weights(&self) -> &[f32] {
        &self.weights
    }

    /// Takes the contacts of the last step (of `dt_s` seconds) and updates the weights.
    pub fn update(&mut self, contacts: &ContactReadout, dt_s: f32) {
        for t in &mut self.since_impact_s {
            *t += dt_s.max(0.0);
        }
        for (s, points) in contacts.segments.iter().enumerate() {
            let impulse: f32 = points
                .iter()
                .filter(|p| {
                    !matches!(p.other, ColliderOwner::Segment { character, .. } if character == self.character)
                })
                .map(|p| p.impulse_n_s)
                .sum();
            if impulse > self.settings.threshold_n_s && impulse.is_finite() {
                self.impacts += 1;
                if let Some(chain) = self.chains.get(s) {
                    for &c in chain {
                        self.since_impact_s[c] = 0.0;
                    }
                }
            }
        }
        let ImpactSettings {
            enabled,
            factor,
            recovery_s,
            ..
        } = self.settings;
        let factor = if factor.is_finite() {
            factor.clamp(0.0, 1.0)
        } else {
            1.0
        };
        for (w, t) in self.weights.iter_mut().zip(&self.since_impact_s) {
            *w = if !enabled {
                1.0
            } else if recovery_s <= 0.0 || *t >= recovery_s {
                if *t == 0.0 { factor } else { 1.0 }
            } else {
                // Smoothstep from the factor back to 1 (no step in the servo force).
                let x = t / recovery_s;
                factor + (1.0 - factor) * x * x * (3.0 - 2.0 * x)
            };
        }
    }
}
