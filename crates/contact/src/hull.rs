//! Planar geometry for the support polygon: convex hull (Andrew's monotone chain), area and
//! the signed distance from a point to a convex polygon's boundary.

use glam::Vec2;

/// Twice the signed area of the triangle `o, a, b` (positive: counter-clockwise).
fn cross(o: Vec2, a: Vec2, b: Vec2) -> f32 {
    (a - o).perp_dot(b - o)
}

/// The convex hull of `points` into `hull`, counter-clockwise, without collinear points and
/// without repeating the first point. `points` is sorted in place. Fewer than three distinct
/// points give those points (a segment, a point or nothing). Non-finite points are dropped.
pub fn convex_hull_into(points: &mut Vec<Vec2>, hull: &mut Vec<Vec2>) {
    hull.clear();
    points.retain(|p| p.is_finite());
    points.sort_unstable_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    points.dedup();
    if points.len() < 3 {
        hull.extend_from_slice(points);
        return;
    }
    // Lower chain, then upper chain; each pops points that do not turn left.
    for &p in points.iter() {
        while hull.len() >= 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    }
    let lower_len = hull.len() + 1;
    for &p in points.iter().rev().skip(1) {
        while hull.len() >= lower_len && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
        {
            hull.pop();
        }
        hull.push(p);
    }
    hull.pop();
}

/// The area of a simple polygon (shoelace formula), square units; 0 for fewer than 3 points.
pub fn polygon_area(polygon: &[Vec2]) -> f32 {
    if polygon.len() < 3 {
        return 0.0;
    }
    let mut twice = 0.0;
    for (i, a) in polygon.iter().enumerate() {
        let b = polygon[(i + 1) % polygon.len()];
        twice += a.perp_dot(b);
    }
    0.5 * twice.abs()
}

/// Distance from `p` to the segment `a`–`b`.
fn distance_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + ab * t)
}

/// Signed distance from `p` to the boundary of the convex polygon `hull` (counter-clockwise,
/// as [`convex_hull_into`] gives it): positive inside, negative outside. A degenerate hull (a
/// segment or a point) has no inside: the result is minus the distance to it. `None` for an
/// empty hull.
pub fn signed_distance_to_convex(p: Vec2, hull: &[Vec2]) -> Option<f32> {
    let n = hull.len();
    match n {
        0 => return None,
        1 => return Some(-p.distance(hull[0])),
        2 => return Some(-distance_to_segment(p, hull[0], hull[1])),
        _ => {}
    }
    let mut nearest = f32::INFINITY;
    let mut inside = true;
    for i in 0..n {
        let (a, b) = (hull[i], hull[(i + 1) % n]);
        nearest = nearest.min(distance_to_segment(p, a, b));
        if cross(a, b, p) < 0.0 {
            inside = false;
        }
    }
    Some(if inside { nearest } else { -nearest })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hull_of(points: &[Vec2]) -> Vec<Vec2> {
        let mut pts = points.to_vec();
        let mut hull = Vec::new();
        convex_hull_into(&mut pts, &mut hull);
        hull
    }

    #[test]
    fn hull_of_square_with_interior_and_collinear_points() {
        let pts = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(0.5, 0.0), // collinear on an edge
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
            Vec2::new(0.3, 0.6), // inside
            Vec2::new(1.0, 1.0), // duplicate
        ];
        let hull = hull_of(&pts);
        assert_eq!(
            hull,
            [
                Vec2::new(0.0, 0.0),
                Vec2::new(1.0, 0.0),
                Vec2::new(1.0, 1.0),
                Vec2::new(0.0, 1.0)
            ]
        );
        assert!((polygon_area(&hull) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn hull_is_counter_clockwise_and_contains_every_point() {
        // A deterministic scatter of points (a small LCG).
        let mut state = 12345_u32;
        let mut next = || {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (state >> 8) as f32 / (1 << 24) as f32
        };
        let pts: Vec<Vec2> = (0..200).map(|_| Vec2::new(next(), next())).collect();
        let hull = hull_of(&pts);
        assert!(hull.len() >= 3);
        for i in 0..hull.len() {
            let (a, b, c) = (
                hull[i],
                hull[(i + 1) % hull.len()],
                hull[(i + 2) % hull.len()],
            );
            assert!(cross(a, b, c) > 0.0, "not strictly convex CCW at {i}");
        }
        for p in &pts {
            let d = signed_distance_to_convex(*p, &hull).unwrap();
            assert!(d >= -1e-6, "{p} outside by {d}");
        }
    }

    #[test]
    fn degenerate_inputs() {
        assert!(hull_of(&[]).is_empty());
        assert_eq!(hull_of(&[Vec2::ONE, Vec2::ONE]), [Vec2::ONE]);
        let line = hull_of(&[Vec2::ZERO, Vec2::new(1.0, 1.0), Vec2::new(2.0, 2.0)]);
        assert_eq!(line, [Vec2::ZERO, Vec2::new(2.0, 2.0)]);
        assert_eq!(hull_of(&[Vec2::NAN, Vec2::ZERO]), [Vec2::ZERO]);
        assert_eq!(polygon_area(&line), 0.0);
    }

    #[test]
    fn signed_distance_inside_outside_and_degenerate() {
        let square = hull_of(&[
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 2.0),
            Vec2::new(0.0, 2.0),
        ]);
        let d = |x, y| signed_distance_to_convex(Vec2::new(x, y), &square).unwrap();
        assert!((d(1.0, 1.0) - 1.0).abs() < 1e-6);
        assert!((d(0.5, 1.0) - 0.5).abs() < 1e-6);
        assert!((d(3.0, 1.0) + 1.0).abs() < 1e-6);
        // Outside a corner: the distance to the corner.
        assert!((d(3.0, 3.0) + 2.0_f32.sqrt()).abs() < 1e-6);
        assert!(d(2.0, 1.0).abs() < 1e-6);
        let segment = [Vec2::ZERO, Vec2::new(1.0, 0.0)];
        let s = signed_distance_to_convex(Vec2::new(0.5, 0.25), &segment).unwrap();
        assert!((s + 0.25).abs() < 1e-6);
        let point = [Vec2::ZERO];
        let s = signed_distance_to_convex(Vec2::new(3.0, 4.0), &point).unwrap();
        assert!((s + 5.0).abs() < 1e-6);
        assert_eq!(signed_distance_to_convex(Vec2::ZERO, &[]), None);
    }
}
