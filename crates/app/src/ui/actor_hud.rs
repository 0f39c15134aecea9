//! The actor projection's heads-up display, painted over its 3D view: the REC tally, a
//! "kinematic forces off" warning, and per character the balance indicator the actor reads
//! while performing — the support polygon and the centre of mass seen from above, large,
//! turned to match the view, green while the COM is over the support and red when it is not.

use egui::{Align2, Color32, FontId, Painter, Pos2, Rect, Stroke, Vec2, pos2, vec2};
use glam::Vec3;
use kdcap_render::Camera;

use super::toolbar::{TALLY_RED, elapsed_text, recording};
use crate::sim::{CharacterView, Snapshot};

/// Side of one balance indicator, points.
const INDICATOR_PT: f32 = 170.0;
/// Ground distance across an indicator, metres.
const INDICATOR_SPAN_M: f32 = 0.8;

const INSIDE: Color32 = Color32::from_rgb(40, 200, 70);
const OUTSIDE: Color32 = Color32::from_rgb(230, 40, 40);
const WARNING: Color32 = Color32::from_rgb(250, 170, 20);

/// Paints the HUD for `snap`, seen through `camera`, over `rect`.
pub fn paint(painter: &Painter, rect: Rect, snap: &Snapshot, camera: &Camera) {
    if let Some((name, elapsed)) = recording(snap) {
        let text = format!("REC  {name}  {}", elapsed_text(elapsed));
        let at = banner(
            painter,
            rect.left_top() + vec2(16.0, 16.0),
            Align2::LEFT_TOP,
            &text,
            TALLY_RED,
        );
        painter.circle_filled(at.left_center() - vec2(16.0, 0.0), 9.0, Color32::WHITE);
    }
    let off: Vec<&str> = snap
        .characters
        .iter()
        .filter(|c| !c.kinematic_on)
        .map(|c| c.name.as_str())
        .collect();
    if !off.is_empty() {
        let text = if snap.characters.len() > 1 {
            format!("KINEMATIC FORCES OFF: {}", off.join(", "))
        } else {
            "KINEMATIC FORCES OFF".to_owned()
        };
        banner(
            painter,
            pos2(rect.center().x, rect.top() + 16.0),
            Align2::CENTER_TOP,
            &text,
            WARNING,
        );
    }
    // Ground axes as the camera sees them: right, and forward (up on the indicator).
    let forward = (camera.target - camera.eye) * Vec3::new(1.0, 0.0, 1.0);
    let forward = forward.try_normalize().unwrap_or(Vec3::NEG_Z);
    let right = forward.cross(Vec3::Y);
    for (i, c) in snap.characters.iter().enumerate() {
        let min = pos2(
            rect.right() - (INDICATOR_PT + 16.0) * (i + 1) as f32,
            rect.bottom() - INDICATOR_PT - 16.0,
        );
        indicator(
            painter,
            Rect::from_min_size(min, Vec2::splat(INDICATOR_PT)),
            c,
            right,
            forward,
        );
    }
}

/// A filled label; a left-aligned one leaves room for a lamp before its text. Returns the
/// text's rectangle.
fn banner(painter: &Painter, at: Pos2, align: Align2, text: &str, fill: Color32) -> Rect {
    let galley =
        painter.layout_no_wrap(text.to_owned(), FontId::proportional(28.0), Color32::WHITE);
    let lamp = if align == Align2::LEFT_TOP { 32.0 } else { 0.0 };
    let shift = if align == Align2::LEFT_TOP {
        lamp + 12.0
    } else {
        0.0
    };
    let text_rect = align.anchor_size(at + vec2(shift, 6.0), galley.size());
    let back = Rect::from_min_max(
        text_rect.min - vec2(lamp + 12.0, 6.0),
        text_rect.max + vec2(12.0, 6.0),
    );
    painter.rect_filled(back, 6.0, fill);
    painter.galley(text_rect.min, galley, Color32::WHITE);
    text_rect
}

/// One character's balance indicator in `rect`: its support polygon and COM projection.
fn indicator(painter: &Painter, rect: Rect, c: &CharacterView, right: Vec3, forward: Vec3) {
    painter.rect_filled(rect, 8.0, Color32::from_black_alpha(150));
    let color = if c.com_inside { INSIDE } else { OUTSIDE };
    let title = match c.balance_margin_m {
        Some(m) => format!("{}  {:+.0} mm", c.name, m * 1e3),
        None => format!("{}  no support", c.name),
    };
    painter.text(
        rect.left_top() + vec2(8.0, 6.0),
        Align2::LEFT_TOP,
        title,
        FontId::proportional(18.0),
        Color32::WHITE,
    );
    let Some(com) = c.com else {
        return;
    };
    // Centred on the COM: the actor sees where the support lies relative to it.
    let scale = rect.width() / INDICATOR_SPAN_M;
    let centre = rect.center() + vec2(0.0, 10.0);
    let to_screen = |p: Vec3| {
        let d = p - com;
        centre + vec2(d.dot(right), -d.dot(forward)) * scale
    };
    let points: Vec<Pos2> = c.support_polygon.iter().map(|&p| to_screen(p)).collect();
    let clip = painter.with_clip_rect(rect.shrink(2.0));
    match points.len() {
        0 => {}
        1 => {
            clip.circle_filled(points[0], 6.0, color);
        }
        2 => {
            clip.line_segment([points[0], points[1]], Stroke::new(5.0, color));
        }
        _ => {
            clip.add(egui::Shape::convex_polygon(
                points,
                color.gamma_multiply(0.45),
                Stroke::new(3.0, color),
            ));
        }
    }
    clip.circle(centre, 12.0, color, Stroke::new(3.0, Color32::WHITE));
}
