//! Contact-driven temporal blending: an impact on a segment above a threshold softens the
//! kinematic servo of that segment and its limb chain by a factor, which eases back to full
//! strength over a recovery time — so the kinematic forces do not soak up the interaction
//! (the paper's §7) and the performance takes over again afterwards.
//!
//! An impact is a step's normal impulse on a segment from an object or another character
//! above the threshold. The ground never strikes, and neither does a support contact (the
//! contact pushes the segment up, within 45° of vertical: a foot on a board, a hand on a
//! table), so walking and standing count none. The weight ramps down and back up along
//! smoothsteps of a phase that moves at a bounded rate, so the servo force never steps, not
//! even when a second impact comes during the recovery.

use kdcap_physics::CharacterSpec;
use serde::{Deserialize, Serialize};

use crate::{ColliderOwner, ContactPoint, ContactReadout};

/// Settings of contact-driven blending (defaults documented per field).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImpactSettings {
    /// On or off (default off: the paper's behaviour).
    pub enabled: bool,
    /// Smallest normal impulse on one segment in one step that counts as an impact, N·s
    /// (default 0.5: a 0.5 kg ball at 1 m/s).
    pub threshold_n_s: f32,
    /// Kinematic weight while softened (default 0.1: the servo at a tenth).
    pub factor: f32,
    /// Time to ramp the weight down to the factor, seconds (default 0.03).
    pub soften_s: f32,
    /// Time the weight stays at the factor after the last impact, seconds (default 0.1).
    pub hold_s: f32,
    /// Time to ease back to full weight, seconds (default 0.4).
    pub recovery_s: f32,
}

impl Default for ImpactSettings {
    fn default() -> Self {
        Self {
            enabled: false,
            threshold_n_s: 0.5,
            factor: 0.1,
            soften_s: 0.03,
            hold_s: 0.1,
            recovery_s: 0.4,
        }
    }
}

/// A contact normal (into the segment) at least this close to straight up bears the segment:
/// cos 45°.
const SUPPORT_NORMAL_MIN_Y: f32 = std::f32::consts::FRAC_1_SQRT_2;

/// Per-segment kinematic weights driven by impacts, for one character.
#[derive(Debug, Clone)]
pub struct ImpactSoftener {
    /// The settings; may change between steps.
    pub settings: ImpactSettings,
    character: usize,
    /// Per segment, the segments its impact softens (itself, its limb's segments outboard
    /// and inboard up to the trunk; for a trunk segment, the whole trunk, thighs and shins).
    chains: Vec<Vec<usize>>,
    /// Per segment, how far it is softened: 0 none, 1 down to the factor.
    phase: Vec<f32>,
    /// Per segment, how long it keeps softening (ramping down, then holding), seconds.
    hold_left_s: Vec<f32>,
    /// Per segment, whether it was struck in the last step (an impact is counted once, on
    /// the first of its steps).
    struck: Vec<bool>,
    /// Per segment, an outside disturbance (a push) to soften for as an impact, uncounted.
    disturbed: Vec<bool>,
    weights: Vec<f32>,
    impacts: u64,
}

fn is_trunk(kind: kdcap_physics::SegmentKind) -> bool {
    kind.side().is_none()
}

/// A thigh or a shin: the leg above the foot.
fn is_upper_leg_or_shin(kind: kdcap_physics::SegmentKind) -> bool {
    use kdcap_physics::SegmentKind::{LeftShin, LeftThigh, RightShin, RightThigh};
    matches!(kind, LeftThigh | RightThigh | LeftShin | RightShin)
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
            // A strike on the trunk sways the whole body over its feet: the trunk, thighs and
            // shins give (hips, knees, ankles), the feet keep the stance. The flat soles hold
            // the ankles against the floor, so with the shins held the body could bend only at
            // the hips (a 200 N, 0.1 s push on the chest gave 4.7 cm; the rounded capsule feet
            // rolled under the shins and gave 5.6 cm).
            if is_trunk(seg.kind) {
                chain.extend(
                    spec.segments
                        .iter()
                        .enumerate()
                        .filter(|(i, o)| {
                            *i != s && (is_trunk(o.kind) || is_upper_leg_or_shin(o.kind))
                        })
                        .map(|(i, _)| i),
                );
            }
            chains.push(chain);
        }
        Self {
            settings,
            character,
            chains,
            phase: vec![0.0; n],
            hold_left_s: vec![0.0; n],
            struck: vec![false; n],
            disturbed: vec![false; n],
            weights: vec![1.0; n],
            impacts: 0,
        }
    }

    /// The segments an impact on `segment` softens.
    pub fn chain(&self, segment: usize) -> &[usize] {
        self.chains.get(segment).map_or(&[], Vec::as_slice)
    }

    /// Impacts counted so far: per segment, each run of consecutive steps in which its
    /// impulse from objects or other characters, support contacts left out, crossed the
    /// threshold.
    pub fn impacts(&self) -> u64 {
        self.impacts
    }

    /// The kinematic weight of every segment now (1: untouched).
    pub fn weights(&self) -> &[f32] {
        &self.weights
    }

    /// Softens `segment`'s chain at the next update as an impact would, without counting
    /// one: a known outside force (a push) the performance cannot know about.
    pub fn disturb(&mut self, segment: usize) {
        if let Some(d) = self.disturbed.get_mut(segment) {
            *d = true;
        }
    }

    /// Whether `point` can strike: from an object or another character, and not bearing
    /// the segment up.
    fn strikes(&self, point: &ContactPoint) -> bool {
        let outside = match point.other {
            ColliderOwner::Ground => false,
            ColliderOwner::Segment { character, .. } => character != self.character,
            _ => true,
        };
        outside && point.normal.y < SUPPORT_NORMAL_MIN_Y
    }

    /// Takes the contacts of the last step (of `dt_s` seconds) and updates the weights.
    pub fn update(&mut self, contacts: &ContactReadout, dt_s: f32) {
        let dt = if dt_s.is_finite() { dt_s.max(0.0) } else { 0.0 };
        let ImpactSettings {
            enabled,
            threshold_n_s,
            factor,
            soften_s,
            hold_s,
            recovery_s,
        } = self.settings;
        for s in 0..self.chains.len() {
            let impulse: f32 = contacts.segments.get(s).map_or(0.0, |points| {
                points
                    .iter()
                    .filter(|p| self.strikes(p))
                    .map(|p| p.impulse_n_s)
                    .sum()
            });
            let struck = impulse > threshold_n_s && impulse.is_finite();
            if struck && !self.struck[s] {
                self.impacts += 1;
            }
            self.struck[s] = struck;
            if enabled && (struck || std::mem::take(&mut self.disturbed[s])) {
                for &c in &self.chains[s] {
                    self.hold_left_s[c] = soften_s.max(0.0) + hold_s.max(0.0);
                }
            }
        }
        self.disturbed.iter_mut().for_each(|d| *d = false);
        let factor = if factor.is_finite() {
            factor.clamp(0.0, 1.0)
        } else {
            1.0
        };
        let rate = |seconds: f32| {
            if seconds > 0.0 { dt / seconds } else { 1.0 }
        };
        for ((w, phase), hold) in self
            .weights
            .iter_mut()
            .zip(&mut self.phase)
            .zip(&mut self.hold_left_s)
        {
            if *hold > 0.0 {
                *phase = (*phase + rate(soften_s)).min(1.0);
                *hold = (*hold - dt).max(0.0);
            } else {
                *phase = (*phase - rate(recovery_s)).max(0.0);
            }
            let x = *phase;
            *w = 1.0 - (1.0 - factor) * x * x * (3.0 - 2.0 * x);
        }
    }
}
