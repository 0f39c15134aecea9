//! Snapshot → draw list: what the operator viewport and the actor projection show.

use glam::{Mat4, Vec3};
use kdcap_render::{Color, DepthMode, DrawList, Grid, Material, Polygon, Shape};

use crate::sim::{CharacterView, Snapshot};

/// What to include in a view.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ViewOptions {
    /// The raw performance as a translucent stick figure.
    pub ghost: bool,
    /// Kinematic-servo force arrows.
    pub forces: bool,
    /// Support polygon and centre of mass.
    pub balance: bool,
}

impl Default for ViewOptions {
    fn default() -> Self {
        Self {
            ghost: true,
            forces: true,
            balance: true,
        }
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

/// Fills `out` with the scene of `snap` (clearing it first).
pub fn build(snap: &Snapshot, options: ViewOptions, out: &mut DrawList) {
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
        push_character(i, character, options, out);
    }
    for object in &snap.objects {
        out.push_primitive(
            Shape::Box {
                half_extents_m: object.half_extents,
            },
            Mat4::from_rotation_translation(object.rotation, object.position),
            Material::from_color(Color::from_srgb8(110, 120, 190)),
        );
    }
}

fn push_character(index: usize, c: &CharacterView, options: ViewOptions, out: &mut DrawList) {
    let material = Material::from_color(character_color(index));
    for body in &c.bodies {
        out.push_capsule_between(body.bone[0], body.bone[1], body.radius, material);
        if options.forces && body.force.length_squared() > 1e-6 {
            out.push_arrow(
                body.position,
                body.position + (body.force * ARROW_M_PER_N).clamp_length_max(ARROW_MAX_M),
                Color::linear(0.9, 0.8, 0.1),
                3.0,
                DepthMode::OnTop,
            );
        }
    }
    if options.ghost {
        let ghost = Color::linear(0.2, 0.6, 1.0).with_alpha(0.7);
        for &[a, b] in &c.ghost_bones {
            out.push_line(a, b, ghost, 3.0, DepthMode::OnTop);
        }
    }
    if options.balance
        && let (Some(com), Some(polygon)) = (c.com, &c.support_polygon)
    {
        let ground = Vec3::new(com.x, polygon.first().map_or(0.0, |p| p.y) + 0.005, com.z);
        let inside = point_in_polygon_xz(ground, polygon);
        let color = if inside {
            Color::linear(0.1, 0.8, 0.2)
        } else {
            Color::linear(0.9, 0.1, 0.1)
        };
        out.push_polygon(Polygon {
            points: polygon.clone(),
            fill: Some(color.with_alpha(0.35)),
            outline: Some(color),
            outline_width_px: 2.0,
            depth: DepthMode::OnTop,
        });
        out.push_marker(ground, color, 10.0, DepthMode::OnTop);
        out.push_line(com, ground, color, 2.0, DepthMode::OnTop);
    }
}

/// Whether `p` lies inside the convex or concave polygon `polygon`, on the ground plane (XZ).
pub fn point_in_polygon_xz(p: Vec3, polygon: &[Vec3]) -> bool {
    let mut inside = false;
    let n = polygon.len();
    for i in 0..n {
        let a = polygon[i];
        let b = polygon[(i + n - 1) % n];
        if (a.z > p.z) != (b.z > p.z) {
            let x = a.x + (p.z - a.z) * (b.x - a.x) / (b.z - a.z);
            if p.x < x {
                inside = !inside;
            }
        }
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::BodyView;
    use glam::Quat;
    use kdcap_kd::LimbClass;

    #[test]
    fn point_in_square() {
        let square = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 1.0),
            Vec3::new(0.0, 0.0, 1.0),
        ];
        assert!(point_in_polygon_xz(Vec3::new(0.5, 3.0, 0.5), &square));
        assert!(!point_in_polygon_xz(Vec3::new(1.5, 0.0, 0.5), &square));
        assert!(!point_in_polygon_xz(Vec3::new(0.5, 0.0, -0.1), &square));
    }

    #[test]
    fn bodies_forces_ghost_and_balance_reach_the_draw_list() {
        let body = BodyView {
            name: "pelvis".to_owned(),
            class: LimbClass::Other,
            position: Vec3::new(0.0, 1.0, 0.0),
            rotation: Quat::IDENTITY,
            bone: [Vec3::new(0.0, 0.9, 0.0), Vec3::new(0.0, 1.1, 0.0)],
            radius: 0.1,
            multiplier: 1.0,
            force: Vec3::new(0.0, 100.0, 0.0),
        };
        let character = CharacterView {
            bodies: vec![body],
            ghost_bones: vec![[Vec3::ZERO, Vec3::Y]],
            com: Some(Vec3::new(3.0, 1.0, 0.0)),
            support_polygon: Some(vec![
                Vec3::new(-0.1, 0.0, -0.1),
                Vec3::new(0.1, 0.0, -0.1),
                Vec3::new(0.1, 0.0, 0.1),
            ]),
            ..CharacterView::default()
        };
        let snap = Snapshot {
            characters: vec![character],
            ..Snapshot::default()
        };
        let mut list = DrawList::default();
        build(&snap, ViewOptions::default(), &mut list);
        assert_eq!(list.primitives.len(), 2, "floor and one body");
        assert_eq!(list.arrows.len(), 1);
        assert_eq!(list.lines.len(), 2, "one ghost bone and the COM drop line");
        assert_eq!(list.polygons.len(), 1);
        // COM outside the polygon: red.
        assert!(list.markers[0].color.r > 0.5 && list.markers[0].color.g < 0.5);
        build(
            &snap,
            ViewOptions {
                forces: false,
                ghost: false,
                balance: false,
            },
            &mut list,
        );
        assert!(list.arrows.is_empty() && list.lines.is_empty() && list.polygons.is_empty());
    }
}
