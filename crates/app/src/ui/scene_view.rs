//! Snapshot → draw list: what the operator viewport and the actor projection show.

use std::sync::{Arc, Weak};

use glam::{Mat4, Vec3};
use kdcap_render::{
    Color, DepthMode, DrawList, Grid, Material, Polygon, Renderer, Shape, SkinnedMeshId,
    SkinnedPrimitive,
};

use crate::sim::{CharacterSkin, CharacterView, ObjectShape, ObjectView, Snapshot};

/// What to include in a view.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[expect(
    clippy::struct_excessive_bools,
    reason = "independent view toggles, each a checkbox"
)]
pub struct ViewOptions {
    /// The raw performance as a translucent stick figure.
    pub ghost: bool,
    /// Contact force arrows (the normal force at each contact point, from the read-out).
    pub forces: bool,
    /// Kinematic-servo pull arrows (per body, toward its target).
    pub servo_forces: bool,
    /// Support polygon and centre of mass (green inside, red outside).
    pub balance: bool,
    /// The physics view: the simulated capsules instead of the skinned characters.
    pub physics_view: bool,
}

impl Default for ViewOptions {
    fn default() -> Self {
        Self {
            ghost: true,
            forces: true,
            servo_forces: false,
            balance: true,
            physics_view: false,
        }
    }
}

impl ViewOptions {
    /// The actor's defaults: the character and the scene, no debug overlays.
    pub const ACTOR: Self = Self {
        ghost: false,
        forces: false,
        servo_forces: false,
        balance: false,
        physics_view: false,
    };
}

/// The skinned meshes one renderer holds, uploaded on first sight of a character's skin and
/// freed when no snapshot holds that skin any more (a restarted scene builds new ones).
#[derive(Debug, Default)]
pub struct SkinUploads {
    uploaded: Vec<(Weak<CharacterSkin>, SkinnedMeshId)>,
}

impl SkinUploads {
    /// Uploads what `snap`'s characters need and frees what none holds; returns each
    /// character's mesh (`None`: capsules).
    pub fn sync(&mut self, renderer: &mut Renderer, snap: &Snapshot) -> Vec<Option<SkinnedMeshId>> {
        self.uploaded.retain(|(skin, id)| {
            let alive = skin.strong_count() > 0;
            if !alive {
                renderer.remove_skinned_mesh(*id);
            }
            alive
        });
        snap.characters
            .iter()
            .map(|c| {
                let skin = c.skin.as_ref()?;
                let known = self
                    .uploaded
                    .iter()
                    .find(|(s, _)| std::ptr::eq(s.as_ptr(), Arc::as_ptr(skin)))
                    .map(|(_, id)| *id);
                Some(known.unwrap_or_else(|| {
                    let id = renderer.upload_skinned_mesh(&skin.mesh);
                    self.uploaded.push((Arc::downgrade(skin), id));
                    id
                }))
            })
            .collect()
    }
}

/// Metres of arrow per newton of force.
const ARROW_M_PER_N: f32 = 0.002;
/// Longest arrow drawn, metres (the feet's servo is 125× the others').
const ARROW_MAX_M: f32 = 0.4;

fn character_color(index: usize) -> Color {
    const PALETTE: [(u8, u8, u8); 3] = [(214, 140, 62), (80, 140, 210), (120, 180, 90)];
    let (r, g, b) = PALETTE[index % PALETTE.len()];
    Color::from_srgb8(r, g, b)
}

/// Fills `out` with the scene of `snap` (clearing it first); `meshes` are the characters'
/// uploaded skins ([`SkinUploads::sync`]; missing ones are drawn as capsules).
pub fn build(
    snap: &Snapshot,
    options: ViewOptions,
    meshes: &[Option<SkinnedMeshId>],
    out: &mut DrawList,
) {
    out.clear();
    out.grid = Some(Grid::default());
    out.push_primitive(
        Shape::Plane {
            half_size_m: glam::Vec2::splat(10.0),
        },
        Mat4::IDENTITY,
        Material::from_color(Color::from_srgb8(150, 150, 145)),
    );
    for (i, character) in snap.characters.iter().enumerate() {
        let mesh = meshes.get(i).copied().flatten();
        push_character(i, character, options, mesh, out);
    }
    for object in &snap.objects {
        push_object(object, out);
    }
}

fn push_object(object: &ObjectView, out: &mut DrawList) {
    let pose = Mat4::from_rotation_translation(object.rotation, object.position);
    let (shape, pose) = match object.shape {
        ObjectShape::Box { half_extents } => (
            Shape::Box {
                half_extents_m: half_extents,
            },
            pose,
        ),
        ObjectShape::Sphere { radius } => (Shape::Sphere { radius_m: radius }, pose),
        ObjectShape::Capsule {
            radius,
            half_height,
        } => (
            Shape::Capsule {
                radius_m: radius,
                half_height_m: half_height,
            },
            pose,
        ),
        ObjectShape::Bounds {
            centre,
            half_extents,
        } => (
            Shape::Box {
                half_extents_m: half_extents,
            },
            pose * Mat4::from_translation(centre),
        ),
    };
    // Moving objects get a sand colour of their own, apart from the characters' palette (a
    // bluish one read as the second character's, the tug-of-war bar as a blue limb).
    let color = if object.is_static {
        Color::from_srgb8(120, 125, 140)
    } else {
        Color::from_srgb8(190, 165, 100)
    };
    out.push_primitive(shape, pose, Material::from_color(color));
    if let Some([a, b]) = object.rope {
        out.push_line(a, b, Color::linear(0.9, 0.9, 0.9), 2.0, DepthMode::Tested);
    }
}

fn push_character(
    index: usize,
    c: &CharacterView,
    options: ViewOptions,
    mesh: Option<SkinnedMeshId>,
    out: &mut DrawList,
) {
    let material = Material::from_color(character_color(index));
    let skinned = match (&c.skin, mesh) {
        (Some(skin), Some(mesh)) if !options.physics_view && !c.bodies.is_empty() => {
            let start = out.joint_matrices.len();
            skin.joint_matrices(&c.bodies, &mut out.joint_matrices);
            out.skinned.push(SkinnedPrimitive {
                mesh,
                joints: start..out.joint_matrices.len(),
                material: material.with_roughness(0.5),
            });
            true
        }
        _ => false,
    };
    for body in &c.bodies {
        if !skinned {
            match body.box_shape {
                Some((half_extents_m, in_body)) => out.push_primitive(
                    Shape::Box { half_extents_m },
                    Mat4::from_rotation_translation(body.rotation * in_body, body.position),
                    material,
                ),
                None => {
                    out.push_capsule_between(body.bone[0], body.bone[1], body.radius, material);
                }
            }
        }
        if options.servo_forces && body.force.length_squared() > 1e-6 {
            out.push_arrow(
                body.position,
                body.position + (body.force * ARROW_M_PER_N).clamp_length_max(ARROW_MAX_M),
                Color::linear(0.9, 0.8, 0.1),
                3.0,
                DepthMode::OnTop,
            );
        }
    }
    if options.forces {
        for contact in &c.contacts {
            if contact.force.length_squared() > 1e-6 {
                let arrow = (contact.force * ARROW_M_PER_N).clamp_length_max(ARROW_MAX_M);
                out.push_arrow(
                    contact.point,
                    contact.point + arrow,
                    Color::linear(0.1, 0.8, 0.9),
                    2.0,
                    DepthMode::OnTop,
                );
            }
        }
    }
    if options.ghost {
        let ghost = Color::linear(0.2, 0.6, 1.0).with_alpha(0.7);
        for &[a, b] in &c.ghost_bones {
            out.push_line(a, b, ghost, 3.0, DepthMode::OnTop);
        }
    }
    for hand in &c.hands {
        if let Some([at_hand, at_target]) = hand.anchors {
            let color = Color::linear(0.9, 0.2, 0.9);
            out.push_line(at_hand, at_target, color, 3.0, DepthMode::OnTop);
            out.push_marker(at_target, color, 8.0, DepthMode::OnTop);
        }
    }
    if options.balance {
        push_balance(c, out);
    }
}

/// The support polygon and the COM with its ground projection: green when the projection
/// is inside the polygon, red outside (or without support), as the balance estimate says.
fn push_balance(c: &CharacterView, out: &mut DrawList) {
    let Some(com) = c.com else {
        return;
    };
    let color = if c.com_inside {
        Color::linear(0.1, 0.8, 0.2)
    } else {
        Color::linear(0.9, 0.1, 0.1)
    };
    let polygon = &c.support_polygon;
    let ground_y = polygon.first().map_or(0.0, |p| p.y) + 0.005;
    match polygon.len() {
        0 => {}
        1 => out.push_marker(polygon[0], color, 6.0, DepthMode::OnTop),
        2 => out.push_line(polygon[0], polygon[1], color, 2.0, DepthMode::OnTop),
        _ => out.push_polygon(Polygon {
            points: polygon.iter().map(|p| *p + Vec3::Y * 0.002).collect(),
            fill: Some(color.with_alpha(0.35)),
            outline: Some(color),
            outline_width_px: 2.0,
            depth: DepthMode::OnTop,
        }),
    }
    let ground = Vec3::new(com.x, ground_y, com.z);
    out.push_marker(ground, color, 10.0, DepthMode::OnTop);
    // Depth-tested: the drop line shows between the legs, not across the pelvis in front.
    out.push_line(com, ground, color, 2.0, DepthMode::Tested);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{BodyView, ContactView};
    use glam::Quat;
    use kdcap_kd::LimbClass;

    #[test]
    fn bodies_forces_ghost_balance_and_grasps_reach_the_draw_list() {
        let body = BodyView {
            name: "pelvis".to_owned(),
            class: LimbClass::Other,
            position: Vec3::new(0.0, 1.0, 0.0),
            origin: Vec3::new(0.0, 0.9, 0.0),
            rotation: Quat::IDENTITY,
            bone: [Vec3::new(0.0, 0.9, 0.0), Vec3::new(0.0, 1.1, 0.0)],
            radius: 0.1,
            box_shape: None,
            multiplier: 1.0,
            force: Vec3::new(0.0, 100.0, 0.0),
        };
        let mut character = CharacterView {
            bodies: vec![body],
            ghost_bones: vec![[Vec3::ZERO, Vec3::Y]],
            com: Some(Vec3::new(3.0, 1.0, 0.0)),
            support_polygon: vec![
                Vec3::new(-0.1, 0.0, -0.1),
                Vec3::new(0.1, 0.0, -0.1),
                Vec3::new(0.1, 0.0, 0.1),
            ],
            com_inside: false,
            contacts: vec![ContactView {
                point: Vec3::new(0.1, 0.0, 0.1),
                force: Vec3::new(0.0, 300.0, 0.0),
            }],
            ..CharacterView::default()
        };
        character.hands[1].anchors = Some([Vec3::X, Vec3::new(1.0, 0.0, 0.1)]);
        let mut snap = Snapshot {
            characters: vec![character],
            ..Snapshot::default()
        };
        let mut list = DrawList::default();
        build(&snap, ViewOptions::default(), &[], &mut list);
        assert_eq!(list.primitives.len(), 2, "floor and one body");
        assert_eq!(list.arrows.len(), 1, "the contact force (servo pulls off)");
        assert!((list.arrows[0].end - list.arrows[0].start).y > 0.0);
        assert_eq!(
            list.lines.len(),
            3,
            "one ghost bone, the grasp line and the COM drop line"
        );
        assert_eq!(list.polygons.len(), 1);
        // COM outside the polygon: red.
        let com_marker = list.markers.last().unwrap();
        assert!(com_marker.color.r > 0.5 && com_marker.color.g < 0.5);
        snap.characters[0].com_inside = true;
        build(&snap, ViewOptions::default(), &[], &mut list);
        let com_marker = list.markers.last().unwrap();
        assert!(
            com_marker.color.g > 0.5 && com_marker.color.r < 0.5,
            "inside: green"
        );
        build(
            &snap,
            ViewOptions {
                forces: false,
                servo_forces: true,
                ghost: false,
                balance: false,
                physics_view: false,
            },
            &[],
            &mut list,
        );
        assert_eq!(list.arrows.len(), 1, "the servo pull only");
        assert_eq!(list.lines.len(), 1, "the grasp line only");
        assert!(list.polygons.is_empty());
    }
}
