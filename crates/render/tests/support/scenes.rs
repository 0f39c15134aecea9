//! Canonical draw lists for goldens, behaviour tests and benchmarks.

use glam::{Mat4, Quat, Vec2, Vec3};
use kdcap_render::{
    Camera, Color, DepthMode, DrawList, Grid, Material, ModelId, OrbitCamera, Polygon, Shape,
};

/// Head centre of the standing character at the origin, m.
pub const HEAD: Vec3 = Vec3::new(0.0, 1.65, 0.0);
/// Its centre of mass (inside the lower trunk), m.
pub const COM: Vec3 = Vec3::new(0.0, 1.0, 0.0);

pub fn skin() -> Material {
    Material::from_color(Color::from_srgb8(196, 140, 105)).with_roughness(0.7)
}

pub fn ghost() -> Material {
    Material::from_color(Color::from_srgb8(90, 170, 255))
        .with_roughness(0.3)
        .with_opacity(0.35)
}

/// The ground plane plus the default grid.
pub fn ground(list: &mut DrawList) {
    list.push_primitive(
        Shape::Plane {
            half_size_m: Vec2::splat(6.0),
        },
        Mat4::IDENTITY,
        Material::from_color(Color::from_srgb8(185, 185, 175)).with_roughness(0.95),
    );
    list.grid = Some(Grid::default());
}

/// A standing capsule character (14 capsules, a head sphere, two box feet) facing +Z, with
/// `world_from_character` placing it.
pub fn character(list: &mut DrawList, world_from_character: Mat4, material: Material) {
    let p = |x: f32, y: f32, z: f32| world_from_character.transform_point3(Vec3::new(x, y, z));
    let limbs: [(Vec3, Vec3, f32); 14] = [
        (p(-0.09, 0.95, 0.0), p(0.09, 0.95, 0.0), 0.11),
        (p(0.0, 1.0, 0.0), p(0.0, 1.2, 0.0), 0.12),
        (p(0.0, 1.24, 0.0), p(0.0, 1.4, 0.0), 0.14),
        (p(0.0, 1.47, 0.0), p(0.0, 1.55, 0.0), 0.05),
        (p(-0.2, 1.42, 0.0), p(-0.25, 1.15, 0.0), 0.05),
        (p(0.2, 1.42, 0.0), p(0.25, 1.15, 0.0), 0.05),
        (p(-0.25, 1.15, 0.0), p(-0.28, 0.9, 0.05), 0.042),
        (p(0.25, 1.15, 0.0), p(0.28, 0.9, 0.05), 0.042),
        (p(-0.28, 0.88, 0.06), p(-0.29, 0.8, 0.08), 0.035),
        (p(0.28, 0.88, 0.06), p(0.29, 0.8, 0.08), 0.035),
        (p(-0.1, 0.9, 0.0), p(-0.11, 0.5, 0.02), 0.07),
        (p(0.1, 0.9, 0.0), p(0.11, 0.5, 0.02), 0.07),
        (p(-0.11, 0.48, 0.02), p(-0.11, 0.12, 0.0), 0.055),
        (p(0.11, 0.48, 0.02), p(0.11, 0.12, 0.0), 0.055),
    ];
    for (a, b, radius) in limbs {
        list.push_capsule_between(a, b, radius, material);
    }
    list.push_primitive(
        Shape::Sphere { radius_m: 0.11 },
        world_from_character * Mat4::from_translation(HEAD),
        material,
    );
    for x in [-0.11, 0.11] {
        list.push_primitive(
            Shape::Box {
                half_extents_m: Vec3::new(0.05, 0.04, 0.11),
            },
            world_from_character * Mat4::from_translation(Vec3::new(x, 0.04, 0.05)),
            material,
        );
    }
}

/// The three-quarter view used by the character goldens.
pub fn character_camera() -> Camera {
    OrbitCamera {
        target: Vec3::new(0.0, 0.85, 0.0),
        yaw_rad: 0.6,
        pitch_rad: 0.3,
        distance_m: 3.0,
        ..OrbitCamera::default()
    }
    .camera()
}

/// A closer view of the overlays around the character's lower body.
pub fn overlay_camera() -> Camera {
    OrbitCamera {
        target: Vec3::new(0.1, 0.65, 0.05),
        yaw_rad: 0.7,
        pitch_rad: 0.4,
        distance_m: 2.4,
        ..OrbitCamera::default()
    }
    .camera()
}

/// Golden 1: the standing character on the grid with its shadow.
pub fn standing_character() -> DrawList {
    let mut list = DrawList::default();
    ground(&mut list);
    character(&mut list, Mat4::IDENTITY, skin());
    list
}

/// A support polygon around the character's feet (convex, on the ground; wider than the
/// feet so the golden shows it).
pub fn support_polygon() -> Polygon {
    Polygon {
        points: vec![
            Vec3::new(-0.24, 0.0, -0.1),
            Vec3::new(0.24, 0.0, -0.1),
            Vec3::new(0.2, 0.0, 0.26),
            Vec3::new(-0.2, 0.0, 0.26),
        ],
        fill: Some(Color::linear(0.1, 0.8, 0.2).with_alpha(0.45)),
        outline: Some(Color::linear(0.0, 0.35, 0.05)),
        outline_width_px: 2.0,
        depth: DepthMode::Tested,
    }
}

pub const COM_COLOR: Color = Color::linear(1.0, 0.85, 0.0);

/// Golden 2: the character, its translucent ghost (the raw performance, leaning), the support
/// polygon, the COM marker on top, force arrows at the hands and contact normals at the feet.
pub fn overlays() -> DrawList {
    let mut list = DrawList::default();
    ground(&mut list);
    character(&mut list, Mat4::IDENTITY, skin());
    let lean =
        Mat4::from_rotation_translation(Quat::from_rotation_x(0.25), Vec3::new(0.35, 0.0, 0.15));
    character(&mut list, lean, ghost());
    list.push_polygon(support_polygon());
    list.push_marker(COM, COM_COLOR, 14.0, DepthMode::OnTop);
    list.push_line(
        COM,
        Vec3::new(COM.x, 0.0, COM.z),
        COM_COLOR.with_alpha(0.8),
        1.5,
        DepthMode::OnTop,
    );
    let force = Color::linear(0.9, 0.1, 0.6);
    list.push_arrow(
        Vec3::new(0.29, 0.8, 0.08),
        Vec3::new(0.29, 0.8, 0.6),
        force,
        3.0,
        DepthMode::Tested,
    );
    list.push_arrow(
        Vec3::new(-0.29, 0.8, 0.08),
        Vec3::new(-0.6, 1.0, 0.3),
        force,
        3.0,
        DepthMode::Tested,
    );
    let normal = Color::linear(0.1, 0.3, 1.0);
    for x in [-0.11, 0.11] {
        for z in [-0.05, 0.15] {
            let contact = Vec3::new(x, 0.0, z);
            list.push_marker(
                contact,
                Color::linear(0.05, 0.05, 0.05),
                7.0,
                DepthMode::Tested,
            );
            list.push_arrow(
                contact,
                contact + Vec3::Y * 0.3,
                normal,
                2.0,
                DepthMode::Tested,
            );
        }
    }
    list
}

/// Golden 3: a glTF model (the stapler) on a table-like box.
pub fn model_on_table(model: ModelId) -> DrawList {
    let mut list = DrawList::default();
    // A low light from the left so the shadow falls visibly onto the table.
    list.lighting.key_direction = Vec3::new(-0.7, 0.6, 0.3);
    list.lighting.shadow_center = Vec3::new(0.0, 0.0, 0.0);
    list.lighting.shadow_radius_m = 0.4;
    list.push_primitive(
        Shape::Box {
            half_extents_m: Vec3::new(0.3, 0.02, 0.2),
        },
        Mat4::from_translation(Vec3::new(0.0, -0.02, 0.0)),
        Material::from_color(Color::from_srgb8(120, 90, 60)),
    );
    list.push_primitive(
        Shape::Model(model),
        Mat4::from_rotation_y(0.4),
        Material::from_color(Color::WHITE).with_roughness(0.5),
    );
    list
}

pub fn model_camera() -> Camera {
    Camera::look_at(Vec3::new(0.1, 0.26, 0.26), Vec3::new(0.0, 0.03, 0.0))
        .with_fov_y_rad(45_f32.to_radians())
}

/// `count` objects (boxes and spheres) on a ring around the origin.
pub fn objects(list: &mut DrawList, count: usize) {
    for i in 0..count {
        let angle = i as f32 / count as f32 * std::f32::consts::TAU;
        let at = Vec3::new(angle.cos() * 2.5, 0.15, angle.sin() * 2.5);
        let color = Color::linear(
            0.2 + 0.6 * (i % 3) as f32 / 2.0,
            0.3,
            0.8 - 0.6 * (i % 2) as f32,
        );
        let shape = if i % 2 == 0 {
            Shape::Box {
                half_extents_m: Vec3::splat(0.15),
            }
        } else {
            Shape::Sphere { radius_m: 0.15 }
        };
        list.push_primitive(
            shape,
            Mat4::from_rotation_translation(Quat::from_rotation_y(angle), at),
            Material::from_color(color),
        );
    }
}

/// Golden 4 scene: what the character sees; its own body is left out (the app hides the head)
/// except its hands. Objects stand in front of it at +Z.
pub fn first_person_world() -> DrawList {
    let mut list = DrawList::default();
    ground(&mut list);
    for (i, x) in [-0.8_f32, 0.0, 0.8].into_iter().enumerate() {
        list.push_primitive(
            Shape::Box {
                half_extents_m: Vec3::new(0.2, 0.4 + 0.2 * i as f32, 0.2),
            },
            Mat4::from_translation(Vec3::new(x, 0.4 + 0.2 * i as f32, 2.0 + i as f32 * 0.5)),
            Material::from_color(Color::from_srgb8(
                70 + 60 * i as u8,
                110,
                200 - 50 * i as u8,
            )),
        );
    }
    list.push_primitive(
        Shape::Sphere { radius_m: 0.25 },
        Mat4::from_translation(Vec3::new(0.5, 0.25, 1.2)),
        Material::from_color(Color::from_srgb8(230, 200, 60)).with_roughness(0.2),
    );
    // The actor's forearms reaching forward into view.
    for x in [-0.22, 0.22] {
        list.push_capsule_between(
            Vec3::new(x, 1.2, 0.3),
            Vec3::new(x * 1.1, 1.15, 0.55),
            0.04,
            skin(),
        );
    }
    list.push_arrow(
        Vec3::new(0.5, 0.25, 1.2),
        Vec3::new(0.5, 0.8, 1.2),
        Color::linear(0.9, 0.1, 0.6),
        3.0,
        DepthMode::Tested,
    );
    list
}

/// The head looking slightly down, as an actor does when reaching for something.
pub fn head_transform() -> Mat4 {
    Mat4::from_rotation_translation(Quat::from_rotation_x(0.35), HEAD)
}

/// A tube of radius 0.08 m from y = 0 to y = 1 m skinned to two joints: joint 0 at the
/// origin holds the lower part, joint 1 at y = 0.5 m the upper part, blended over 0.4..0.6 m.
pub fn skinned_bar() -> kdcap_render::SkinnedMesh {
    const SIDES: u32 = 16;
    const RINGS: u32 = 21;
    let mut vertices = Vec::new();
    for ring in 0..RINGS {
        let y = ring as f32 / (RINGS - 1) as f32;
        let upper = ((y - 0.4) / 0.2).clamp(0.0, 1.0);
        for side in 0..SIDES {
            let a = side as f32 / SIDES as f32 * std::f32::consts::TAU;
            let normal = Vec3::new(a.cos(), 0.0, a.sin());
            vertices.push(kdcap_render::SkinnedVertex {
                position: normal * 0.08 + Vec3::Y * y,
                normal,
                uv: [0.0; 2],
                joints: [0, 1, 0, 0],
                weights: [1.0 - upper, upper, 0.0, 0.0],
            });
        }
    }
    let mut indices = Vec::new();
    for ring in 0..RINGS - 1 {
        for side in 0..SIDES {
            let at = |r: u32, s: u32| r * SIDES + s % SIDES;
            let (p00, p01) = (at(ring, side), at(ring, side + 1));
            let (p10, p11) = (at(ring + 1, side), at(ring + 1, side + 1));
            indices.extend([p00, p10, p01, p01, p10, p11]);
        }
    }
    kdcap_render::SkinnedMesh::new(vertices, indices, 2).expect("a valid bar")
}

/// The bar's joint 1 bent by `angle_rad` about +Z at its pivot (0, 0.5, 0), joint 0 left
/// in place: the skinning matrices of that pose.
pub fn bar_pose(angle_rad: f32) -> [Mat4; 2] {
    let pivot = Vec3::Y * 0.5;
    [
        Mat4::IDENTITY,
        Mat4::from_translation(pivot)
            * Mat4::from_quat(Quat::from_rotation_z(angle_rad))
            * Mat4::from_translation(-pivot),
    ]
}
