//! Triangle meshes of the scene objects' shapes, in the body frame, for the glTF export.

use glam::Vec3;
use kdcap_scene::objects::{AssetError, ShapeSpec, mesh_triangles};

/// Segments around a sphere's or capsule's axis.
const AROUND: u32 = 24;
/// Rings from pole to pole (even, so a capsule splits at the equator).
const RINGS: u32 = 12;

/// A triangle mesh: positions (metres, body frame) and triangle indices.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ShapeMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Three indices per triangle, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
}

impl ShapeMesh {
    /// The mesh of `shape`; a mesh asset that can't be read gives its error.
    pub fn of(shape: &ShapeSpec) -> Result<Self, AssetError> {
        Ok(match shape {
            ShapeSpec::Box { half_extents_m } => cuboid(*half_extents_m),
            ShapeSpec::Sphere { radius_m } => rounded(*radius_m, 0.0),
            ShapeSpec::Capsule {
                half_height_m,
                radius_m,
            } => rounded(*radius_m, *half_height_m),
            ShapeSpec::Mesh {
                asset, node, scale, ..
            } => {
                let mesh = mesh_triangles(asset, node.as_deref(), *scale)?;
                Self {
                    positions: mesh.vertices,
                    indices: mesh.indices.into_iter().flatten().collect(),
                }
            }
        })
    }

    /// The smallest and largest coordinate on each axis.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.positions.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        )
    }
}

/// A box with these half extents: four corners per face.
fn cuboid(h: Vec3) -> ShapeMesh {
    let mut mesh = ShapeMesh::default();
    for axis in 0..3 {
        for sign in [1.0_f32, -1.0] {
            let n = Vec3::from_array(std::array::from_fn(|i| if i == axis { sign } else { 0.0 }));
            // Two directions in the face with u × v = n.
            let u = Vec3::from_array(std::array::from_fn(|i| {
                if i == (axis + 1) % 3 { 1.0 } else { 0.0 }
            }));
            let v = n.cross(u);
            let base = mesh.positions.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                mesh.positions.push((n + u * a + v * b) * h);
            }
            mesh.indices
                .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
        }
    }
    mesh
}

/// A sphere of `radius` whose halves are pushed `half_height` apart along Y (a capsule; a
/// sphere with 0).
fn rounded(radius: f32, half_height: f32) -> ShapeMesh {
    let mut mesh = ShapeMesh::default();
    for ring in 0..=RINGS {
        let polar = std::f32::consts::PI * ring as f32 / RINGS as f32;
        let (y, r) = (polar.cos() * radius, polar.sin() * radius);
        let shift = if 2 * ring <= RINGS {
            half_height
        } else {
            -half_height
        };
        for k in 0..=AROUND {
            let azimuth = std::f32::consts::TAU * k as f32 / AROUND as f32;
            mesh.positions
                .push(Vec3::new(r * azimuth.cos(), y + shift, -r * azimuth.sin()));
        }
    }
    let row = AROUND + 1;
    for ring in 0..RINGS {
        for k in 0..AROUND {
            let a = ring * row + k;
            let b = a + row;
            mesh.indices.extend([a, b, a + 1, a + 1, b, b + 1]);
        }
    }
    if half_height > 0.0 {
        // The cylinder between the two equators.
        let upper = (RINGS / 2) * row;
        let top: Vec<Vec3> = (0..row)
            .map(|k| mesh.positions[(upper + k) as usize])
            .collect();
        let base = mesh.positions.len() as u32;
        mesh.positions.extend(top.iter().copied());
        mesh.positions
            .extend(top.iter().map(|p| *p - Vec3::Y * 2.0 * half_height));
        for k in 0..AROUND {
            let (a, b) = (base + k, base + row + k);
            mesh.indices.extend([a, b, a + 1, a + 1, b, b + 1]);
        }
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primitive_meshes_fill_their_shapes() {
        let (lo, hi) = ShapeMesh::of(&ShapeSpec::Box {
            half_extents_m: Vec3::new(0.1, 0.2, 0.3),
        })
        .unwrap()
        .bounds();
        assert_eq!(
            (lo, hi),
            (Vec3::new(-0.1, -0.2, -0.3), Vec3::new(0.1, 0.2, 0.3))
        );
        let capsule = ShapeMesh::of(&ShapeSpec::Capsule {
            half_height_m: 0.5,
            radius_m: 0.1,
        })
        .unwrap();
        let (lo, hi) = capsule.bounds();
        assert!(
            (hi.y - 0.6).abs() < 1e-6 && (lo.y + 0.6).abs() < 1e-6,
            "{lo} {hi}"
        );
        assert!((hi.x - 0.1).abs() < 1e-6);
        assert!(capsule.indices.len().is_multiple_of(3));
        assert!(
            capsule
                .indices
                .iter()
                .all(|&i| (i as usize) < capsule.positions.len())
        );
        let sphere = ShapeMesh::of(&ShapeSpec::Sphere { radius_m: 0.2 }).unwrap();
        assert!(
            sphere
                .positions
                .iter()
                .all(|p| (p.length() - 0.2).abs() < 1e-5)
        );
    }
}
