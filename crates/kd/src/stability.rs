//! The stability advisor: for the current gains, multipliers, masses and step, each servo's
//! margin against divergence (the explicit form) or against going dead (the stable form).
//!
//! A servo is read as the one-dimensional PD system `ẍ = −k·x − d·ẋ` stepped by semi-implicit
//! Euler (what rapier does), with `k`, `d` the gains per unit mass or inertia of the body that
//! actually moves. For the Cartesian servo that is the segment's own gains times its multiplier.
//! A joint servo's torque is scaled by the outboard inertia but its reaction turns the lighter
//! of the two bodies, so the body sees `ρ` times the nominal gains, `ρ` the joint's load ratio
//! ([`crate::KdController::joint_ratios`]).
//!
//! - The explicit form diverges unless `h·d < 2` and `h²·k + 2·h·d < 4` (the step matrix's
//!   eigenvalues leave the unit circle otherwise).
//! - The stable form never diverges; its effective gains are `k/(1 + ρ·(h·d + h²·k))` and
//!   `(h·k + d)/(1 + ρ·(h·d + h²·k))`. It goes dead when the error decays too slowly to follow
//!   a performance: the slow time constant of `ẍ = −k·x − (d + h·k)·ẋ` (the stable form's
//!   ratio of effective damping to stiffness is `h + d/k`) beyond [`DEAD_TIME_CONSTANT_S`].
//!
//! This is the one place those limits are computed: the run's warnings, the GUI and the tuner
//! all ask it.

use std::fmt;

use crate::{Gains, Multipliers, ServoMode};

/// Beyond this time constant of its error's decay (seconds) a servo no longer follows a
/// performance: a limb lags a whole movement behind.
pub const DEAD_TIME_CONSTANT_S: f32 = 1.0;

/// Which servo of a segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ServoKind {
    /// The Cartesian servo `u_K` on the segment's centre of mass.
    Cartesian,
    /// The joint servo `u_D` between the segment and its parent.
    Joint,
}

impl ServoKind {
    /// `"Cartesian"` or `"joint"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Cartesian => "Cartesian",
            Self::Joint => "joint",
        }
    }
}

/// The limit a servo is closest to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StabilityLimit {
    /// Explicit form: `h·d < 2`.
    ExplicitDamping,
    /// Explicit form: `h²·k + 2·h·d < 4`.
    ExplicitStiffness,
    /// Stable form: the error's slow time constant below [`DEAD_TIME_CONSTANT_S`].
    Dead,
}

impl StabilityLimit {
    /// The limited quantity, as written in a warning.
    pub fn quantity(self) -> &'static str {
        match self {
            Self::ExplicitDamping => "h·d",
            Self::ExplicitStiffness => "h²·k + 2·h·d",
            Self::Dead => "the error's time constant (s)",
        }
    }

    /// Which form's limit it is.
    pub fn form(self) -> &'static str {
        match self {
            Self::ExplicitDamping | Self::ExplicitStiffness => "explicit",
            Self::Dead => "stable",
        }
    }
}

/// One servo's standing against its limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoMargin {
    /// The segment (body index) the servo drives.
    pub segment: usize,
    /// Which servo.
    pub servo: ServoKind,
    /// Stiffness as the moving body sees it (multiplier and load ratio included), s⁻².
    pub stiffness_per_s2: f32,
    /// Damping as the moving body sees it, s⁻¹.
    pub damping_per_s: f32,
    /// Stable form: the effective stiffness over the nominal (1 for the explicit form).
    pub effective_fraction: f32,
    /// The limit this servo is measured against.
    pub limit: StabilityLimit,
    /// The limited quantity's value (`h·d`, `h²·k + 2·h·d` or the time constant in seconds).
    pub value: f32,
    /// The bound it must stay below.
    pub bound: f32,
}

impl ServoMargin {
    /// `1 − value/bound`: positive inside the limit, ≤ 0 at or past it.
    pub fn margin(&self) -> f32 {
        1.0 - self.value / self.bound
    }

    /// Whether the servo is at or past its limit (diverges or is dead).
    pub fn violated(&self) -> bool {
        // A NaN value counts as past the limit.
        self.value.partial_cmp(&self.bound) != Some(std::cmp::Ordering::Less)
    }
}

impl fmt::Display for ServoMargin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = match self.limit {
            StabilityLimit::ExplicitDamping | StabilityLimit::ExplicitStiffness => "diverges",
            StabilityLimit::Dead => "goes dead",
        };
        let state = if self.violated() {
            what
        } else {
            "within its limit"
        };
        write!(
            f,
            "{} servo {state}: {} = {:.3}, {} limit < {} (k {:.0} 1/s², d {:.1} 1/s",
            self.servo.name(),
            self.limit.quantity(),
            self.value,
            self.limit.form(),
            self.bound,
            self.stiffness_per_s2,
            self.damping_per_s,
        )?;
        if self.effective_fraction < 1.0 {
            write!(f, ", effective {:.0} %", 100.0 * self.effective_fraction)?;
        }
        f.write_str(")")
    }
}

/// The margin of one servo with stiffness `k`, damping `d` (already as the moving body sees
/// them: multiplier and load ratio applied), nominal-to-moving ratio `ratio`, step `h`.
/// `None` for a servo that is off (`k = d = 0`).
pub fn servo_margin(
    segment: usize,
    servo: ServoKind,
    mode: ServoMode,
    (k, d): (f32, f32),
    ratio: f32,
    h: f32,
) -> Option<ServoMargin> {
    if k <= 0.0 && d <= 0.0 {
        return None;
    }
    let base = ServoMargin {
        segment,
        servo,
        stiffness_per_s2: k,
        damping_per_s: d,
        effective_fraction: 1.0,
        limit: StabilityLimit::ExplicitDamping,
        value: 0.0,
        bound: 1.0,
    };
    Some(match mode {
        ServoMode::Explicit => {
            let damping = ServoMargin {
                limit: StabilityLimit::ExplicitDamping,
                value: h * d,
                bound: 2.0,
                ..base
            };
            let stiffness = ServoMargin {
                limit: StabilityLimit::ExplicitStiffness,
                value: h * h * k + 2.0 * h * d,
                bound: 4.0,
                ..base
            };
            if damping.margin() <= stiffness.margin() {
                damping
            } else {
                stiffness
            }
        }
        ServoMode::Stable => {
            // The nominal gains (before the load ratio) are what the stable form divides.
            let ratio = ratio.max(1.0);
            let (kn, dn) = (k / ratio, d / ratio);
            let denominator = 1.0 + ratio * (h * dn + h * h * kn);
            let time_constant = slow_time_constant(kn, dn + h * kn);
            ServoMargin {
                effective_fraction: 1.0 / denominator,
                limit: StabilityLimit::Dead,
                value: time_constant,
                bound: DEAD_TIME_CONSTANT_S,
                ..base
            }
        }
    })
}

/// The slow time constant (seconds) of `ẍ = −k·x − d·ẋ`: `2/d` underdamped, else the slow
/// root's `(d + √(d² − 4k))/(2k)` (written so that it does not cancel for d² ≫ k). Damping
/// alone (`k = 0`) holds no position and cannot go dead: 0.
fn slow_time_constant(k: f32, d: f32) -> f32 {
    if k <= 0.0 {
        return 0.0;
    }
    let discriminant = d * d - 4.0 * k;
    if discriminant < 0.0 {
        2.0 / d
    } else {
        (d + discriminant.sqrt()) / (2.0 * k)
    }
}

/// What the advisor needs of a character besides its gains: each body's multiplier factors
/// on kp and dp, each joint's load ratio, the servo form and the step. The GUI keeps one per
/// character to judge a gain change before it is made.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StabilityInputs {
    /// `(on kp, on dp)` per body ([`Multipliers::factors`]).
    pub factors: Vec<(f32, f32)>,
    /// Load ratio per body's joint with its parent (index 0, the root: 1; missing: 1).
    pub joint_ratios: Vec<f32>,
    /// The servo form.
    pub mode: ServoMode,
    /// The physics step, seconds.
    pub dt_s: f32,
}

impl StabilityInputs {
    /// Inputs for `multipliers` over `body_count` bodies, `joint_ratios`, `mode` and `dt_s`.
    pub fn new(
        multipliers: &Multipliers,
        body_count: usize,
        joint_ratios: impl IntoIterator<Item = f32>,
        mode: ServoMode,
        dt_s: f32,
    ) -> Self {
        let mut out = Self::default();
        out.fill(multipliers, body_count, joint_ratios, mode, dt_s);
        out
    }

    /// [`Self::new`] into `self`, reusing its memory.
    pub fn fill(
        &mut self,
        multipliers: &Multipliers,
        body_count: usize,
        joint_ratios: impl IntoIterator<Item = f32>,
        mode: ServoMode,
        dt_s: f32,
    ) {
        self.factors.clear();
        self.factors
            .extend((0..body_count).map(|s| multipliers.factors(s)));
        self.joint_ratios.clear();
        self.joint_ratios.extend(joint_ratios);
        self.mode = mode;
        self.dt_s = dt_s;
    }

    /// Every servo's margin at `gains`: the Cartesian servo of each body (kp, dp times its
    /// factors) and the joint servo of each non-root body (kq, dq seen through its load
    /// ratio). Off servos are left out.
    pub fn margins(&self, gains: &Gains) -> Vec<ServoMargin> {
        let (mode, h) = (self.mode, self.dt_s);
        let mut out = Vec::with_capacity(2 * self.factors.len());
        for (s, &(fk, fd)) in self.factors.iter().enumerate() {
            out.extend(servo_margin(
                s,
                ServoKind::Cartesian,
                mode,
                (gains.kp * fk, gains.dp * fd),
                1.0,
                h,
            ));
            if s > 0 {
                let ratio = self.joint_ratios.get(s).copied().unwrap_or(1.0).max(1.0);
                out.extend(servo_margin(
                    s,
                    ServoKind::Joint,
                    mode,
                    (gains.kq * ratio, gains.dq * ratio),
                    ratio,
                    h,
                ));
            }
        }
        out
    }
}

/// The servos of `margins` at or past their limit.
pub fn violations(margins: &[ServoMargin]) -> impl Iterator<Item = &ServoMargin> {
    margins.iter().filter(|m| m.violated())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ClassMultipliers, GainPreset, LimbClass};

    const H: f32 = 1.0 / 480.0;

    fn servo_margins(
        gains: &Gains,
        multipliers: &Multipliers,
        ratios: &[f32],
        body_count: usize,
        mode: ServoMode,
        h: f32,
    ) -> Vec<ServoMargin> {
        StabilityInputs::new(multipliers, body_count, ratios.iter().copied(), mode, h)
            .margins(gains)
    }

    fn leg() -> Multipliers {
        Multipliers::from_classes(
            &[
                LimbClass::Other,
                LimbClass::UpperLeg,
                LimbClass::LowerLeg,
                LimbClass::Foot,
            ],
            &ClassMultipliers::default(),
        )
    }

    #[test]
    fn explicit_feet_at_the_papers_gains_diverge_at_480_hz() {
        let m = servo_margins(
            &Gains::default(),
            &leg(),
            &[1.0; 4],
            4,
            ServoMode::Explicit,
            H,
        );
        let foot = m
            .iter()
            .find(|m| m.segment == 3 && m.servo == ServoKind::Cartesian)
            .copied();
        let foot = foot.unwrap_or_else(|| panic!("no foot servo in {m:?}"));
        // dp·125 = 3125 s⁻¹: h·d = 6.5, and h²·k + 2·h·d = 13.1 is further still past 4.
        assert!(foot.violated(), "{foot}");
        assert_eq!(foot.limit, StabilityLimit::ExplicitStiffness);
        assert_eq!(foot.damping_per_s, 3125.0);
        assert!((foot.value - (20_000.0 * H * H + 2.0 * 3125.0 * H)).abs() < 1e-3);
        assert!(foot.to_string().contains("diverges"), "{foot}");
        // The pelvis's own servo at 1× is well inside.
        assert!(!m[0].violated(), "{}", m[0]);
    }

    #[test]
    fn the_stable_form_at_every_preset_is_not_flagged() {
        for preset in GainPreset::ALL {
            let m = servo_margins(
                &preset.gains(),
                &leg(),
                &[1.0, 40.0, 40.0, 100.0],
                4,
                ServoMode::Stable,
                H,
            );
            assert!(violations(&m).next().is_none(), "{preset}: {m:?}");
        }
    }

    #[test]
    fn the_stable_form_goes_dead_under_overwhelming_damping() {
        let gains = Gains {
            kp: 10.0,
            dp: 50.0,
            kq: 450.0,
            dq: 10.0,
        };
        let m = servo_margins(
            &gains,
            &Multipliers::uniform(2),
            &[1.0, 1.0],
            2,
            ServoMode::Stable,
            H,
        );
        assert_eq!(violations(&m).count(), 2, "{m:?}");
        assert!(violations(&m).all(|m| m.servo == ServoKind::Cartesian));
        assert!(m[0].to_string().contains("goes dead"), "{}", m[0]);
    }

    #[test]
    fn a_heavy_load_ratio_pushes_the_explicit_joint_past_its_limit_and_softens_the_stable_one() {
        let one = |mode, ratio| {
            servo_margins(
                &Gains::default(),
                &Multipliers::uniform(2),
                &[1.0, ratio],
                2,
                mode,
                H,
            )
            .into_iter()
            .find(|m| m.servo == ServoKind::Joint)
        };
        let light = one(ServoMode::Explicit, 1.0).map(|m| m.violated());
        let heavy = one(ServoMode::Explicit, 200.0).map(|m| m.violated());
        assert_eq!((light, heavy), (Some(false), Some(true)));
        let stable = one(ServoMode::Stable, 200.0).map(|m| (m.violated(), m.effective_fraction));
        let (violated, fraction) = stable.unwrap_or((true, 1.0));
        assert!(!violated);
        assert!(fraction < 0.25, "{fraction}");
    }

    #[test]
    fn an_off_servo_has_no_margin() {
        let m = servo_margins(
            &GainPreset::Balloon.gains(),
            &Multipliers::uniform(2),
            &[],
            2,
            ServoMode::Explicit,
            H,
        );
        assert!(m.iter().all(|m| m.servo == ServoKind::Joint), "{m:?}");
    }
}
