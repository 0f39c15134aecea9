//! Stick-figure filmstrips of a clip, drawn on the CPU into an [`image::RgbaImage`].
//!
//! Each panel shows one frame, sampled evenly over the clip, seen from the front (the performer
//! faces the viewer, its left on the right of the panel), the side (from the performer's right,
//! facing right) or the top (forward up). The performer's left side is blue, the right red, the
//! trunk and head dark grey; the floor is a grey line. All panels share one scale so sizes
//! compare; each panel is centred on the root so a walk stays in view.

use glam::{Vec2, Vec3};
use image::{Rgba, RgbaImage};
use kdcap_mocap::naming::{Side, joint_sides};
use kdcap_mocap::{Pose, Skeleton, WorldPose};

/// Which way the camera looks at the performer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum View {
    /// From +Z toward −Z (facing a performer who faces +Z).
    #[default]
    Front,
    /// From the performer's right (−X) toward +X.
    Side,
    /// From above, +Z up the panel.
    Top,
}

impl View {
    /// Projects a world point (Y up) to panel coordinates (x right, y up), metres.
    fn project(self, p: Vec3) -> Vec2 {
        match self {
            Self::Front => Vec2::new(p.x, p.y),
            Self::Side => Vec2::new(p.z, p.y),
            Self::Top => Vec2::new(-p.x, p.z),
        }
    }
}

/// How to draw a filmstrip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripOptions {
    /// Number of panels (frames shown), at least 1.
    pub frames: usize,
    /// The camera.
    pub view: View,
    /// Width of one panel, pixels.
    pub panel_width_px: u32,
    /// Height of one panel, pixels.
    pub panel_height_px: u32,
}

impl Default for StripOptions {
    fn default() -> Self {
        Self {
            frames: 8,
            view: View::Front,
            panel_width_px: 160,
            panel_height_px: 240,
        }
    }
}

/// Why a filmstrip cannot be drawn.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PreviewError {
    /// The clip has no frames.
    #[error("the clip has no frames to preview")]
    NoFrames,
    /// Zero panels, or panels too small to draw in.
    #[error(
        "a filmstrip needs at least 1 panel of at least 16×16 pixels (got {frames} of {width}×{height})"
    )]
    BadSize {
        /// Requested panels.
        frames: usize,
        /// Panel width, pixels.
        width: u32,
        /// Panel height, pixels.
        height: u32,
    },
    /// A pose has NaN or infinite values.
    #[error("frame {frame} has non-finite joint values")]
    NotFinite {
        /// The frame index.
        frame: usize,
    },
}

const BACKGROUND: Rgba<u8> = Rgba([255, 255, 255, 255]);
const FLOOR: Rgba<u8> = Rgba([170, 170, 170, 255]);
const BORDER: Rgba<u8> = Rgba([210, 210, 210, 255]);
const CENTRE: Rgba<u8> = Rgba([60, 60, 60, 255]);
const LEFT: Rgba<u8> = Rgba([40, 90, 220, 255]);
const RIGHT: Rgba<u8> = Rgba([220, 50, 40, 255]);

/// Draws `options.frames` panels of `poses` (a clip on `skeleton`) side by side.
pub fn filmstrip(
    skeleton: &Skeleton,
    poses: &[Pose],
    options: &StripOptions,
) -> Result<RgbaImage, PreviewError> {
    let (w, h) = (options.panel_width_px, options.panel_height_px);
    if options.frames == 0 || w < 16 || h < 16 {
        return Err(PreviewError::BadSize {
            frames: options.frames,
            width: w,
            height: h,
        });
    }
    if poses.is_empty() {
        return Err(PreviewError::NoFrames);
    }
    let picks: Vec<usize> = (0..options.frames)
        .map(|k| {
            if options.frames == 1 {
                0
            } else {
                k * (poses.len() - 1) / (options.frames - 1)
            }
        })
        .collect();
    let mut worlds = Vec::with_capacity(picks.len());
    for &f in &picks {
        if !poses[f].is_finite() {
            return Err(PreviewError::NotFinite { frame: f });
        }
        worlds.push(poses[f].forward_kinematics(skeleton));
    }
    let view = options.view;
    // One scale for all panels: the largest extent of any figure around its root, with margin.
    let mut extent = Vec2::splat(1.0e-3);
    let mut floor_min = f32::INFINITY;
    for world in &worlds {
        let root = view.project(world.positions[0]);
        for p in figure_points(skeleton, world) {
            let d = view.project(p) - root;
            extent = extent.max(d.abs());
            floor_min = floor_min.min(view.project(p).y);
        }
    }
    let scale = (0.45 * w as f32 / extent.x).min(0.45 * h as f32 / extent.y);
    let mut image = RgbaImage::from_pixel(w * options.frames as u32, h, BACKGROUND);
    for (k, world) in worlds.iter().enumerate() {
        let origin_x = (k as u32 * w) as f32;
        let root = view.project(world.positions[0]);
        // Front and side views stand the figures on a common floor line; the top view centres.
        let base_y = if view == View::Top {
            root.y
        } else {
            floor_min.min(0.0)
        };
        let to_px = |p: Vec3| {
            let q = view.project(p);
            let x = origin_x + 0.5 * w as f32 + (q.x - root.x) * scale;
            let y = if view == View::Top {
                0.5 * h as f32 - (q.y - base_y) * scale
            } else {
                0.92 * h as f32 - (q.y - base_y) * scale
            };
            Vec2::new(x, y)
        };
        draw_panel_frame(&mut image, k as u32 * w, w, h);
        if view != View::Top {
            let floor = to_px(Vec3::new(world.positions[0].x, 0.0, world.positions[0].z)).y;
            draw_line(
                &mut image,
                Vec2::new(origin_x + 4.0, floor),
                Vec2::new(origin_x + w as f32 - 4.0, floor),
                1,
                FLOOR,
            );
        }
        draw_figure(&mut image, skeleton, world, &to_px);
    }
    Ok(image)
}

/// Every joint position and end site of a figure.
fn figure_points<'a>(
    skeleton: &'a Skeleton,
    world: &'a WorldPose,
) -> impl Iterator<Item = Vec3> + 'a {
    skeleton
        .joints
        .iter()
        .enumerate()
        .flat_map(move |(j, joint)| {
            let p = world.positions[j];
            let tip = joint.end_site.map(|e| p + world.rotations[j] * e);
            std::iter::once(p).chain(tip)
        })
}

/// The colour of a bone on `side` (see [`kdcap_mocap::naming::joint_sides`]).
fn side_colour(side: Option<Side>) -> Rgba<u8> {
    match side {
        Some(Side::Left) => LEFT,
        Some(Side::Right) => RIGHT,
        None => CENTRE,
    }
}

fn draw_figure(
    image: &mut RgbaImage,
    skeleton: &Skeleton,
    world: &WorldPose,
    to_px: &dyn Fn(Vec3) -> Vec2,
) {
    // The left side first: the side view looks from the right, so the right side is near.
    let sides = joint_sides(skeleton);
    let mut order: Vec<usize> = (0..skeleton.joint_count()).collect();
    order.sort_by_key(|&j| match sides[j] {
        Some(Side::Left) => 0,
        Some(Side::Right) => 1,
        None => 2,
    });
    for j in order {
        let joint = &skeleton.joints[j];
        let colour = side_colour(sides[j]);
        let p = world.positions[j];
        if let Some(parent) = joint.parent {
            draw_line(image, to_px(world.positions[parent]), to_px(p), 2, colour);
        }
        if let Some(end) = joint.end_site {
            draw_line(
                image,
                to_px(p),
                to_px(p + world.rotations[j] * end),
                2,
                colour,
            );
        }
        draw_disc(image, to_px(p), 2, colour);
    }
}

fn draw_panel_frame(image: &mut RgbaImage, x0: u32, w: u32, h: u32) {
    let (x0, x1) = (x0 as f32, (x0 + w - 1) as f32);
    let y1 = (h - 1) as f32;
    for (a, b) in [
        ((x0, 0.0), (x1, 0.0)),
        ((x1, 0.0), (x1, y1)),
        ((x1, y1), (x0, y1)),
        ((x0, y1), (x0, 0.0)),
    ] {
        draw_line(image, Vec2::from(a), Vec2::from(b), 0, BORDER);
    }
}

/// Plots a filled disc of `radius` pixels (0: one pixel), clipped to the image.
fn draw_disc(image: &mut RgbaImage, centre: Vec2, radius: i32, colour: Rgba<u8>) {
    let (cx, cy) = (centre.x.round() as i64, centre.y.round() as i64);
    let r = i64::from(radius);
    for dy in -r..=r {
        for dx in -r..=r {
            if dx * dx + dy * dy <= r * r {
                put(image, cx + dx, cy + dy, colour);
            }
        }
    }
}

fn put(image: &mut RgbaImage, x: i64, y: i64, colour: Rgba<u8>) {
    if x >= 0 && y >= 0 && x < i64::from(image.width()) && y < i64::from(image.height()) {
        image.put_pixel(x as u32, y as u32, colour);
    }
}

/// Bresenham's line from `a` to `b`, each step stamped with a disc of `radius` pixels.
fn draw_line(image: &mut RgbaImage, a: Vec2, b: Vec2, radius: i32, colour: Rgba<u8>) {
    if !(a.is_finite() && b.is_finite()) {
        return;
    }
    let limit = 4.0 * (image.width() + image.height()) as f32;
    let (a, b) = (
        a.clamp(Vec2::splat(-limit), Vec2::splat(limit)),
        b.clamp(Vec2::splat(-limit), Vec2::splat(limit)),
    );
    let (mut x, mut y) = (a.x.round() as i64, a.y.round() as i64);
    let (x1, y1) = (b.x.round() as i64, b.y.round() as i64);
    let (dx, dy) = ((x1 - x).abs(), -(y1 - y).abs());
    let (sx, sy) = (if x < x1 { 1 } else { -1 }, if y < y1 { 1 } else { -1 });
    let mut err = dx + dy;
    loop {
        if radius == 0 {
            put(image, x, y, colour);
        } else {
            draw_disc(image, Vec2::new(x as f32, y as f32), radius, colour);
        }
        if x == x1 && y == y1 {
            break;
        }
        let e2 = 2 * err;
        if e2 >= dy {
            err += dy;
            x += sx;
        }
        if e2 <= dx {
            err += dx;
            y += sy;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_covers_both_ends_and_stays_in_the_image() {
        let mut image = RgbaImage::from_pixel(20, 10, BACKGROUND);
        draw_line(
            &mut image,
            Vec2::new(1.0, 1.0),
            Vec2::new(18.0, 8.0),
            0,
            CENTRE,
        );
        assert_eq!(*image.get_pixel(1, 1), CENTRE);
        assert_eq!(*image.get_pixel(18, 8), CENTRE);
        let drawn = image.pixels().filter(|p| **p == CENTRE).count();
        assert_eq!(drawn, 18, "one pixel per column of an x-major line");
        // Far outside: clipped, no panic.
        draw_line(
            &mut image,
            Vec2::new(-1.0e9, 5.0),
            Vec2::new(1.0e9, 5.0),
            1,
            CENTRE,
        );
    }

    #[test]
    fn sides_are_coloured_by_the_naming_conventions() {
        let colours = |names: &[&str]| {
            let skeleton = Skeleton {
                joints: names
                    .iter()
                    .enumerate()
                    .map(|(i, name)| kdcap_mocap::Joint {
                        name: (*name).into(),
                        parent: i.checked_sub(1).map(|_| 0),
                        offset: Vec3::Y,
                        channels: vec![],
                        end_site: None,
                    })
                    .collect(),
            };
            joint_sides(&skeleton)
                .into_iter()
                .map(side_colour)
                .collect::<Vec<_>>()
        };
        assert_eq!(
            colours(&[
                "mixamorig:Hips",
                "mixamorig:LeftForeArm",
                "mixamorig:RightUpLeg",
                "lhumerus",
                "LHipJoint",
                "thigh.R",
                "Head",
            ]),
            [CENTRE, LEFT, RIGHT, LEFT, LEFT, RIGHT, CENTRE]
        );
    }
}
