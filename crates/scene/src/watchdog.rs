//! The simulation watchdog: notices when a character's simulation diverges — a non-finite body
//! state, a body faster than any performer moves, kinetic energy far above its recent level —
//! so that the character can be reset to the performance at rest and its servos eased back in.
//!
//! ```
//! use kdcap_scene::{Divergence, Watchdog, WatchdogSettings};
//! let mut dog = Watchdog::new(WatchdogSettings::default());
//! assert_eq!(dog.resets(), 0);
//! dog.record_reset("actor", 1.5, Divergence::NonFinite);
//! dog.record_reset("actor", 1.502, Divergence::NonFinite); // the same event
//! assert_eq!(dog.resets(), 1);
//! dog.record_reset("actor", 3.0, Divergence::NonFinite);
//! assert_eq!(dog.resets(), 2);
//! ```

use kdcap_physics::{Character, CharacterState, PhysicsWorld};

/// When the watchdog calls a character's simulation diverged, and how it recovers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WatchdogSettings {
    /// Off: divergence is only caught as non-finite state (which is always reset).
    pub enabled: bool,
    /// A body's centre of mass faster than this has diverged, m/s (a sprinter's foot peaks
    /// near 20 m/s).
    pub max_linear_speed_m_per_s: f32,
    /// A body turning faster than this has diverged, rad/s (a pitcher's forearm peaks near
    /// 130 rad/s).
    pub max_angular_speed_rad_per_s: f32,
    /// Kinetic energy above this many times its running baseline has blown up.
    pub energy_blowup_ratio: f64,
    /// The baseline never counts as lower than the energy of the whole body moving at this
    /// speed, m/s — so a character at rest is not reset for starting to walk.
    pub energy_floor_speed_m_per_s: f64,
    /// Time constant of the running energy baseline, seconds.
    pub baseline_time_constant_s: f64,
    /// The kinematic servo's weight right after a reset; it ramps back to the operator's
    /// setting over the controller's blend ramp time.
    pub restart_weight: f32,
    /// A divergence this soon after a reset belongs to the same event: the character is reset
    /// again but the event is not counted again (the solver can carry the diverged step's
    /// after-effects for a step or two), seconds.
    pub same_event_s: f64,
}

impl Default for WatchdogSettings {
    fn default() -> Self {
        Self {
            enabled: true,
            max_linear_speed_m_per_s: 50.0,
            max_angular_speed_rad_per_s: 300.0,
            energy_blowup_ratio: 20.0,
            energy_floor_speed_m_per_s: 3.0,
            baseline_time_constant_s: 2.0,
            restart_weight: 0.25,
            same_event_s: 0.1,
        }
    }
}

/// Why the watchdog reset a character.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Divergence {
    /// A body's position, rotation or velocity is NaN or infinite.
    NonFinite,
    /// A body's centre of mass moved faster than the limit.
    LinearSpeed {
        /// The segment (body) index.
        segment: usize,
        /// Its speed, m/s.
        speed_m_per_s: f32,
    },
    /// A body turned faster than the limit.
    AngularSpeed {
        /// The segment (body) index.
        segment: usize,
        /// Its angular speed, rad/s.
        speed_rad_per_s: f32,
    },
    /// The character's kinetic energy rose far above its running baseline.
    EnergyBlowUp {
        /// Kinetic energy now, joules.
        energy_j: f64,
        /// The baseline it was compared with, joules.
        baseline_j: f64,
    },
}

impl std::fmt::Display for Divergence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NonFinite => write!(f, "non-finite body state"),
            Self::LinearSpeed {
                segment,
                speed_m_per_s,
            } => write!(f, "body {segment} moves at {speed_m_per_s:.1} m/s"),
            Self::AngularSpeed {
                segment,
                speed_rad_per_s,
            } => write!(f, "body {segment} turns at {speed_rad_per_s:.1} rad/s"),
            Self::EnergyBlowUp {
                energy_j,
                baseline_j,
            } => write!(
                f,
                "kinetic energy {energy_j:.0} J against a baseline of {baseline_j:.0} J"
            ),
        }
    }
}

/// The watchdog of one character: its energy baseline and its resets.
#[derive(Debug, Clone)]
pub struct Watchdog {
    /// The limits and the recovery.
    pub settings: WatchdogSettings,
    baseline_j: Option<f64>,
    resets: u64,
    last_reset: Option<(f64, Divergence)>,
}

impl Watchdog {
    /// A watchdog with `settings` and no baseline yet.
    pub fn new(settings: WatchdogSettings) -> Self {
        Self {
            settings,
            baseline_j: None,
            resets: 0,
            last_reset: None,
        }
    }

    /// Divergence events so far (each reset the character; see
    /// [`WatchdogSettings::same_event_s`]).
    pub fn resets(&self) -> u64 {
        self.resets
    }

    /// The time (simulated, s) of the latest reset and the cause of its event.
    pub fn last_reset(&self) -> Option<(f64, Divergence)> {
        self.last_reset
    }

    /// Judges `character`'s state read after a step (`state`, and its bodies in `world`): the
    /// divergence, or `None` (and the energy baseline moves toward the present energy).
    pub fn check(
        &mut self,
        character: &Character,
        world: &PhysicsWorld,
        state: &CharacterState,
    ) -> Option<Divergence> {
        let finite = state.segments.iter().all(|s| {
            s.com_m.is_finite()
                && s.com_velocity_m_per_s.is_finite()
                && s.rotation.is_finite()
                && s.angular_velocity_rad_per_s.is_finite()
        });
        if !finite {
            return Some(Divergence::NonFinite);
        }
        if !self.settings.enabled {
            return None;
        }
        let limits = &self.settings;
        for (segment, s) in state.segments.iter().enumerate() {
            let speed = s.com_velocity_m_per_s.length();
            if speed > limits.max_linear_speed_m_per_s {
                return Some(Divergence::LinearSpeed {
                    segment,
                    speed_m_per_s: speed,
                });
            }
            let turn = s.angular_velocity_rad_per_s.length();
            if turn > limits.max_angular_speed_rad_per_s {
                return Some(Divergence::AngularSpeed {
                    segment,
                    speed_rad_per_s: turn,
                });
            }
        }
        let energy_j = character.kinetic_energy_j(world);
        let total_mass: f64 = character.spec().segments.iter().map(|s| s.mass_kg).sum();
        let floor_j = 0.5 * total_mass * limits.energy_floor_speed_m_per_s.powi(2);
        let baseline_j = self.baseline_j.unwrap_or(energy_j).max(floor_j);
        if energy_j > limits.energy_blowup_ratio * baseline_j {
            return Some(Divergence::EnergyBlowUp {
                energy_j,
                baseline_j,
            });
        }
        let alpha = (f64::from(world.dt_s()) / limits.baseline_time_constant_s).clamp(0.0, 1.0);
        let old = self.baseline_j.unwrap_or(energy_j);
        self.baseline_j = Some(old + (energy_j - old) * alpha);
        None
    }

    /// Counts a reset of the character `name` at simulated time `at_s` for `divergence` (unless
    /// it continues the latest event), logs it and forgets the energy baseline (the reset put
    /// the character at rest).
    pub fn record_reset(&mut self, name: &str, at_s: f64, divergence: Divergence) {
        self.baseline_j = None;
        if let Some((last_s, _)) = self.last_reset
            && (at_s - last_s).abs() <= self.settings.same_event_s
        {
            tracing::debug!(
                character = name,
                at_s,
                "still diverging ({divergence}): reset again"
            );
            self.last_reset = Some((at_s, divergence));
            return;
        }
        self.resets += 1;
        self.last_reset = Some((at_s, divergence));
        tracing::warn!(
            character = name,
            at_s,
            resets = self.resets,
            "simulation diverged ({divergence}): reset to the performance pose at rest"
        );
    }
}

/// Puts `character` at rest on `poses`, raised out of the floor if a capsule would sink into it
/// (the solver would throw it out), and forgets the joints' accumulated impulses (the solver
/// would otherwise warm-start the next step with the impulses of the diverged one).
pub(crate) fn reset_at_rest(
    character: &Character,
    world: &mut PhysicsWorld,
    poses: &kdcap_physics::SegmentPoses,
) {
    character.teleport(world, poses, None);
    let lift = crate::driven::lift_onto_floor(character.lowest_point_y_m(world));
    if lift != glam::Vec3::ZERO {
        let mut raised = poses.clone();
        for o in &mut raised.origins_m {
            *o += lift;
        }
        character.teleport(world, &raised, None);
    }
    for segment in 0..character.bodies().len() {
        if let Some(handle) = character.joint(segment)
            && let Some(joint) = world.rapier.impulse_joints.get_mut(handle, true)
        {
            joint.impulses = Default::default();
        }
    }
}
