//! The contact side of a driven character (`kdcap-contact`): contact read-out, balance,
//! impact softening, support-aware multipliers and grasps, and their report figures.

use kdcap_contact::{
    Balance, BalanceEstimator, ColliderRegistry, ContactReadout, GraspSettings, Grasps,
    ImpactSettings, ImpactSoftener, SupportMultiplierSettings, SupportMultipliers, SupportSettings,
};
use kdcap_kd::KdController;
use kdcap_physics::{Character, CharacterState, PhysicsWorld};

use crate::binned_median::BinnedMedian;

/// The report's support areas are medians over `[0, 2]` m² in 1 cm² bins.
fn support_area_series() -> BinnedMedian {
    BinnedMedian::new(0.0, 2.0, 20_000)
}

/// The report's balance margins are medians over `[-1, 1]` m in 0.1 mm bins.
fn balance_margin_series() -> BinnedMedian {
    BinnedMedian::new(-1.0, 1.0, 20_000)
}

/// Contacts, balance and grasps of one character, updated every step.
#[derive(Debug, Clone)]
pub struct CharacterContacts {
    /// The contacts of the last step.
    pub readout: ContactReadout,
    /// The balance after the last step.
    pub balance: Balance,
    /// Contact-driven blending (off by default).
    pub softener: ImpactSoftener,
    /// Support-aware multipliers (off by default).
    pub support_multipliers: SupportMultipliers,
    /// The two hands' grasps.
    pub grasps: Grasps,
    /// The kinematic servos' lift bounded by the support (see [`crate::reactions`]).
    pub honest_support: crate::reactions::HonestSupport,
    /// When each hand's performance left its grasp (see [`crate::let_go`]).
    pub(crate) let_go: crate::let_go::LetGo,
    estimator: BalanceEstimator,
    areas_m2: BinnedMedian,
    margins_m: BinnedMedian,
    outside_steps: u64,
    steps: u64,
}

impl CharacterContacts {
    /// The contact state of character number `index` driven by `controller`.
    pub(crate) fn new(character: &Character, index: usize, controller: &KdController) -> Self {
        let spec = character.spec();
        Self {
            readout: ContactReadout::new(spec.segments.len()),
            balance: Balance::default(),
            softener: ImpactSoftener::new(spec, index, ImpactSettings::default()),
            support_multipliers: SupportMultipliers::new(
                spec,
                index,
                SupportMultiplierSettings::default(),
                controller.multipliers.as_slice(),
            ),
            grasps: Grasps::new(GraspSettings::default()),
            honest_support: crate::reactions::HonestSupport::default(),
            let_go: crate::let_go::LetGo::default(),
            estimator: BalanceEstimator::new(spec, index, SupportSettings::default()),
            areas_m2: support_area_series(),
            margins_m: balance_margin_series(),
            outside_steps: 0,
            steps: 0,
        }
    }

    /// Before the controller runs: impact softening into the controller's per-body blend
    /// weights, support-aware multipliers into its multipliers, soft grasp springs into the
    /// world.
    pub(crate) fn drive(&self, controller: &mut KdController, world: &mut PhysicsWorld) {
        if self.softener.settings.enabled {
            for (s, w) in self.softener.weights().iter().enumerate() {
                controller.blend.set_body_weight(s, *w, 0.0);
            }
        }
        if self.support_multipliers.active() {
            for (s, m) in self.support_multipliers.values().iter().enumerate() {
                // Values are finite and ≥ 1 by construction; a refusal leaves the old one.
                let _ = controller.multipliers.set(s, *m);
            }
        }
        self.grasps.apply(world);
    }

    /// After a step: reads the contacts, updates balance, softening and multipliers, and
    /// records the report figures.
    pub(crate) fn observe(
        &mut self,
        world: &PhysicsWorld,
        registry: &ColliderRegistry,
        character: &Character,
        state: &CharacterState,
    ) {
        let dt = world.dt_s();
        self.readout.read(world, registry, character);
        self.estimator
            .update(state, &self.readout, &mut self.balance);
        self.softener.update(&self.readout, dt);
        self.support_multipliers.update(world, &self.readout, dt);
        self.steps += 1;
        self.areas_m2.push(f64::from(self.balance.support_area_m2));
        if let Some(m) = self.balance.margin_m {
            self.margins_m.push(f64::from(m));
        }
        if self.balance.com_outside() {
            self.outside_steps += 1;
        }
    }

    /// Median support polygon area over the steps, m² (to 0.5 cm²).
    pub fn support_area_m2_median(&self) -> f64 {
        self.areas_m2.median()
    }

    /// Median balance margin over the steps that had support, metres (to 0.05 mm).
    pub fn balance_margin_m_median(&self) -> f64 {
        self.margins_m.median()
    }

    /// Share of the steps with the COM projection outside the support (or no support).
    pub fn com_outside_fraction(&self) -> f64 {
        if self.steps == 0 {
            0.0
        } else {
            self.outside_steps as f64 / self.steps as f64
        }
    }
}
