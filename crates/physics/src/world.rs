//! The physics world: rapier's pipeline with a ground plane, gravity and a fixed step.

use glam::Vec3;
use rapier3d::dynamics::RigidBodyCcd;
use rapier3d::prelude::{ColliderBuilder, ColliderHandle, RigidBodyBuilder, RigidBodyHandle};

/// Settings of a [`PhysicsWorld`].
#[derive(Debug, Clone, PartialEq)]
pub struct WorldSettings {
    /// Fixed physics step, seconds (default 1/480 s).
    pub dt_s: f32,
    /// Gravity, m/s² (default 9.81 down −Y).
    pub gravity_m_per_s2: Vec3,
    /// rapier solver iterations per step (default 2; rapier's default is 4).
    pub solver_iterations: usize,
    /// The ground plane y = 0 with this friction coefficient; `None` for no ground.
    pub ground_friction: Option<f32>,
    /// rapier's contact prediction distance, metres: surfaces closer than this get
    /// (speculative) contact constraints. Default 0.0125 m: at dt = 1/480 s that still covers
    /// approach speeds up to 6 m/s within one step, five times what rapier's own default
    /// (0.02 m) covers at its 1/60 s, and stays under the 16 mm by which the hanging hands miss
    /// the pelvis (0.02 m made those near misses solver work every step). 0.01 m cost the same
    /// but let a collapsing character's toe spin up to 353 rad/s in the soak (giant scene,
    /// balloon gains on the ground).
    pub prediction_distance_m: f32,
    /// Runs rapier's continuous collision detection only in the steps where some dynamic body
    /// may move fast enough for it (default true; see [`PhysicsWorld::step`]); `false` runs it
    /// in every step, as rapier does. The motion is the same bit for bit unless a body goes
    /// from under half rapier's fast-body threshold to over it within one step.
    pub ccd_only_when_fast: bool,
}

impl Default for WorldSettings {
    fn default() -> Self {
        Self {
            dt_s: 1.0 / 480.0,
            gravity_m_per_s2: Vec3::new(0.0, -9.81, 0.0),
            solver_iterations: 2,
            ground_friction: Some(1.0),
            prediction_distance_m: DEFAULT_PREDICTION_DISTANCE_M,
            ccd_only_when_fast: true,
        }
    }
}

/// [`WorldSettings::prediction_distance_m`]'s default, metres.
const DEFAULT_PREDICTION_DISTANCE_M: f32 = 0.0125;

/// The share of rapier's fast-body threshold at which [`PhysicsWorld::step`] turns CCD on:
/// rapier calls a body fast (and sweeps it) when a point of it moves more than half its thinnest
/// extent within the step, judged on the solved motion; the step judges before the solve, from
/// the velocities and the queued forces, so it asks for half that to leave room for the
/// contact and joint impulses of the step.
const CCD_MARGIN: f32 = 0.5;

/// Half the thickness of the ground box, metres (its top face is y = 0).
const GROUND_HALF_THICKNESS_M: f32 = 0.5;
/// Half the width of the ground box, metres.
const GROUND_HALF_WIDTH_M: f32 = 500.0;

/// rapier's world (bodies, colliders, joints, pipeline) stepped at a fixed dt.
///
/// Forces and torques added to bodies act for the next [`PhysicsWorld::step`] only: the step
/// clears every body's user forces afterwards (rapier itself would keep them).
/// Same inputs in the same order give the same state bit for bit ([`PhysicsWorld::state_hash`]).
pub struct PhysicsWorld {
    /// The rapier world; add scene objects here.
    pub rapier: rapier3d::prelude::PhysicsWorld,
    ground: Option<(RigidBodyHandle, ColliderHandle)>,
    steps: u64,
    ccd_only_when_fast: bool,
}

impl std::fmt::Debug for PhysicsWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PhysicsWorld")
            .field("bodies", &self.rapier.bodies.len())
            .field("dt_s", &self.dt_s())
            .field("steps", &self.steps)
            .finish_non_exhaustive()
    }
}

impl PhysicsWorld {
    /// A world with `settings`.
    pub fn new(settings: &WorldSettings) -> Self {
        let mut rapier = rapier3d::prelude::PhysicsWorld::new();
        rapier.gravity = settings.gravity_m_per_s2;
        rapier.integration_parameters.dt = settings.dt_s;
        rapier.integration_parameters.num_solver_iterations = settings.solver_iterations.max(1);
        // rapier multiplies it by `length_unit` (1: metres); NaN becomes 0.
        rapier.integration_parameters.normalized_prediction_distance =
            settings.prediction_distance_m.max(0.0);
        let ground = settings.ground_friction.map(|friction| {
            let body = rapier
                .bodies
                .insert(RigidBodyBuilder::fixed().translation(Vec3::new(
                    0.0,
                    -GROUND_HALF_THICKNESS_M,
                    0.0,
                )));
            let collider = rapier.colliders.insert_with_parent(
                ColliderBuilder::cuboid(
                    GROUND_HALF_WIDTH_M,
                    GROUND_HALF_THICKNESS_M,
                    GROUND_HALF_WIDTH_M,
                )
                .friction(friction),
                body,
                &mut rapier.bodies,
            );
            (body, collider)
        });
        Self {
            rapier,
            ground,
            steps: 0,
            ccd_only_when_fast: settings.ccd_only_when_fast,
        }
    }

    /// The fixed step, seconds.
    pub fn dt_s(&self) -> f32 {
        self.rapier.integration_parameters.dt
    }

    /// Steps taken so far.
    pub fn step_count(&self) -> u64 {
        self.steps
    }

    /// Simulated time, seconds.
    pub fn time_s(&self) -> f64 {
        self.steps as f64 * f64::from(self.dt_s())
    }

    /// Switches [`WorldSettings::ccd_only_when_fast`] for the following steps.
    pub fn set_ccd_only_when_fast(&mut self, on: bool) {
        self.ccd_only_when_fast = on;
    }

    /// The ground's body and collider, if the world has a ground.
    pub fn ground(&self) -> Option<(RigidBodyHandle, ColliderHandle)> {
        self.ground
    }

    /// Advances one fixed step, then clears all user forces and torques.
    ///
    /// With [`WorldSettings::ccd_only_when_fast`], rapier's CCD (`max_ccd_substeps` as set in
    /// `rapier.integration_parameters`) runs only when a dynamic body has CCD enabled or may
    /// move, judged from its velocities and queued forces, more than half of rapier's
    /// fast-body threshold (half its thinnest extent per step); otherwise the step runs with
    /// CCD off, which only skips rapier's per-body fast-motion test after the solve (no body
    /// would have been swept). That test and its pose differences were ≈ 4 % of the default
    /// scene's step.
    #[tracing::instrument(level = "trace", skip_all)]
    pub fn step(&mut self) {
        let configured_ccd_substeps = self.rapier.integration_parameters.max_ccd_substeps;
        if self.ccd_only_when_fast && configured_ccd_substeps != 0 && !self.may_need_ccd() {
            self.rapier.integration_parameters.max_ccd_substeps = 0;
        }
        self.rapier.step();
        self.rapier.integration_parameters.max_ccd_substeps = configured_ccd_substeps;
        for (_, body) in self.rapier.bodies.iter_mut() {
            body.reset_forces(false);
            body.reset_torques(false);
        }
        self.steps += 1;
    }

    /// Whether a dynamic body has CCD enabled or may move, in the coming step, more than
    /// [`CCD_MARGIN`] of rapier's fast-body threshold: its farthest point's speed (from its
    /// velocities after the queued forces, torques and gravity) times dt against half its
    /// thinnest collider extent.
    fn may_need_ccd(&self) -> bool {
        let rapier = &self.rapier;
        let dt = rapier.integration_parameters.dt;
        rapier.bodies.iter().any(|(_, body)| {
            if !body.is_dynamic() {
                return false;
            }
            if body.is_ccd_enabled() {
                return true;
            }
            let mass = body.mass_properties();
            let acceleration =
                body.user_force() * mass.effective_inv_mass + rapier.gravity * body.gravity_scale();
            let linvel = body.linvel() + acceleration * dt;
            let angvel =
                body.angvel() + (mass.effective_world_inv_inertia * body.user_torque()) * dt;
            let speed_m_per_s = linvel.length() + angvel.length() * mass.max_extent();
            let thickness_m = body
                .colliders()
                .iter()
                .filter_map(|c| rapier.colliders.get(*c))
                .map(|c| c.shape().ccd_thickness())
                .fold(f32::INFINITY, f32::min);
            let motion_m = speed_m_per_s * dt;
            let threshold_m = CCD_MARGIN * RigidBodyCcd::FAST_BODY_SAFETY_FACTOR * thickness_m;
            // A NaN motion counts as fast: rapier then decides.
            motion_m.is_nan() || motion_m > threshold_m
        })
    }

    /// A hash of the bit patterns of every body's position, rotation and velocities, in body
    /// order: equal hashes mean (practically) identical states.
    pub fn state_hash(&self) -> u64 {
        let mut hash = Fnv1a::default();
        for (_, body) in self.rapier.bodies.iter() {
            let pose = body.position();
            for v in [pose.translation, body.linvel(), body.angvel()] {
                hash.write_floats(&v.to_array());
            }
            hash.write_floats(&pose.rotation.to_array());
        }
        hash.finish()
    }
}

/// 64-bit FNV-1a over f32 bit patterns.
struct Fnv1a(u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv1a {
    fn write_floats(&mut self, values: &[f32]) {
        for v in values {
            for byte in v.to_bits().to_le_bytes() {
                self.0 ^= u64::from(byte);
                self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
            }
        }
    }

    fn finish(&self) -> u64 {
        self.0
    }
}
