//! Scene objects: rigid bodies from the scene file's `objects: [...]` (boxes, spheres,
//! capsules, glTF meshes), their joints (ropes, hinges) and behaviours (buoyancy, a wind-up
//! hinge drive, thrust steered by a rider, a car, slalom gates), applied every physics step.
//!
//! [`World::objects`](crate::World::objects) holds them in scene order; renderers read each
//! one's [`SceneObject::view`] (pose, velocity, current shape, rope ends). Every collider is
//! registered by name in the world's collider registry, so contacts name the objects and
//! grasps target them (`Grasp(target: "ball")`). Behaviour state is small and stepped in
//! object order: the same inputs give bit-identical runs.

mod assets;
mod behaviours;
mod build;
mod control;
mod error;
mod gate;
mod metrics;
mod spec;
mod step;

use glam::{Quat, Vec3};
use kdcap_physics::PhysicsWorld;
use kdcap_physics::rapier3d::prelude::{ColliderHandle, RigidBodyHandle};

pub use assets::{ASSET_NAMES, MeshTriangles, asset_gltf, mesh_triangles};
pub use behaviours::Controls;
pub use control::{ObjectCommand, ObjectRefusal};
pub use error::{AssetError, ObjectError};
pub use metrics::{GateReport, ObjectReport};
pub use spec::{
    BodySpec, BuoyancySpec, CarSpec, DEFAULT_DENSITY_KG_PER_M3, DriveSpec, GateSpec, JointSpec,
    JointTarget, MeshCollider, ObjectSpec, ShapeSpec, ThrustSpec, rotation_from_yaw_pitch_roll_deg,
};

pub(crate) use control::{apply_to_specs, check_command};

use crate::error::FieldError;
use crate::{CharacterSpec, Scene, SceneError, World};

/// One object in the world: its spec, its rapier handles, its behaviours and its metrics.
#[derive(Debug, Clone)]
pub struct SceneObject {
    spec: ObjectSpec,
    shape: ShapeSpec,
    body: RigidBodyHandle,
    collider: ColliderHandle,
    joint: Option<BuiltJoint>,
    /// The live controls (buoyancy, drive, thrust, car): what commands change.
    pub controls: Controls,
    gate: Option<gate::GateState>,
    metrics: metrics::ObjectMetrics,
}

/// A joint as built: the other body and the anchor points.
#[derive(Debug, Clone, Copy)]
struct BuiltJoint {
    parent: RigidBodyHandle,
    /// The anchor in the parent's frame and the attach point in the object's frame, metres.
    anchor_in_parent: Vec3,
    attach_in_body: Vec3,
    /// For hinges: the axis in the object's frame and the parent-from-object rotation at the
    /// start (angle 0).
    hinge: Option<(Vec3, Quat)>,
}

/// What a renderer (or an exporter) needs of an object at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectView<'a> {
    /// The object's name.
    pub name: &'a str,
    /// Its current shape (a buoyancy `size` scales it).
    pub shape: &'a ShapeSpec,
    /// Whether it is fixed in the world.
    pub is_static: bool,
    /// World position of the body origin, metres.
    pub position_m: Vec3,
    /// World-from-body rotation.
    pub rotation: Quat,
    /// Velocity of the centre of mass, world m/s.
    pub linear_velocity_m_per_s: Vec3,
    /// Angular velocity, world rad/s.
    pub angular_velocity_rad_per_s: Vec3,
    /// A rope's two ends (the anchor, the attach point), world metres.
    pub rope_m: Option<(Vec3, Vec3)>,
}

impl SceneObject {
    /// The object's name.
    pub fn name(&self) -> &str {
        &self.spec.name
    }

    /// The spec it was built from (or last moved/added with).
    pub fn spec(&self) -> &ObjectSpec {
        &self.spec
    }

    /// Its current shape (the spec's, scaled by a buoyancy `size`).
    pub fn shape(&self) -> &ShapeSpec {
        &self.shape
    }

    /// Its rapier body.
    pub fn body(&self) -> RigidBodyHandle {
        self.body
    }

    /// Its rapier collider (registered under its name).
    pub fn collider(&self) -> ColliderHandle {
        self.collider
    }

    /// World-from-body pose: position of the body origin (metres) and rotation.
    pub fn pose(&self, physics: &PhysicsWorld) -> (Vec3, Quat) {
        physics
            .rapier
            .bodies
            .get(self.body)
            .map_or((self.spec.position, self.spec.rotation()), |b| {
                (b.translation(), *b.rotation())
            })
    }

    /// Linear (of the centre of mass) and angular velocity, world m/s and rad/s.
    pub fn velocity(&self, physics: &PhysicsWorld) -> (Vec3, Vec3) {
        physics
            .rapier
            .bodies
            .get(self.body)
            .map_or((Vec3::ZERO, Vec3::ZERO), |b| (b.linvel(), b.angvel()))
    }

    /// The rope's ends (the anchor on what it is tied to, the attach point on this object),
    /// world metres; `None` without a rope.
    pub fn rope_ends_m(&self, physics: &PhysicsWorld) -> Option<(Vec3, Vec3)> {
        let joint = self.joint.filter(|j| j.hinge.is_none())?;
        let bodies = &physics.rapier.bodies;
        let parent = bodies.get(joint.parent)?.position();
        let body = bodies.get(self.body)?.position();
        Some((
            parent.transform_point(joint.anchor_in_parent),
            body.transform_point(joint.attach_in_body),
        ))
    }

    /// The hinge angle from the starting pose about the hinge axis, radians (right-handed
    /// about the axis); `None` without a hinge.
    pub fn hinge_angle_rad(&self, physics: &PhysicsWorld) -> Option<f32> {
        let joint = self.joint?;
        let (axis, start) = joint.hinge?;
        let bodies = &physics.rapier.bodies;
        let parent = *bodies.get(joint.parent)?.rotation();
        let body = *bodies.get(self.body)?.rotation();
        let delta = start.inverse() * (parent.inverse() * body);
        let delta = if delta.w < 0.0 { -delta } else { delta };
        Some(
            2.0 * Vec3::new(delta.x, delta.y, delta.z)
                .dot(axis)
                .atan2(delta.w),
        )
    }

    /// Everything a renderer needs now.
    pub fn view(&self, physics: &PhysicsWorld) -> ObjectView<'_> {
        let (position_m, rotation) = self.pose(physics);
        let (linear, angular) = self.velocity(physics);
        ObjectView {
            name: &self.spec.name,
            shape: &self.shape,
            is_static: self.spec.body == BodySpec::Static,
            position_m,
            rotation,
            linear_velocity_m_per_s: linear,
            angular_velocity_rad_per_s: angular,
            rope_m: self.rope_ends_m(physics),
        }
    }

    /// What the run measured of this object so far.
    pub fn report(&self) -> ObjectReport {
        self.metrics.report(
            &self.spec.name,
            self.gate.as_ref().map(gate::GateState::report),
        )
    }
}

/// The world's objects in scene order (then in the order commands added them); derefs to a
/// slice of [`SceneObject`].
#[derive(Debug, Clone, Default)]
pub struct SceneObjects {
    objects: Vec<SceneObject>,
    /// Reports of objects removed by command (they stay in the run's report).
    removed: Vec<ObjectReport>,
    /// Object commands refused while running.
    refusals: Vec<ObjectRefusal>,
}

impl std::ops::Deref for SceneObjects {
    type Target = [SceneObject];

    fn deref(&self) -> &[SceneObject] {
        &self.objects
    }
}

impl SceneObjects {
    /// The object called `name`.
    pub fn get(&self, name: &str) -> Option<&SceneObject> {
        self.objects.iter().find(|o| o.spec.name == name)
    }

    /// The object called `name`, mutably (to change its controls).
    pub fn get_mut(&mut self, name: &str) -> Option<&mut SceneObject> {
        self.objects.iter_mut().find(|o| o.spec.name == name)
    }

    /// Every object's report: the removed ones first, then those there are, in order.
    pub fn report(&self) -> Vec<ObjectReport> {
        let mut all = self.removed.clone();
        all.extend(self.objects.iter().map(SceneObject::report));
        all
    }

    /// The object commands refused so far.
    pub fn refusals(&self) -> &[ObjectRefusal] {
        &self.refusals
    }

    /// Builds `scene`'s objects into `physics`, registering their colliders.
    pub(crate) fn build_scene(
        scene: &Scene,
        physics: &mut PhysicsWorld,
        registry: &mut kdcap_contact::ColliderRegistry,
    ) -> Result<Self, SceneError> {
        Self::build(&scene.objects, physics, registry).map_err(|(i, e)| {
            let e = e.under(&format!("objects[{i}]"));
            SceneError::Invalid {
                path: scene.origin.clone(),
                field: e.field,
                reason: e.reason,
            }
        })
    }
}

/// Checks a scene's objects: each spec, and the names of gate watches and thrust riders.
/// Errors name the field (`objects[2].shape.radius_m`).
pub(crate) fn validate_scene_objects(
    objects: &[ObjectSpec],
    characters: &[CharacterSpec],
) -> Result<(), FieldError> {
    for (i, o) in objects.iter().enumerate() {
        let at = |e: FieldError| e.under(&format!("objects[{i}]"));
        o.validate(&objects[..i]).map_err(at)?;
        if let Some(g) = &o.gate
            && !objects.iter().any(|other| other.name == g.watch)
        {
            return Err(at(FieldError::new(
                "gate.watch",
                format!("no object `{}` in the scene", g.watch),
            )));
        }
        if let Some(rider) = o.thrust.as_ref().and_then(|t| t.rider.as_ref())
            && !characters.iter().any(|c| &c.name == rider)
        {
            return Err(at(FieldError::new(
                "thrust.rider",
                format!("no character `{rider}` in the scene"),
            )));
        }
    }
    Ok(())
}

impl World {
    /// Applies an object command now (at a step boundary); a refusal is recorded (the
    /// report's `object_refusals`) and returned.
    pub fn object_command(&mut self, command: &ObjectCommand) -> Result<(), ObjectError> {
        let result = self
            .objects
            .apply(command, &mut self.physics, &mut self.registry);
        if let Err(reason) = &result {
            let at_s = self.time_s();
            self.objects.refusals.push(ObjectRefusal {
                at_s,
                object: command.object().to_owned(),
                reason: reason.to_string(),
            });
        }
        result
    }
}
