//! The character inserted into a [`PhysicsWorld`]: one rapier body and capsule per segment,
//! spherical impulse joints, state read-out and kinematic playback.

use glam::{DMat3, Quat, Vec3};
use rapier3d::prelude::{
    ColliderBuilder, ColliderHandle, ImpulseJointHandle, InteractionGroups, JointAxis,
    MassProperties, MotorModel, Pose, RigidBodyBuilder, RigidBodyHandle, RigidBodyType,
    SphericalJointBuilder,
};

use crate::body_inertia::CachedInertia;
use crate::{CharacterSpec, PhysicsWorld, SegmentPoses, TargetVelocities};

/// How a character takes part in the simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CharacterRole {
    /// Dynamic bodies that collide with everything but their jointed neighbours.
    #[default]
    Simulated,
    /// Kinematic bodies without contacts, moved by [`Character::move_kinematic`] (the ghost).
    Ghost,
}

/// Options for [`Character::insert`].
#[derive(Debug, Clone, PartialEq)]
pub struct CharacterOptions {
    /// Simulated or ghost.
    pub role: CharacterRole,
    /// Friction coefficient of the capsules (default 0.9).
    pub friction: f32,
    /// Symmetric limit on each of the three joint angles (radians); `None`: no limits.
    pub joint_limit_rad: Option<f32>,
    /// Passive viscous joint friction, N·m·s/rad (default 0.05): a rapier joint motor with
    /// zero target velocity on each angular axis. Without it nothing dissipates a limb's spin
    /// about an axis through its joint and its ground contact (rapier has no torsional
    /// friction), and a ragdoll never comes to rest. 0 disables it.
    pub joint_damping_n_m_s_per_rad: f32,
    /// Whether rapier applies the joint friction, as joint motors inside its solver (default
    /// true). With false the owner applies it right before every step with
    /// [`Character::apply_joint_damping`] (kdcap-scene's world does): the same implicit viscous
    /// torque without the motors' constraint rows, which cost about a fifth of the step.
    pub joint_damping_in_solver: bool,
}

impl Default for CharacterOptions {
    fn default() -> Self {
        Self {
            role: CharacterRole::Simulated,
            friction: 0.9,
            joint_limit_rad: None,
            joint_damping_n_m_s_per_rad: 0.05,
            joint_damping_in_solver: true,
        }
    }
}

/// Simulated state of one segment.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SegmentState {
    /// Centre of mass (p), world, metres.
    pub com_m: Vec3,
    /// Velocity of the centre of mass (ṗ), world, m/s.
    pub com_velocity_m_per_s: Vec3,
    /// Body-frame origin (the segment's joint), world, metres.
    pub origin_m: Vec3,
    /// Body-frame rotation, world.
    pub rotation: Quat,
    /// Angular velocity, world, rad/s.
    pub angular_velocity_rad_per_s: Vec3,
}

/// Simulated state of one joint (child segment relative to its parent).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointState {
    /// Relative rotation (q): the child's rotation in the parent's body frame.
    pub rotation: Quat,
    /// Relative angular velocity (q̇): child minus parent, in the parent's body frame, rad/s.
    pub angular_velocity_rad_per_s: Vec3,
}

/// The simulated state of a whole character.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CharacterState {
    /// Per segment; index 0 is the root (pelvis) whose pose is the root pose.
    pub segments: Vec<SegmentState>,
    /// Per joint, indexed like its child segment; index 0 (no joint) is the identity.
    pub joints: Vec<JointState>,
}

/// A character in a [`PhysicsWorld`].
#[derive(Debug, Clone)]
pub struct Character {
    spec: CharacterSpec,
    bodies: Vec<RigidBodyHandle>,
    colliders: Vec<ColliderHandle>,
    joints: Vec<Option<ImpulseJointHandle>>,
    role: CharacterRole,
    /// Per segment, the inertia about the COM in the body frame and its inverse (f64; the
    /// spec's capsules never change, so the servos need not rebuild them every step).
    inertia_in_body: Vec<CachedInertia>,
    /// Joint friction the owner applies ([`Character::apply_joint_damping`]); 0 when rapier's
    /// motors do it.
    caller_joint_damping_n_m_s_per_rad: f32,
}

impl Character {
    /// Inserts `spec`'s bodies, capsules and joints into `world`, posed as `layout` (for
    /// instance [`CharacterSpec::reference_layout`] or [`crate::Targets::poses`]).
    pub fn insert(
        world: &mut PhysicsWorld,
        spec: CharacterSpec,
        layout: &SegmentPoses,
        options: &CharacterOptions,
    ) -> Self {
        let rapier = &mut world.rapier;
        let mut bodies = Vec::with_capacity(spec.segments.len());
        let mut colliders = Vec::with_capacity(spec.segments.len());
        let mut joints = Vec::with_capacity(spec.segments.len());
        for (s, seg) in spec.segments.iter().enumerate() {
            let builder = match options.role {
                CharacterRole::Simulated => RigidBodyBuilder::dynamic(),
                CharacterRole::Ghost => RigidBodyBuilder::kinematic_position_based(),
            };
            let origin = layout.origins_m.get(s).copied().unwrap_or(Vec3::ZERO);
            let rotation = layout.rotations.get(s).copied().unwrap_or(Quat::IDENTITY);
            let body = rapier.bodies.insert(
                builder
                    .pose(Pose::from_parts(origin, rotation))
                    .can_sleep(false)
                    .user_data(s as u128),
            );
            // In the collider's frame (rapier moves collider mass properties by the collider's
            // position on its body, which already puts the COM at `com_in_body_m`).
            let mass =
                MassProperties::new(Vec3::ZERO, seg.mass_kg as f32, seg.principal_inertia_kg_m2);
            let groups = match options.role {
                CharacterRole::Simulated => InteractionGroups::all(),
                CharacterRole::Ghost => InteractionGroups::none(),
            };
            let shape = match seg.shape.rounded_box() {
                None => ColliderBuilder::capsule_y(seg.capsule_half_height_m, seg.radius_m),
                Some((inner, border)) => {
                    ColliderBuilder::round_cuboid(inner.x, inner.y, inner.z, border)
                }
            };
            let collider = rapier.colliders.insert_with_parent(
                shape
                    .position(Pose::from_parts(seg.com_in_body_m, seg.shape_in_body()))
                    .mass_properties(mass)
                    .friction(options.friction)
                    .collision_groups(groups)
                    .user_data(s as u128),
                body,
                &mut rapier.bodies,
            );
            let joint = seg.parent.map(|p| {
                let mut joint = SphericalJointBuilder::new()
                    .local_anchor1(seg.anchor_in_parent_m)
                    .local_anchor2(Vec3::ZERO)
                    .contacts_enabled(false);
                for axis in [JointAxis::AngX, JointAxis::AngY, JointAxis::AngZ] {
                    if let Some(limit) = options.joint_limit_rad {
                        joint = joint.limits(axis, [-limit, limit]);
                    }
                    if options.joint_damping_in_solver && options.joint_damping_n_m_s_per_rad > 0.0
                    {
                        joint = joint
                            .motor_model(axis, MotorModel::ForceBased)
                            .motor_velocity(axis, 0.0, options.joint_damping_n_m_s_per_rad);
                    }
                }
                rapier.impulse_joints.insert(bodies[p], body, joint, true)
            });
            bodies.push(body);
            colliders.push(collider);
            joints.push(joint);
        }
        let inertia_in_body = spec.segments.iter().map(CachedInertia::new).collect();
        Self {
            spec,
            bodies,
            colliders,
            joints,
            role: options.role,
            inertia_in_body,
            caller_joint_damping_n_m_s_per_rad: if options.joint_damping_in_solver
                || options.role == CharacterRole::Ghost
            {
                0.0
            } else {
                options.joint_damping_n_m_s_per_rad.max(0.0)
            },
        }
    }

    /// Segment `segment`'s inertia about its COM in the body frame, kg·m² (cached
    /// [`crate::SegmentSpec::inertia_in_body_kg_m2`]).
    pub fn inertia_in_body_kg_m2(&self, segment: usize) -> &DMat3 {
        &self.inertia_in_body[segment].body
    }

    /// The joint friction [`Character::apply_joint_damping`] applies, N·m·s/rad (0 when
    /// rapier's joint motors apply it, or for a ghost).
    pub fn joint_damping_by_caller_n_m_s_per_rad(&self) -> f32 {
        self.caller_joint_damping_n_m_s_per_rad
    }

    /// The inverse of [`Character::inertia_in_body_kg_m2`], 1/(kg·m²).
    pub fn inverse_inertia_in_body(&self, segment: usize) -> &DMat3 {
        &self.inertia_in_body[segment].inverse_body
    }

    pub(crate) fn cached_inertia(&self, segment: usize) -> &CachedInertia {
        &self.inertia_in_body[segment]
    }

    /// The character's description.
    pub fn spec(&self) -> &CharacterSpec {
        &self.spec
    }

    /// Simulated or ghost.
    pub fn role(&self) -> CharacterRole {
        self.role
    }

    /// The rapier body of each segment.
    pub fn bodies(&self) -> &[RigidBodyHandle] {
        &self.bodies
    }

    /// The capsule collider of each segment.
    pub fn colliders(&self) -> &[ColliderHandle] {
        &self.colliders
    }

    /// The impulse joint between segment `segment` and its parent (`None` for the root).
    pub fn joint(&self, segment: usize) -> Option<ImpulseJointHandle> {
        self.joints.get(segment).copied().flatten()
    }

    /// The segment a collider belongs to, if it is one of this character's.
    pub fn segment_of_collider(&self, collider: ColliderHandle) -> Option<usize> {
        self.colliders.iter().position(|c| *c == collider)
    }

    /// Reads p, ṗ, rotations and angular velocities of every segment and q, q̇ of every joint.
    pub fn read_state(&self, world: &PhysicsWorld, out: &mut CharacterState) {
        let bodies = &world.rapier.bodies;
        let n = self.bodies.len();
        out.segments.resize(n, SegmentState::default());
        out.joints.resize(n, JointState::default());
        for (s, handle) in self.bodies.iter().enumerate() {
            let body = &bodies[*handle];
            out.segments[s] = SegmentState {
                com_m: body.center_of_mass(),
                com_velocity_m_per_s: body.linvel(),
                origin_m: body.translation(),
                rotation: *body.rotation(),
                angular_velocity_rad_per_s: body.angvel(),
            };
        }
        out.joints[0] = JointState {
            rotation: Quat::IDENTITY,
            angular_velocity_rad_per_s: Vec3::ZERO,
        };
        for (s, seg) in self.spec.segments.iter().enumerate() {
            if let Some(p) = seg.parent {
                let parent = out.segments[p];
                let child = out.segments[s];
                let to_parent = parent.rotation.inverse();
                out.joints[s] = JointState {
                    rotation: (to_parent * child.rotation).normalize(),
                    angular_velocity_rad_per_s: to_parent
                        * (child.angular_velocity_rad_per_s - parent.angular_velocity_rad_per_s),
                };
            }
        }
    }

    /// Switches every body between dynamic and kinematic (position-based).
    pub fn set_kinematic(&self, world: &mut PhysicsWorld, kinematic: bool) {
        let kind = if kinematic {
            RigidBodyType::KinematicPositionBased
        } else {
            RigidBodyType::Dynamic
        };
        for handle in &self.bodies {
            world.rapier.bodies[*handle].set_body_type(kind, true);
        }
    }

    /// Moves kinematic bodies to `poses` over the next step (velocities follow from the move,
    /// so contacts with them are resolved as with moving bodies).
    pub fn move_kinematic(&self, world: &mut PhysicsWorld, poses: &SegmentPoses) {
        for (s, handle) in self.bodies.iter().enumerate() {
            if let (Some(o), Some(r)) = (poses.origins_m.get(s), poses.rotations.get(s)) {
                world.rapier.bodies[*handle].set_next_kinematic_position(Pose::from_parts(*o, *r));
            }
        }
    }

    /// Puts every body at `poses` at once, with `velocities` (COM and angular), or at rest.
    pub fn teleport(
        &self,
        world: &mut PhysicsWorld,
        poses: &SegmentPoses,
        velocities: Option<&TargetVelocities>,
    ) {
        for (s, handle) in self.bodies.iter().enumerate() {
            let (Some(o), Some(r)) = (poses.origins_m.get(s), poses.rotations.get(s)) else {
                continue;
            };
            let body = &mut world.rapier.bodies[*handle];
            body.set_position(Pose::from_parts(*o, *r), true);
            let linvel = velocities
                .and_then(|v| v.com_m_per_s.get(s).copied())
                .unwrap_or(Vec3::ZERO);
            let angvel = velocities
                .and_then(|v| v.segment_angular_velocity_rad_per_s.get(s).copied())
                .unwrap_or(Vec3::ZERO);
            body.set_linvel(linvel, true);
            body.set_angvel(angvel, true);
        }
    }

    /// Total kinetic energy (translational and rotational), joules.
    pub fn kinetic_energy_j(&self, world: &PhysicsWorld) -> f64 {
        self.bodies
            .iter()
            .map(|h| f64::from(world.rapier.bodies[*h].kinetic_energy()))
            .sum()
    }

    /// The lowest point of any capsule, world y, metres (negative: below the ground).
    pub fn lowest_point_y_m(&self, world: &PhysicsWorld) -> f32 {
        self.spec.lowest_point_y_m(&self.poses(world))
    }

    /// The current world pose of every segment's body frame.
    pub fn poses(&self, world: &PhysicsWorld) -> SegmentPoses {
        let bodies = &world.rapier.bodies;
        SegmentPoses {
            origins_m: self
                .bodies
                .iter()
                .map(|h| bodies[*h].translation())
                .collect(),
            rotations: self.bodies.iter().map(|h| *bodies[*h].rotation()).collect(),
        }
    }

    /// World positions of every joint as seen from the parent and from the child body.
    /// Index 0 (the root) gives the root origin twice.
    pub fn joint_anchors_m(&self, world: &PhysicsWorld) -> Vec<[Vec3; 2]> {
        let bodies = &world.rapier.bodies;
        self.spec
            .segments
            .iter()
            .enumerate()
            .map(|(s, seg)| {
                let child = bodies[self.bodies[s]].translation();
                let parent = seg.parent.map_or(child, |p| {
                    bodies[self.bodies[p]]
                        .position()
                        .transform_point(seg.anchor_in_parent_m)
                });
                [parent, child]
            })
            .collect()
    }

    /// The largest distance between the two sides of any joint, metres.
    pub fn max_joint_separation_m(&self, world: &PhysicsWorld) -> f32 {
        self.joint_anchors_m(world)
            .iter()
            .map(|[a, b]| a.distance(*b))
            .fold(0.0, f32::max)
    }
}
