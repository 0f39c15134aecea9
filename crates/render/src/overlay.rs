//! Turns the draw list's overlays (lines, arrows, polygons, markers, grid) into GPU instances.

use glam::Vec3;

use crate::draw_list::{Arrow, Color, DepthMode, DrawList, Grid, Polygon};
use crate::gpu_data::{LineInstance, OverlayVertex, PointInstance};

/// Overlay geometry of one depth mode.
#[derive(Debug, Default)]
pub(crate) struct OverlayBatch {
    pub lines: Vec<LineInstance>,
    pub points: Vec<PointInstance>,
    pub triangles: Vec<OverlayVertex>,
}

impl OverlayBatch {
    fn clear(&mut self) {
        self.lines.clear();
        self.points.clear();
        self.triangles.clear();
    }

    fn push_line(&mut self, start: Vec3, end: Vec3, color: Color, width_px: f32) {
        if start.is_finite() && end.is_finite() && width_px.is_finite() {
            self.lines.push(LineInstance {
                start: start.to_array(),
                width_px,
                end: end.to_array(),
                _padding: 0.0,
                color: color.to_array(),
            });
        }
    }

    fn push_triangle(&mut self, corners: [Vec3; 3], color: Color) {
        if corners.iter().all(|c| c.is_finite()) {
            self.triangles.extend(corners.map(|c| OverlayVertex {
                position: c.to_array(),
                color: color.to_array(),
            }));
        }
    }

    fn push_arrow(&mut self, arrow: &Arrow) {
        let axis = arrow.end - arrow.start;
        let length = axis.length();
        let Some(dir) = axis.try_normalize() else {
            return;
        };
        let head = arrow.head_length_m.clamp(0.0, length * 0.5);
        let base = arrow.end - dir * head;
        self.push_line(arrow.start, base, arrow.color, arrow.width_px);
        if head <= 0.0 {
            return;
        }
        // A cone: darker cap, sides shaded by a fixed fake light so the head reads as 3D.
        let radius = head * 0.4;
        let u = dir.any_orthonormal_vector();
        let v = dir.cross(u);
        const SEGMENTS: u32 = 10;
        let ring = |i: u32| {
            let angle = i as f32 / SEGMENTS as f32 * std::f32::consts::TAU;
            base + (u * angle.cos() + v * angle.sin()) * radius
        };
        for i in 0..SEGMENTS {
            let (a, b) = (ring(i), ring(i + 1));
            let side_normal = ((a + b) * 0.5 - base).normalize_or_zero();
            let shade = 0.75 + 0.25 * side_normal.dot(Vec3::new(0.3, 0.9, 0.3).normalize());
            let side = Color {
                r: arrow.color.r * shade,
                g: arrow.color.g * shade,
                b: arrow.color.b * shade,
                ..arrow.color
            };
            self.push_triangle([a, b, arrow.end], side);
            let cap = Color {
                r: arrow.color.r * 0.5,
                g: arrow.color.g * 0.5,
                b: arrow.color.b * 0.5,
                ..arrow.color
            };
            self.push_triangle([b, a, base], cap);
        }
    }

    fn push_polygon(&mut self, polygon: &Polygon) {
        let points = &polygon.points;
        if let (Some(fill), Some(&first)) = (polygon.fill, points.first()) {
            for pair in points.windows(2).skip(1) {
                self.push_triangle([first, pair[0], pair[1]], fill);
            }
        }
        if let Some(outline) = polygon.outline
            && points.len() >= 2
        {
            for (i, &a) in points.iter().enumerate() {
                let b = points[(i + 1) % points.len()];
                self.push_line(a, b, outline, polygon.outline_width_px);
            }
        }
    }

    fn push_grid(&mut self, grid: &Grid) {
        if !(grid.spacing_m > 0.0 && grid.half_extent_m > 0.0) {
            return;
        }
        let half_count = (grid.half_extent_m / grid.spacing_m).floor() as i32;
        let extent = half_count as f32 * grid.spacing_m;
        for i in -half_count..=half_count {
            let major = grid.major_every > 0 && i.unsigned_abs() % grid.major_every == 0;
            let (color, width) = if major {
                (grid.major_color, 1.5)
            } else {
                (grid.color, 1.0)
            };
            let offset = i as f32 * grid.spacing_m;
            let c = grid.center;
            self.push_line(
                c + Vec3::new(offset, 0.0, -extent),
                c + Vec3::new(offset, 0.0, extent),
                color,
                width,
            );
            self.push_line(
                c + Vec3::new(-extent, 0.0, offset),
                c + Vec3::new(extent, 0.0, offset),
                color,
                width,
            );
        }
    }
}

/// Overlays split by depth mode: index 0 depth-tested, 1 always on top.
#[derive(Debug, Default)]
pub(crate) struct Overlays {
    pub by_depth: [OverlayBatch; 2],
}

impl Overlays {
    /// Refills the batches from `draw_list`, reusing their allocations.
    pub fn build(&mut self, draw_list: &DrawList) {
        for batch in &mut self.by_depth {
            batch.clear();
        }
        let slot = |depth: DepthMode| match depth {
            DepthMode::Tested => 0,
            DepthMode::OnTop => 1,
        };
        if let Some(grid) = &draw_list.grid {
            self.by_depth[0].push_grid(grid);
        }
        for polygon in &draw_list.polygons {
            self.by_depth[slot(polygon.depth)].push_polygon(polygon);
        }
        for line in &draw_list.lines {
            self.by_depth[slot(line.depth)].push_line(
                line.start,
                line.end,
                line.color,
                line.width_px,
            );
        }
        for arrow in &draw_list.arrows {
            self.by_depth[slot(arrow.depth)].push_arrow(arrow);
        }
        for marker in &draw_list.markers {
            if marker.position.is_finite() && marker.size_px.is_finite() {
                self.by_depth[slot(marker.depth)]
                    .points
                    .push(PointInstance {
                        center: marker.position.to_array(),
                        size_px: marker.size_px,
                        color: marker.color.to_array(),
                    });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlays_go_to_their_depth_mode() {
        let mut list = DrawList::default();
        list.push_marker(Vec3::Y, Color::WHITE, 10.0, DepthMode::OnTop);
        list.push_arrow(Vec3::ZERO, Vec3::X, Color::WHITE, 2.0, DepthMode::Tested);
        list.push_line(Vec3::ZERO, Vec3::Z, Color::WHITE, 2.0, DepthMode::OnTop);
        list.push_polygon(Polygon {
            points: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 0.0, 1.0), Vec3::Z],
            fill: Some(Color::WHITE),
            outline: Some(Color::BLACK),
            outline_width_px: 2.0,
            depth: DepthMode::Tested,
        });
        let mut overlays = Overlays::default();
        overlays.build(&list);
        let [tested, on_top] = &overlays.by_depth;
        assert_eq!(on_top.points.len(), 1);
        assert_eq!(on_top.lines.len(), 1);
        // Arrow shaft + 4 outline edges; head cone 2 × 10 triangles + 2 fill triangles.
        assert_eq!(tested.lines.len(), 5);
        assert_eq!(tested.triangles.len(), (20 + 2) * 3);
        // The shaft stops where the head starts.
        assert!(
            (tested.lines[4].end[0] - 0.85).abs() < 1e-6
                || (tested.lines[0].end[0] - 0.85).abs() < 1e-6
        );
    }

    #[test]
    fn degenerate_overlays_are_dropped() {
        let mut list = DrawList::default();
        list.push_arrow(Vec3::ONE, Vec3::ONE, Color::WHITE, 2.0, DepthMode::Tested);
        list.push_marker(Vec3::NAN, Color::WHITE, 10.0, DepthMode::OnTop);
        list.push_line(
            Vec3::ZERO,
            Vec3::INFINITY,
            Color::WHITE,
            2.0,
            DepthMode::Tested,
        );
        list.push_line(
            Vec3::ZERO,
            Vec3::X,
            Color::WHITE,
            f32::NAN,
            DepthMode::Tested,
        );
        let mut overlays = Overlays::default();
        overlays.build(&list);
        for batch in &overlays.by_depth {
            assert!(
                batch.lines.is_empty() && batch.points.is_empty() && batch.triangles.is_empty()
            );
        }
    }

    #[test]
    fn grid_has_two_lines_per_step() {
        let mut list = DrawList {
            grid: Some(Grid {
                half_extent_m: 1.0,
                spacing_m: 0.5,
                ..Grid::default()
            }),
            ..DrawList::default()
        };
        let mut overlays = Overlays::default();
        overlays.build(&list);
        assert_eq!(overlays.by_depth[0].lines.len(), 10);
        list.grid = Some(Grid {
            spacing_m: 0.0,
            ..Grid::default()
        });
        overlays.build(&list);
        assert!(overlays.by_depth[0].lines.is_empty());
    }
}
