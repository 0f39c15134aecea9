//! Built-in primitive meshes, generated once on the CPU.

use std::f32::consts::{PI, TAU};

use glam::Vec3;

use crate::gpu_data::MeshVertex;

/// An indexed triangle list, counter-clockwise when seen from outside.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct MeshData {
    pub vertices: Vec<MeshVertex>,
    pub indices: Vec<u32>,
}

/// A capsule of radius 1 along Y whose cap vertices carry `stretch` ±1, so the shader can set
/// the cylinder's half-height per instance.
pub(crate) fn capsule(segments: u32, rings_per_cap: u32) -> MeshData {
    lat_long(segments, rings_per_cap, true)
}

/// A sphere of radius 1.
pub(crate) fn sphere(segments: u32, rings_per_half: u32) -> MeshData {
    lat_long(segments, rings_per_half, false)
}

/// Latitude/longitude sphere from the north pole down. With `split_equator` the equator ring
/// is duplicated: the northern half gets stretch +1 and the southern half -1.
fn lat_long(segments: u32, rings_per_half: u32, split_equator: bool) -> MeshData {
    let mut rows: Vec<(f32, f32)> = Vec::new(); // (polar angle, stretch)
    for ring in 0..=rings_per_half {
        let theta = ring as f32 / rings_per_half as f32 * PI * 0.5;
        rows.push((theta, if split_equator { 1.0 } else { 0.0 }));
    }
    let first_south = u32::from(!split_equator);
    for ring in first_south..=rings_per_half {
        let theta = PI * 0.5 + ring as f32 / rings_per_half as f32 * PI * 0.5;
        rows.push((theta, if split_equator { -1.0 } else { 0.0 }));
    }
    let mut mesh = MeshData::default();
    let columns = segments + 1;
    for (row, &(theta, stretch)) in rows.iter().enumerate() {
        for segment in 0..columns {
            let phi = segment as f32 / segments as f32 * TAU;
            let normal = Vec3::new(
                theta.sin() * phi.cos(),
                theta.cos(),
                theta.sin() * phi.sin(),
            );
            mesh.vertices.push(MeshVertex {
                position: normal.to_array(),
                stretch,
                normal: normal.to_array(),
                uv: [
                    segment as f32 / segments as f32,
                    row as f32 / (rows.len() - 1) as f32,
                ],
            });
        }
    }
    for row in 0..rows.len() as u32 - 1 {
        for segment in 0..segments {
            let a = row * columns + segment;
            let b = a + columns;
            let c = b + 1;
            let d = a + 1;
            mesh.indices.extend_from_slice(&[a, d, c, a, c, b]);
        }
    }
    mesh
}

/// A cube from -1 to +1 with flat faces.
pub(crate) fn cube() -> MeshData {
    let mut mesh = MeshData::default();
    for normal in [
        Vec3::X,
        Vec3::NEG_X,
        Vec3::Y,
        Vec3::NEG_Y,
        Vec3::Z,
        Vec3::NEG_Z,
    ] {
        push_quad(&mut mesh, normal, normal);
    }
    mesh
}

/// A square from -1 to +1 in the XZ plane facing +Y.
pub(crate) fn plane() -> MeshData {
    let mut mesh = MeshData::default();
    push_quad(&mut mesh, Vec3::ZERO, Vec3::Y);
    mesh
}

/// Adds the unit square centred on `center` facing `normal`.
fn push_quad(mesh: &mut MeshData, center: Vec3, normal: Vec3) {
    // Tangents with u × v = normal keep the corners counter-clockwise about the normal.
    let u = normal.any_orthonormal_vector();
    let v = normal.cross(u);
    let base = mesh.vertices.len() as u32;
    for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
        mesh.vertices.push(MeshVertex {
            position: (center + u * su + v * sv).to_array(),
            stretch: 0.0,
            normal: normal.to_array(),
            uv: [(su + 1.0) * 0.5, (1.0 - sv) * 0.5],
        });
    }
    mesh.indices
        .extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every non-degenerate triangle must face the way its vertex normals point.
    fn assert_outward_ccw(mesh: &MeshData) {
        assert_eq!(mesh.indices.len() % 3, 0);
        let mut faces = 0;
        for tri in mesh.indices.chunks(3) {
            let [a, b, c] = [0, 1, 2].map(|k| &mesh.vertices[tri[k] as usize]);
            let pa = Vec3::from(a.position) + Vec3::Y * a.stretch;
            let pb = Vec3::from(b.position) + Vec3::Y * b.stretch;
            let pc = Vec3::from(c.position) + Vec3::Y * c.stretch;
            let face = (pb - pa).cross(pc - pa);
            if face.length() < 1e-7 {
                continue; // The pole rows make zero-area triangles.
            }
            let normal = Vec3::from(a.normal) + Vec3::from(b.normal) + Vec3::from(c.normal);
            assert!(face.dot(normal) > 0.0, "triangle {tri:?} faces inwards");
            faces += 1;
        }
        assert!(faces > 0);
        for v in &mesh.vertices {
            assert!((Vec3::from(v.normal).length() - 1.0).abs() < 1e-5);
        }
    }

    #[test]
    fn built_in_meshes_face_outwards() {
        for mesh in [capsule(16, 6), sphere(16, 6), cube(), plane()] {
            assert_outward_ccw(&mesh);
        }
    }

    #[test]
    fn capsule_caps_stretch_apart() {
        let mesh = capsule(8, 4);
        for v in &mesh.vertices {
            let expected = if v.normal[1] > 1e-6 {
                1.0
            } else if v.normal[1] < -1e-6 {
                -1.0
            } else {
                v.stretch // The two equator rings: one of each.
            };
            assert_eq!(v.stretch, expected);
        }
        let equator_up = mesh
            .vertices
            .iter()
            .filter(|v| v.normal[1].abs() < 1e-6 && v.stretch > 0.0);
        assert_eq!(equator_up.count(), 9);
    }

    #[test]
    fn cube_spans_minus_one_to_one() {
        let mesh = cube();
        assert_eq!(mesh.vertices.len(), 24);
        for v in &mesh.vertices {
            assert!(
                v.position.iter().all(|c| c.abs() == 1.0),
                "{:?}",
                v.position
            );
        }
    }
}
