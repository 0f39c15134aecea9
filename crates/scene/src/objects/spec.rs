//! The scene file's `objects: [...]`: shape, body, pose, surface, and the behaviours an object
//! may carry (a rope or hinge joint, buoyancy, a hinge drive, thrust, a car, a slalom gate).
//!
//! ```ron
//! (
//!     name: "ball",
//!     shape: Sphere(radius_m: 0.11),
//!     body: Dynamic(mass_kg: 0.4),
//!     position: (0.0, 1.45, 0.6),
//!     yaw_pitch_roll_deg: (0.0, 0.0, 0.0),
//!     joint: Rope(to: Object("pole"), anchor: (0.0, 1.2, 0.0), length_m: 1.0),
//! )
//! ```
//!
//! Poses are world metres, Y up; rotations are yaw (about Y), then pitch (about the yawed X),
//! then roll (about the pitched Z), in degrees (`glam::EulerRot::YXZ`).

use glam::{EulerRot, Quat, Vec3};
use serde::{Deserialize, Serialize};

use super::assets;
use crate::error::FieldError;
use crate::limits;

/// One scene object as written in the scene file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    /// Name in reports, contacts and grasp targets; unique among the scene's objects.
    pub name: String,
    /// Its collision shape (also what renderers draw).
    pub shape: ShapeSpec,
    /// Static or dynamic (default: dynamic at the density of water).
    #[serde(default)]
    pub body: BodySpec,
    /// Position of the body origin (the shape's centre), world metres.
    #[serde(default)]
    pub position: Vec3,
    /// Rotation as yaw, pitch, roll, degrees (Y, then X, then Z; default none).
    #[serde(default)]
    pub yaw_pitch_roll_deg: Vec3,
    /// Coulomb friction coefficient (default 0.7).
    #[serde(default = "default_friction")]
    pub friction: f32,
    /// Restitution, 0 (no bounce, the default) to 1.
    #[serde(default)]
    pub restitution: f32,
    /// Initial linear velocity, world m/s.
    #[serde(default)]
    pub velocity_m_per_s: Vec3,
    /// Continuous collision detection for this (dynamic) body: rapier's swept CCD and its soft
    /// CCD (contacts predicted 10 cm ahead along the motion). Set it on objects that move
    /// faster than about 5 m/s (thrown balls): the 1.25 cm contact prediction distance may
    /// notice their impacts a step late, and they would sink into what they hit for a step (a
    /// ball at 10 or 20 m/s 9–11 mm into a free board; 1.2–3.4 mm with `ccd`). While such a
    /// body is in the scene, every step runs rapier's CCD (≈ 4 % of a step).
    #[serde(default)]
    pub ccd: bool,
    /// A rope or a hinge to the world or to another object.
    #[serde(default)]
    pub joint: Option<JointSpec>,
    /// An upward force proportional to the shape's volume (a balloon).
    #[serde(default)]
    pub buoyancy: Option<BuoyancySpec>,
    /// A periodic torque about the hinge (a wind-up toy); needs `joint: Hinge(...)`.
    #[serde(default)]
    pub drive: Option<DriveSpec>,
    /// A force along the body's local up (+Y), optionally steered by a rider (the glider).
    #[serde(default)]
    pub thrust: Option<ThrustSpec>,
    /// Throttle and steering from commands (a car; forward is local +Z).
    #[serde(default)]
    pub car: Option<CarSpec>,
    /// A slalom gate: a static marker whose volume another object passes through.
    #[serde(default)]
    pub gate: Option<GateSpec>,
}

fn default_friction() -> f32 {
    0.7
}

/// A collision shape, in the body's frame (centred on the body origin).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ShapeSpec {
    /// A box with these half extents, metres.
    Box {
        /// Half the size along local X, Y, Z, metres.
        half_extents_m: Vec3,
    },
    /// A sphere.
    Sphere {
        /// Radius, metres.
        radius_m: f32,
    },
    /// A capsule along local Y.
    Capsule {
        /// Half the length of the cylinder part, metres.
        half_height_m: f32,
        /// Radius, metres.
        radius_m: f32,
    },
    /// A glTF mesh from the project's `assets/` folder (compiled into the binary).
    Mesh {
        /// The asset's name (`stapler`; see [`assets::ASSET_NAMES`]).
        asset: String,
        /// Only this node of the asset (and its children); `None`: the whole default scene.
        #[serde(default)]
        node: Option<String>,
        /// How the triangles collide (default a convex hull).
        #[serde(default)]
        collider: MeshCollider,
        /// Uniform scale of the mesh's coordinates (default 1).
        #[serde(default = "one")]
        scale: f32,
    },
}

fn one() -> f32 {
    1.0
}

/// The collider built from a mesh's triangles.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum MeshCollider {
    /// The convex hull of the vertices (solid; fine for dynamic bodies).
    #[default]
    ConvexHull,
    /// The triangles themselves (hollow; best on static bodies).
    TriMesh,
}

/// Whether the object moves, and its mass.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum BodySpec {
    /// Fixed in the world.
    Static,
    /// Moved by forces: give at most one of the total mass or the density (default: the
    /// density of water, 1000 kg/m³).
    Dynamic {
        /// Total mass, kg.
        #[serde(default)]
        mass_kg: Option<f32>,
        /// Density, kg/m³ (times the shape's volume).
        #[serde(default)]
        density_kg_per_m3: Option<f32>,
    },
}

impl Default for BodySpec {
    fn default() -> Self {
        Self::Dynamic {
            mass_kg: None,
            density_kg_per_m3: None,
        }
    }
}

/// The density of a dynamic body that gives neither mass nor density, kg/m³.
pub const DEFAULT_DENSITY_KG_PER_M3: f32 = 1000.0;

/// A joint from this object to the world or to another object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum JointSpec {
    /// A rope: the distance between the two anchor points is at most `length_m`.
    Rope {
        /// What the rope is tied to.
        to: JointTarget,
        /// The tie point, in the frame of `to` (world metres for `World`).
        anchor: Vec3,
        /// The point of this object the rope holds, in its own frame (default its centre).
        #[serde(default)]
        attach: Vec3,
        /// The rope's length, metres.
        length_m: f32,
    },
    /// A hinge (revolute joint) about `axis` through `anchor`.
    Hinge {
        /// What the hinge joins this object to.
        to: JointTarget,
        /// The hinge point, in the frame of `to` (world metres for `World`).
        anchor: Vec3,
        /// The hinge point in this object's frame.
        attach: Vec3,
        /// The hinge axis in this object's frame (normalised; the same axis in `to`'s frame
        /// at the starting pose).
        axis: Vec3,
        /// Angle limits `(min, max)`, degrees from the starting pose; `None`: free.
        #[serde(default)]
        limits_deg: Option<(f32, f32)>,
        /// A spring back to the starting angle, N·m/rad (default 0: none), like the spring that
        /// holds a stapler open.
        #[serde(default)]
        spring_nm_per_rad: f32,
        /// The spring's damping, N·m·s/rad (default 0).
        #[serde(default)]
        damping_nm_s_per_rad: f32,
    },
}

impl JointSpec {
    /// What the joint ties to.
    pub fn target(&self) -> &JointTarget {
        match self {
            Self::Rope { to, .. } | Self::Hinge { to, .. } => to,
        }
    }
}

/// The other end of a joint.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub enum JointTarget {
    /// A fixed point of the world.
    World,
    /// Another object, by name (listed before this one).
    Object(String),
}

/// Buoyancy: an upward force `lift_n_per_m3 × volume × size³`, where the volume is the
/// shape's as written; `size` also scales the shape (a balloon inflating).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BuoyancySpec {
    /// Lift per cubic metre, N/m³ (default 11.8: air less helium, times g).
    #[serde(default = "default_lift")]
    pub lift_n_per_m3: f32,
    /// Linear size factor of the shape (default 1).
    #[serde(default = "one")]
    pub size: f32,
    /// Air drag coefficient, N·s/m per m² of cross-section (default 1): keeps a rising balloon
    /// from accelerating without bound.
    #[serde(default = "one")]
    pub drag_n_s_per_m3: f32,
}

fn default_lift() -> f32 {
    11.8
}

/// A wind-up-toy drive on a hinge: torque `amplitude_nm × sin(2π × frequency_hz × t)` about
/// the hinge axis on this object (and its opposite on the parent).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveSpec {
    /// Peak torque, N·m.
    pub amplitude_nm: f32,
    /// Frequency, Hz.
    pub frequency_hz: f32,
}

/// A force along the body's local up, N; with a rider, the board's pitch follows the rider's
/// feet and its heading the rider's facing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThrustSpec {
    /// The force, N (along local +Y).
    pub force_n: f32,
    /// The character standing on the board, by name; `None`: no steering.
    #[serde(default)]
    pub rider: Option<String>,
    /// Attitude stiffness, s⁻² (times the body's inertia about the axis; default 60).
    #[serde(default = "default_attitude_stiffness")]
    pub attitude_stiffness_per_s2: f32,
    /// Attitude damping, s⁻¹ (times the inertia; default 12).
    #[serde(default = "default_attitude_damping")]
    pub attitude_damping_per_s: f32,
    /// Board pitch per radian of the rider's foot-line pitch (default 1).
    #[serde(default = "one")]
    pub pitch_per_foot_pitch: f32,
    /// Air drag on the board's velocity, N·s/m (default 0): with it a tilt gives a speed,
    /// not an ever-growing one.
    #[serde(default)]
    pub drag_n_s_per_m: f32,
}

fn default_attitude_stiffness() -> f32 {
    60.0
}

fn default_attitude_damping() -> f32 {
    12.0
}

/// A car: throttle force along local +Z and a steering yaw rate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarSpec {
    /// Force at full throttle, N.
    pub max_force_n: f32,
    /// Yaw rate at full steer and full speed, rad/s.
    pub max_yaw_rate_rad_per_s: f32,
    /// The speed at which steering reaches its full yaw rate, m/s (default 2).
    #[serde(default = "default_steer_speed")]
    pub full_steer_speed_m_per_s: f32,
}

fn default_steer_speed() -> f32 {
    2.0
}

/// A slalom gate: passed when the watched object's centre is inside the gate's shape.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GateSpec {
    /// The object that must pass, by name.
    pub watch: String,
}

/// The rotation of yaw (about Y), then pitch (about the yawed X), then roll (about the
/// pitched Z), degrees.
pub fn rotation_from_yaw_pitch_roll_deg(yaw_pitch_roll_deg: Vec3) -> Quat {
    let r = yaw_pitch_roll_deg * (std::f32::consts::PI / 180.0);
    Quat::from_euler(EulerRot::YXZ, r.x, r.y, r.z)
}

impl ObjectSpec {
    /// The rotation the yaw/pitch/roll degrees describe.
    pub fn rotation(&self) -> Quat {
        rotation_from_yaw_pitch_roll_deg(self.yaw_pitch_roll_deg)
    }

    /// Checks values serde can't; `earlier` are the objects listed before this one (joint
    /// targets must be among them). Errors name the field below the object.
    pub(crate) fn validate(&self, earlier: &[ObjectSpec]) -> Result<(), FieldError> {
        let bad = |f: &str, reason: String| Err(FieldError::new(f, reason));
        limits::check_name(&self.name).map_err(|reason| FieldError::new("name", reason))?;
        if self.name.contains('/') {
            return bad("name", "must be without `/`".into());
        }
        if earlier.iter().any(|o| o.name == self.name) {
            return bad("name", format!("`{}` is used twice", self.name));
        }
        self.shape.validate()?;
        if let BodySpec::Dynamic {
            mass_kg,
            density_kg_per_m3,
        } = self.body
        {
            if mass_kg.is_some() && density_kg_per_m3.is_some() {
                return bad(
                    "body",
                    "give `mass_kg` or `density_kg_per_m3`, not both".into(),
                );
            }
            if let Some(m) = mass_kg {
                check_in("body.mass_kg", &limits::OBJECT_MASS_KG, m)?;
            }
            if let Some(d) = density_kg_per_m3 {
                check_in("body.density_kg_per_m3", &limits::DENSITY_KG_PER_M3, d)?;
            }
        }
        check_position("position", self.position)?;
        if !self.yaw_pitch_roll_deg.is_finite() {
            return bad("yaw_pitch_roll_deg", "must be finite".into());
        }
        limits::VELOCITY_M_PER_S
            .check_vec3(self.velocity_m_per_s)
            .map_err(|reason| FieldError::new("velocity_m_per_s", reason))?;
        if self.ccd && self.body == BodySpec::Static {
            return bad(
                "ccd",
                "is for dynamic bodies (a static one does not move)".into(),
            );
        }
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return bad("friction", format!("{} must be ≥ 0", self.friction));
        }
        if !(0.0..=1.0).contains(&self.restitution) {
            return bad(
                "restitution",
                format!("{} must be in [0, 1]", self.restitution),
            );
        }
        if let Some(joint) = &self.joint {
            validate_joint(joint, &self.name, earlier)?;
        }
        if let Some(b) = &self.buoyancy {
            check_nonnegative("buoyancy.lift_n_per_m3", b.lift_n_per_m3)?;
            check_in("buoyancy.size", &limits::SHAPE_SCALE, b.size)?;
            check_nonnegative("buoyancy.drag_n_s_per_m3", b.drag_n_s_per_m3)?;
        }
        if let Some(d) = &self.drive {
            if !matches!(self.joint, Some(JointSpec::Hinge { .. })) {
                return bad("drive", "a drive needs `joint: Hinge(...)`".into());
            }
            check_nonnegative("drive.amplitude_nm", d.amplitude_nm)?;
            check_nonnegative("drive.frequency_hz", d.frequency_hz)?;
        }
        if let Some(t) = &self.thrust {
            if !t.force_n.is_finite() {
                return bad("thrust.force_n", "must be finite".into());
            }
            check_nonnegative(
                "thrust.attitude_stiffness_per_s2",
                t.attitude_stiffness_per_s2,
            )?;
            check_nonnegative("thrust.attitude_damping_per_s", t.attitude_damping_per_s)?;
            if !t.pitch_per_foot_pitch.is_finite() {
                return bad("thrust.pitch_per_foot_pitch", "must be finite".into());
            }
            check_nonnegative("thrust.drag_n_s_per_m", t.drag_n_s_per_m)?;
        }
        if let Some(c) = &self.car {
            check_nonnegative("car.max_force_n", c.max_force_n)?;
            check_nonnegative("car.max_yaw_rate_rad_per_s", c.max_yaw_rate_rad_per_s)?;
            check_positive("car.full_steer_speed_m_per_s", c.full_steer_speed_m_per_s)?;
        }
        if let Some(g) = &self.gate {
            if self.body != BodySpec::Static {
                return bad("body", "a gate must be `Static`".into());
            }
            if g.watch == self.name {
                return bad("gate.watch", "a gate cannot watch itself".into());
            }
        }
        let moving = [
            self.joint.is_some(),
            self.buoyancy.is_some(),
            self.thrust.is_some(),
            self.car.is_some(),
        ];
        if self.body == BodySpec::Static && moving.contains(&true) {
            return bad(
                "body",
                "joints, buoyancy, thrust and cars need a `Dynamic` body".into(),
            );
        }
        Ok(())
    }
}

fn validate_joint(joint: &JointSpec, name: &str, earlier: &[ObjectSpec]) -> Result<(), FieldError> {
    if let JointTarget::Object(other) = joint.target()
        && !earlier.iter().any(|o| &o.name == other)
    {
        let reason = if other == name {
            "an object cannot be jointed to itself".into()
        } else {
            format!("no object `{other}` listed before `{name}`")
        };
        return Err(FieldError::new("joint.to", reason));
    }
    match joint {
        JointSpec::Rope {
            anchor,
            attach,
            length_m,
            ..
        } => {
            check_position("joint.anchor", *anchor)?;
            check_position("joint.attach", *attach)?;
            check_in("joint.length_m", &limits::OBJECT_SIZE_M, *length_m)
        }
        JointSpec::Hinge {
            anchor,
            attach,
            axis,
            limits_deg,
            spring_nm_per_rad,
            damping_nm_s_per_rad,
            ..
        } => {
            check_position("joint.anchor", *anchor)?;
            check_position("joint.attach", *attach)?;
            if !(axis.is_finite() && axis.length() > 1e-6) {
                return Err(FieldError::new("joint.axis", "must be a non-zero vector"));
            }
            check_nonnegative("joint.spring_nm_per_rad", *spring_nm_per_rad)?;
            check_nonnegative("joint.damping_nm_s_per_rad", *damping_nm_s_per_rad)?;
            if let Some((lo, hi)) = limits_deg
                && !(lo.is_finite() && hi.is_finite() && lo <= hi)
            {
                return Err(FieldError::new(
                    "joint.limits_deg",
                    format!("({lo}, {hi}) must be finite with min ≤ max"),
                ));
            }
            Ok(())
        }
    }
}

impl ShapeSpec {
    fn validate(&self) -> Result<(), FieldError> {
        match self {
            Self::Box { half_extents_m } => limits::OBJECT_SIZE_M
                .check_vec3(*half_extents_m)
                .map_err(|reason| FieldError::new("shape.half_extents_m", reason)),
            Self::Sphere { radius_m } => {
                check_in("shape.radius_m", &limits::OBJECT_SIZE_M, *radius_m)
            }
            Self::Capsule {
                half_height_m,
                radius_m,
            } => {
                check_in(
                    "shape.half_height_m",
                    &limits::HALF_HEIGHT_M,
                    *half_height_m,
                )?;
                check_in("shape.radius_m", &limits::OBJECT_SIZE_M, *radius_m)
            }
            Self::Mesh {
                asset, node, scale, ..
            } => {
                check_in("shape.scale", &limits::SHAPE_SCALE, *scale)?;
                assets::mesh_triangles(asset, node.as_deref(), 1.0)
                    .map(|_| ())
                    .map_err(|reason| FieldError::new("shape.asset", reason))
            }
        }
    }

    /// The same shape `factor` times as large.
    #[must_use]
    pub fn scaled(&self, factor: f32) -> Self {
        match self.clone() {
            Self::Box { half_extents_m } => Self::Box {
                half_extents_m: half_extents_m * factor,
            },
            Self::Sphere { radius_m } => Self::Sphere {
                radius_m: radius_m * factor,
            },
            Self::Capsule {
                half_height_m,
                radius_m,
            } => Self::Capsule {
                half_height_m: half_height_m * factor,
                radius_m: radius_m * factor,
            },
            Self::Mesh {
                asset,
                node,
                collider,
                scale,
            } => Self::Mesh {
                asset,
                node,
                collider,
                scale: scale * factor,
            },
        }
    }
}

fn positive(v: f32) -> bool {
    v.is_finite() && v > 0.0
}

fn check_positive(field: &str, v: f32) -> Result<(), FieldError> {
    if positive(v) {
        Ok(())
    } else {
        Err(FieldError::new(field, format!("{v} must be > 0")))
    }
}

fn check_nonnegative(field: &str, v: f32) -> Result<(), FieldError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(FieldError::new(field, format!("{v} must be ≥ 0")))
    }
}

fn check_in(field: &str, range: &limits::Range, v: f32) -> Result<(), FieldError> {
    range
        .check(v)
        .map_err(|reason| FieldError::new(field, reason))
}

/// Checks a position against [`limits::POSITION_M`].
pub(crate) fn check_position(field: &str, v: Vec3) -> Result<(), FieldError> {
    limits::POSITION_M
        .check_vec3(v)
        .map_err(|reason| FieldError::new(field, reason))
}
