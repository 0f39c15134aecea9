//! Building objects into the physics world (body, collider, joint), and adding, moving and
//! removing them while the world runs.

use glam::{Quat, Vec3};
use kdcap_contact::ColliderRegistry;
use kdcap_physics::PhysicsWorld;
use kdcap_physics::rapier3d::prelude::{
    ColliderBuilder, JointAxis, MotorModel, Pose, RevoluteJointBuilder, RigidBodyBuilder,
    RigidBodyHandle, RopeJointBuilder, SharedShape,
};

use super::spec::{BodySpec, JointSpec, JointTarget, MeshCollider, ObjectSpec, ShapeSpec};
use super::{
    AssetError, BuiltJoint, ObjectError, SceneObject, SceneObjects, assets, behaviours, gate,
    metrics,
};
use crate::error::FieldError;

/// How far ahead along its motion an object with `ccd` has its contacts predicted, metres
/// (rapier's soft CCD), on top of rapier's swept CCD.
const SOFT_CCD_PREDICTION_M: f32 = 0.1;

/// The rapier shape of `shape`.
pub(crate) fn shared_shape(shape: &ShapeSpec) -> Result<SharedShape, AssetError> {
    Ok(match shape {
        ShapeSpec::Box { half_extents_m: h } => SharedShape::cuboid(h.x, h.y, h.z),
        ShapeSpec::Sphere { radius_m } => SharedShape::ball(*radius_m),
        ShapeSpec::Capsule {
            half_height_m,
            radius_m,
        } => SharedShape::capsule_y(*half_height_m, *radius_m),
        ShapeSpec::Mesh {
            asset,
            node,
            collider,
            scale,
        } => {
            let mesh = assets::mesh_triangles(asset, node.as_deref(), *scale)?;
            match collider {
                MeshCollider::ConvexHull => SharedShape::convex_hull(&mesh.vertices)
                    .ok_or_else(|| AssetError::NoConvexHull(asset.clone()))?,
                MeshCollider::TriMesh => SharedShape::trimesh(mesh.vertices, mesh.indices)
                    .map_err(|e| AssetError::Unreadable {
                        asset: asset.clone(),
                        reason: e.to_string(),
                    })?,
            }
        }
    })
}

/// The volume of `shape`, m³ (a trimesh's hull volume stands in for its enclosed volume).
pub(crate) fn volume_m3(shape: &SharedShape) -> f32 {
    shape.mass_properties(1.0).mass()
}

impl SceneObjects {
    /// Builds `specs` (validated) into `physics` and registers their colliders; an error
    /// names the object's index and the field below it.
    pub(crate) fn build(
        specs: &[ObjectSpec],
        physics: &mut PhysicsWorld,
        registry: &mut ColliderRegistry,
    ) -> Result<Self, (usize, FieldError)> {
        let mut objects = Self::default();
        for (i, spec) in specs.iter().enumerate() {
            objects.add(spec, physics, registry).map_err(|e| (i, e))?;
        }
        Ok(objects)
    }

    /// Checks `spec` against the objects there are and adds it to the world.
    pub fn add(
        &mut self,
        spec: &ObjectSpec,
        physics: &mut PhysicsWorld,
        registry: &mut ColliderRegistry,
    ) -> Result<(), FieldError> {
        let earlier: Vec<ObjectSpec> = self.objects.iter().map(|o| o.spec.clone()).collect();
        spec.validate(&earlier)?;
        let shape = shared_shape(&spec.shape).map_err(|e| FieldError::new("shape", e))?;
        let volume = volume_m3(&shape);
        let rotation = spec.rotation();
        let body = match spec.body {
            BodySpec::Static => RigidBodyBuilder::fixed(),
            BodySpec::Dynamic { .. } => RigidBodyBuilder::dynamic()
                .linvel(spec.velocity_m_per_s)
                .ccd_enabled(spec.ccd)
                .soft_ccd_prediction(if spec.ccd { SOFT_CCD_PREDICTION_M } else { 0.0 })
                .can_sleep(false),
        }
        .pose(Pose::from_parts(spec.position, rotation));
        let rapier = &mut physics.rapier;
        let body = rapier.bodies.insert(body);
        let mut collider = ColliderBuilder::new(shape)
            .friction(spec.friction)
            .restitution(spec.restitution)
            .sensor(spec.gate.is_some());
        if let BodySpec::Dynamic {
            mass_kg,
            density_kg_per_m3,
        } = spec.body
        {
            collider = match mass_kg {
                Some(m) => collider.mass(m),
                None => {
                    collider.density(density_kg_per_m3.unwrap_or(super::DEFAULT_DENSITY_KG_PER_M3))
                }
            };
        }
        let collider = rapier
            .colliders
            .insert_with_parent(collider, body, &mut rapier.bodies);
        let joint = spec
            .joint
            .as_ref()
            .map(|j| self.build_joint(j, body, rotation, physics));
        registry.add_object(&spec.name, collider);
        let start_com = physics.rapier.bodies.get(body).map_or(
            spec.position,
            kdcap_physics::rapier3d::prelude::RigidBody::center_of_mass,
        );
        self.objects.push(SceneObject {
            shape: spec.shape.clone(),
            body,
            collider,
            joint,
            controls: behaviours::Controls::from_spec(spec, volume),
            gate: spec.gate.as_ref().map(gate::GateState::new),
            metrics: metrics::ObjectMetrics::new(start_com),
            spec: spec.clone(),
        });
        Ok(())
    }

    /// Builds `joint` from the object's `body` (starting at `rotation`) to its target.
    fn build_joint(
        &self,
        joint: &JointSpec,
        body: RigidBodyHandle,
        rotation: Quat,
        physics: &mut PhysicsWorld,
    ) -> BuiltJoint {
        let rapier = &mut physics.rapier;
        let (anchor, attach) = match joint {
            JointSpec::Rope { anchor, attach, .. } | JointSpec::Hinge { anchor, attach, .. } => {
                (*anchor, *attach)
            }
        };
        // A joint to the world ties to a fixed body of its own at the anchor.
        let (parent, anchor_in_parent, parent_rotation) = match joint.target() {
            JointTarget::World => (
                rapier
                    .bodies
                    .insert(RigidBodyBuilder::fixed().translation(anchor)),
                Vec3::ZERO,
                Quat::IDENTITY,
            ),
            JointTarget::Object(name) => {
                // Validation made sure the target exists.
                let parent = self.get(name).map_or(body, |o| o.body);
                let parent_rotation = rapier
                    .bodies
                    .get(parent)
                    .map_or(Quat::IDENTITY, |b| *b.rotation());
                (parent, anchor, parent_rotation)
            }
        };
        match joint {
            JointSpec::Rope { length_m, .. } => {
                let rope = RopeJointBuilder::new(*length_m)
                    .local_anchor1(anchor_in_parent)
                    .local_anchor2(attach)
                    .build();
                rapier.impulse_joints.insert(parent, body, rope, true);
                BuiltJoint {
                    parent,
                    anchor_in_parent,
                    attach_in_body: attach,
                    hinge: None,
                }
            }
            JointSpec::Hinge {
                axis,
                limits_deg,
                spring_nm_per_rad,
                damping_nm_s_per_rad,
                ..
            } => {
                let axis = axis.normalize();
                let start = parent_rotation.inverse() * rotation;
                let mut hinge = RevoluteJointBuilder::new(axis)
                    .local_anchor1(anchor_in_parent)
                    .local_anchor2(attach)
                    .contacts_enabled(false)
                    .build();
                hinge.data.set_local_axis1(start * axis);
                let zero = hinge.angle(&parent_rotation, &rotation);
                if *spring_nm_per_rad > 0.0 || *damping_nm_s_per_rad > 0.0 {
                    hinge
                        .set_motor_model(MotorModel::ForceBased)
                        .set_motor_position(zero, *spring_nm_per_rad, *damping_nm_s_per_rad);
                }
                if let Some((lo, hi)) = limits_deg {
                    // rapier measures the angle from its own zero and maybe the other way
                    // round: map the limits (degrees from the start, about `axis`) into it.
                    let turned = rotation * Quat::from_axis_angle(axis, 0.01);
                    let sign = (hinge.angle(&parent_rotation, &turned) - zero).signum();
                    let (a, b) = (zero + sign * lo.to_radians(), zero + sign * hi.to_radians());
                    hinge.data.set_limits(JointAxis::AngX, [a.min(b), a.max(b)]);
                }
                rapier.impulse_joints.insert(parent, body, hinge, true);
                BuiltJoint {
                    parent,
                    anchor_in_parent,
                    attach_in_body: attach,
                    hinge: Some((axis, start)),
                }
            }
        }
    }

    /// Removes the object called `name` (its body, collider and joints; objects jointed to it
    /// lose their joint); its report is kept.
    pub fn remove(
        &mut self,
        name: &str,
        physics: &mut PhysicsWorld,
        registry: &mut ColliderRegistry,
    ) -> Result<(), ObjectError> {
        let index = self
            .objects
            .iter()
            .position(|o| o.spec.name == name)
            .ok_or_else(|| ObjectError::NoObject(name.to_owned()))?;
        let object = self.objects.remove(index);
        physics.rapier.remove_body(object.body);
        if let Some(joint) = object.joint
            && joint.parent != object.body
            && !self.objects.iter().any(|o| o.body == joint.parent)
        {
            // The fixed anchor body of a joint to the world.
            physics.rapier.remove_body(joint.parent);
        }
        for o in &mut self.objects {
            if o.joint.is_some_and(|j| j.parent == object.body) {
                o.joint = None;
            }
        }
        registry.remove_object(name);
        self.removed.push(object.report());
        Ok(())
    }

    /// Puts the object called `name` at `position` with `rotation`, at rest.
    pub fn teleport(
        &mut self,
        name: &str,
        position: Vec3,
        rotation: Quat,
        physics: &mut PhysicsWorld,
    ) -> Result<(), ObjectError> {
        let object = self
            .get_mut(name)
            .ok_or_else(|| ObjectError::NoObject(name.to_owned()))?;
        let body = physics
            .rapier
            .bodies
            .get_mut(object.body)
            .ok_or_else(|| ObjectError::NoBody(name.to_owned()))?;
        body.set_position(Pose::from_parts(position, rotation), true);
        body.set_linvel(Vec3::ZERO, true);
        body.set_angvel(Vec3::ZERO, true);
        object.spec.position = position;
        Ok(())
    }
}

impl SceneObject {
    /// Replaces the collider's shape by the spec's shape times `factor` (a buoyancy size).
    pub(crate) fn rescale(
        &mut self,
        factor: f32,
        physics: &mut PhysicsWorld,
    ) -> Result<(), ObjectError> {
        let shape = self.spec.shape.scaled(factor);
        let shared = shared_shape(&shape)?;
        if let Some(c) = physics.rapier.colliders.get_mut(self.collider) {
            c.set_shape(shared);
        }
        self.shape = shape;
        Ok(())
    }
}
