//! What to draw in one frame: lit primitives, glTF models and unlit overlays.

use glam::{Mat4, Vec2, Vec3};

use crate::model::ModelId;
use crate::skin::SkinnedMeshId;

/// A linear-light RGBA colour (not premultiplied).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Color {
    /// Red, linear 0..1.
    pub r: f32,
    /// Green, linear 0..1.
    pub g: f32,
    /// Blue, linear 0..1.
    pub b: f32,
    /// Alpha (opacity), 0..1.
    pub a: f32,
}

impl Color {
    /// Opaque white.
    pub const WHITE: Self = Self::linear(1.0, 1.0, 1.0);
    /// Opaque black.
    pub const BLACK: Self = Self::linear(0.0, 0.0, 0.0);

    /// An opaque colour from linear components.
    pub const fn linear(r: f32, g: f32, b: f32) -> Self {
        Self { r, g, b, a: 1.0 }
    }

    /// An opaque colour from sRGB-encoded 8-bit components (what colour pickers show).
    pub fn from_srgb8(r: u8, g: u8, b: u8) -> Self {
        Self::linear(srgb_to_linear(r), srgb_to_linear(g), srgb_to_linear(b))
    }

    /// The same colour with alpha `a`.
    #[must_use]
    pub const fn with_alpha(self, a: f32) -> Self {
        Self { a, ..self }
    }

    /// As `[r, g, b, a]`.
    pub const fn to_array(self) -> [f32; 4] {
        [self.r, self.g, self.b, self.a]
    }
}

fn srgb_to_linear(value: u8) -> f32 {
    let c = f32::from(value) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Surface appearance of a lit primitive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Base colour (its alpha is ignored; see `opacity`). Multiplies a model's own base colour.
    pub color: Color,
    /// 0 = mirror-like highlight, 1 = fully diffuse.
    pub roughness: f32,
    /// 1 = opaque; below 1 the primitive is drawn in the translucent pass and casts no shadow
    /// (the ghost of the raw performance); at 0 it is not drawn.
    pub opacity: f32,
}

impl Material {
    /// An opaque material of `color` with medium roughness.
    pub const fn from_color(color: Color) -> Self {
        Self {
            color,
            roughness: 0.6,
            opacity: 1.0,
        }
    }

    /// The same material with `roughness`.
    #[must_use]
    pub const fn with_roughness(self, roughness: f32) -> Self {
        Self { roughness, ..self }
    }

    /// The same material with `opacity`.
    #[must_use]
    pub const fn with_opacity(self, opacity: f32) -> Self {
        Self { opacity, ..self }
    }

    /// True when the material goes to the translucent pass.
    pub fn is_translucent(&self) -> bool {
        self.opacity < 1.0
    }
}

impl Default for Material {
    fn default() -> Self {
        Self::from_color(Color::linear(0.7, 0.7, 0.7))
    }
}

/// The geometry of a lit primitive, in its local frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A capsule along local Y: a cylinder of `half_height_m` either side of the origin with
    /// hemispherical caps of `radius_m`.
    Capsule {
        /// Cap and cylinder radius, m.
        radius_m: f32,
        /// Half the length of the cylindrical part, m.
        half_height_m: f32,
    },
    /// A box centred on the origin.
    Box {
        /// Half extents along local X, Y, Z, m.
        half_extents_m: Vec3,
    },
    /// A sphere centred on the origin.
    Sphere {
        /// Radius, m.
        radius_m: f32,
    },
    /// A flat rectangle in the local XZ plane, facing +Y (the ground).
    Plane {
        /// Half size along local X and Z, m.
        half_size_m: Vec2,
    },
    /// A model uploaded with [`crate::Renderer::upload_model`], in its own units.
    Model(ModelId),
}

/// A lit, instanced primitive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Primitive {
    /// What to draw.
    pub shape: Shape,
    /// Where: the transform from the shape's local frame to the world (m). Build one with
    /// `Mat4::from_scale_rotation_translation` for position/rotation/scale.
    pub world_from_local: Mat4,
    /// How it looks.
    pub material: Material,
}

/// A lit skinned mesh deformed by joint matrices (an opaque character's body).
#[derive(Clone, Debug, PartialEq)]
pub struct SkinnedPrimitive {
    /// The mesh, uploaded with [`crate::Renderer::upload_skinned_mesh`].
    pub mesh: SkinnedMeshId,
    /// Its joint matrices in [`DrawList::joint_matrices`]: one world-from-bind matrix per
    /// joint of the mesh, in the mesh's joint order.
    pub joints: std::ops::Range<usize>,
    /// How it looks (drawn opaque: an opacity below 1 is treated as 1, 0 hides it).
    pub material: Material,
}

/// Whether an overlay is hidden by the geometry in front of it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DepthMode {
    /// Hidden behind nearer surfaces (force arrows, contact normals).
    #[default]
    Tested,
    /// Always visible, drawn after everything else (the COM marker seen through the body).
    OnTop,
}

/// A straight line of constant screen width.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    /// Start point in the world, m.
    pub start: Vec3,
    /// End point in the world, m.
    pub end: Vec3,
    /// Colour; alpha below 1 blends.
    pub color: Color,
    /// Width on screen, px.
    pub width_px: f32,
    /// Depth behaviour.
    pub depth: DepthMode,
}

/// A line with a cone head at its end (a force vector, a contact normal).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arrow {
    /// Tail in the world, m.
    pub start: Vec3,
    /// Tip in the world, m.
    pub end: Vec3,
    /// Colour.
    pub color: Color,
    /// Shaft width on screen, px.
    pub width_px: f32,
    /// Head length, m (capped at half the arrow's length).
    pub head_length_m: f32,
    /// Depth behaviour.
    pub depth: DepthMode,
}

/// A planar convex polygon, filled and/or outlined (the support polygon).
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    /// Corners in order around the polygon, in the world, m. Filling fans out from the first
    /// corner, which is right for convex polygons.
    pub points: Vec<Vec3>,
    /// Fill colour, if filled.
    pub fill: Option<Color>,
    /// Outline colour, if outlined.
    pub outline: Option<Color>,
    /// Outline width on screen, px.
    pub outline_width_px: f32,
    /// Depth behaviour.
    pub depth: DepthMode,
}

/// A round marker of constant screen size (the COM, contact points).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Marker {
    /// Centre in the world, m.
    pub position: Vec3,
    /// Colour.
    pub color: Color,
    /// Diameter on screen, px.
    pub size_px: f32,
    /// Depth behaviour.
    pub depth: DepthMode,
}

/// A square grid of lines on a horizontal plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Centre of the grid; its Y is the grid's height, m.
    pub center: Vec3,
    /// Half the side of the grid, m.
    pub half_extent_m: f32,
    /// Distance between neighbouring lines, m.
    pub spacing_m: f32,
    /// Every `major_every`-th line is a major line (0 = none).
    pub major_every: u32,
    /// Minor line colour.
    pub color: Color,
    /// Major line colour.
    pub major_color: Color,
}

impl Default for Grid {
    fn default() -> Self {
        Self {
            center: Vec3::ZERO,
            half_extent_m: 5.0,
            spacing_m: 0.5,
            major_every: 2,
            color: Color::linear(0.12, 0.12, 0.14).with_alpha(0.6),
            major_color: Color::linear(0.05, 0.05, 0.06).with_alpha(0.8),
        }
    }
}

/// The key light, the ambient light and the shadow map's coverage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lighting {
    /// Direction from the scene towards the key light (need not be unit length).
    pub key_direction: Vec3,
    /// Key light colour × intensity, linear.
    pub key_color: Color,
    /// Ambient light arriving from above.
    pub sky_color: Color,
    /// Ambient light arriving from below.
    pub ground_color: Color,
    /// Whether the key light casts shadows.
    pub shadows: bool,
    /// Centre of the sphere the shadow map covers, m.
    pub shadow_center: Vec3,
    /// Radius of the sphere the shadow map covers, m.
    pub shadow_radius_m: f32,
}

impl Default for Lighting {
    fn default() -> Self {
        Self {
            key_direction: Vec3::new(0.5, 1.0, 0.35),
            key_color: Color::linear(0.95, 0.9, 0.82),
            sky_color: Color::linear(0.32, 0.36, 0.42),
            ground_color: Color::linear(0.14, 0.12, 0.1),
            shadows: true,
            shadow_center: Vec3::new(0.0, 0.8, 0.0),
            shadow_radius_m: 4.0,
        }
    }
}

/// Everything to draw in one frame. Build it afresh (or [`DrawList::clear`] and refill it) every
/// frame; it holds no GPU resources.
#[derive(Clone, Debug, PartialEq)]
pub struct DrawList {
    /// Clear colour.
    pub background: Color,
    /// Lights and shadows.
    pub lighting: Lighting,
    /// Lit primitives and models.
    pub primitives: Vec<Primitive>,
    /// Skinned meshes.
    pub skinned: Vec<SkinnedPrimitive>,
    /// The joint matrices of every skinned primitive, back to back.
    pub joint_matrices: Vec<Mat4>,
    /// Lines.
    pub lines: Vec<Line>,
    /// Arrows.
    pub arrows: Vec<Arrow>,
    /// Polygons.
    pub polygons: Vec<Polygon>,
    /// Markers.
    pub markers: Vec<Marker>,
    /// The ground grid, if any (depth-tested).
    pub grid: Option<Grid>,
}

impl Default for DrawList {
    fn default() -> Self {
        Self {
            background: Color::linear(0.55, 0.62, 0.7),
            lighting: Lighting::default(),
            primitives: Vec::new(),
            skinned: Vec::new(),
            joint_matrices: Vec::new(),
            lines: Vec::new(),
            arrows: Vec::new(),
            polygons: Vec::new(),
            markers: Vec::new(),
            grid: None,
        }
    }
}

impl DrawList {
    /// Removes every item, keeping the background, lighting, grid and allocations.
    pub fn clear(&mut self) {
        self.primitives.clear();
        self.skinned.clear();
        self.joint_matrices.clear();
        self.lines.clear();
        self.arrows.clear();
        self.polygons.clear();
        self.markers.clear();
    }

    /// Adds a lit primitive.
    pub fn push_primitive(&mut self, shape: Shape, world_from_local: Mat4, material: Material) {
        self.primitives.push(Primitive {
            shape,
            world_from_local,
            material,
        });
    }

    /// Adds a skinned mesh posed by `joint_matrices` (world from bind, one per joint of the
    /// mesh, in its joint order).
    pub fn push_skinned(
        &mut self,
        mesh: SkinnedMeshId,
        joint_matrices: impl IntoIterator<Item = Mat4>,
        material: Material,
    ) {
        let start = self.joint_matrices.len();
        self.joint_matrices.extend(joint_matrices);
        self.skinned.push(SkinnedPrimitive {
            mesh,
            joints: start..self.joint_matrices.len(),
            material,
        });
    }

    /// Adds a capsule from `a` to `b` (both cap centres, m) of `radius_m`: the usual way to
    /// draw a character's limb.
    pub fn push_capsule_between(&mut self, a: Vec3, b: Vec3, radius_m: f32, material: Material) {
        let axis = b - a;
        let length = axis.length();
        let rotation = if length > 1e-9 {
            glam::Quat::from_rotation_arc(Vec3::Y, axis / length)
        } else {
            glam::Quat::IDENTITY
        };
        self.push_primitive(
            Shape::Capsule {
                radius_m,
                half_height_m: length * 0.5,
            },
            Mat4::from_rotation_translation(rotation, (a + b) * 0.5),
            material,
        );
    }

    /// Adds a line.
    pub fn push_line(
        &mut self,
        start: Vec3,
        end: Vec3,
        color: Color,
        width_px: f32,
        depth: DepthMode,
    ) {
        self.lines.push(Line {
            start,
            end,
            color,
            width_px,
            depth,
        });
    }

    /// Adds an arrow whose head is a fifth of its length (at most 0.15 m).
    pub fn push_arrow(
        &mut self,
        start: Vec3,
        end: Vec3,
        color: Color,
        width_px: f32,
        depth: DepthMode,
    ) {
        self.arrows.push(Arrow {
            start,
            end,
            color,
            width_px,
            head_length_m: ((end - start).length() * 0.2).min(0.15),
            depth,
        });
    }

    /// Adds a marker.
    pub fn push_marker(&mut self, position: Vec3, color: Color, size_px: f32, depth: DepthMode) {
        self.markers.push(Marker {
            position,
            color,
            size_px,
            depth,
        });
    }

    /// Adds a convex polygon.
    pub fn push_polygon(&mut self, polygon: Polygon) {
        self.polygons.push(polygon);
    }
}
