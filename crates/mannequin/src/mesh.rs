//! The mannequin's surface: one closed surface of revolution around each segment's capsule.

use std::ops::Range;

use glam::{Mat4, Vec3};

use crate::segments::{MannequinError, Segment, validate};

/// Vertices around the axis on every ring.
const AROUND: u32 = 16;
/// Rings on each half sphere from its pole to the cylinder (the pole not counted).
const CAP_RINGS: u32 = 5;
/// The longest cylinder stretch between two rings, in radii: enough rings that a blended
/// joint region bends smoothly.
const RING_SPACING_RADII: f32 = 0.5;

/// A skinned triangle mesh in model space at the rest (bind) pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Mannequin {
    /// Vertex positions, metres.
    pub positions: Vec<Vec3>,
    /// Unit outward normals, one per vertex.
    pub normals: Vec<Vec3>,
    /// Up to four joint (segment) indices per vertex; unused slots hold joint 0 with weight 0.
    pub joints: Vec<[u16; 4]>,
    /// The weights of `joints`, summing to 1, largest first.
    pub weights: Vec<[f32; 4]>,
    /// Three vertex indices per triangle, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
    /// Per joint: the segment frame from model space at the rest pose (the inverse of
    /// [`Segment::rest_matrix`]).
    pub inverse_bind: Vec<Mat4>,
    /// The vertices made around each segment's capsule (each range one closed surface).
    pub parts: Vec<Range<usize>>,
}

impl Mannequin {
    /// The mannequin of `segments` (parents before children).
    pub fn build(segments: &[Segment]) -> Result<Self, MannequinError> {
        validate(segments)?;
        let mut mesh = Self {
            positions: Vec::new(),
            normals: Vec::new(),
            joints: Vec::new(),
            weights: Vec::new(),
            indices: Vec::new(),
            inverse_bind: segments.iter().map(|s| s.rest_matrix().inverse()).collect(),
            parts: Vec::with_capacity(segments.len()),
        };
        for segment in segments {
            let start = mesh.positions.len();
            mesh.add_capsule(segment);
            mesh.parts.push(start..mesh.positions.len());
        }
        let (joints, weights) = crate::weights::bind(segments, &mesh.positions, &mesh.parts);
        mesh.joints = joints;
        mesh.weights = weights;
        Ok(mesh)
    }

    /// A surface of revolution about the [`Segment::surface`] capsule's axis, from its lower
    /// pole to its upper one.
    fn add_capsule(&mut self, segment: &Segment) {
        let c = segment.surface();
        let to_model = segment.rest_rotation * c.rotation;
        let origin = segment.rest_translation + segment.rest_rotation * c.centre;
        let base = self.positions.len() as u32;
        let profile = profile(c.radius, c.half_height);
        let mut push = |local: Vec3, normal: Vec3| {
            self.positions.push(origin + to_model * local);
            self.normals.push((to_model * normal).normalize());
        };
        let last = profile.len() - 1;
        for (k, &(y, radius, ny, nr)) in profile.iter().enumerate() {
            if k == 0 || k == last {
                push(Vec3::new(0.0, y, 0.0), Vec3::new(0.0, ny, 0.0));
                continue;
            }
            for j in 0..AROUND {
                let phi = std::f32::consts::TAU * j as f32 / AROUND as f32;
                let (sin, cos) = phi.sin_cos();
                push(
                    Vec3::new(radius * cos, y, radius * sin),
                    Vec3::new(nr * cos, ny, nr * sin),
                );
            }
        }
        // Vertex numbers: the lower pole, `rings` rings of AROUND, the upper pole.
        let rings = (profile.len() - 2) as u32;
        let ring = |r: u32, j: u32| base + 1 + r * AROUND + j % AROUND;
        let top = base + 1 + rings * AROUND;
        for j in 0..AROUND {
            self.indices.extend([base, ring(0, j), ring(0, j + 1)]);
            for r in 0..rings - 1 {
                let (a, b) = (ring(r, j), ring(r, j + 1));
                let (c, d) = (ring(r + 1, j + 1), ring(r + 1, j));
                self.indices.extend([a, d, c, a, c, b]);
            }
            self.indices
                .extend([top, ring(rings - 1, j + 1), ring(rings - 1, j)]);
        }
    }
}

/// The capsule's outline from its lower pole to its upper one: `(y, radius, normal y,
/// normal radial)` per ring, the poles first and last.
fn profile(radius: f32, half_height: f32) -> Vec<(f32, f32, f32, f32)> {
    let quarter = std::f32::consts::FRAC_PI_2;
    let mut rings = vec![(-half_height - radius, 0.0, -1.0, 0.0)];
    for k in 1..=CAP_RINGS {
        let (sin, cos) = (quarter * k as f32 / CAP_RINGS as f32).sin_cos();
        rings.push((-half_height - radius * cos, radius * sin, -cos, sin));
    }
    if half_height > 0.0 {
        let stretches = ((2.0 * half_height) / (RING_SPACING_RADII * radius))
            .ceil()
            .max(1.0) as u32;
        for i in 1..=stretches {
            let y = -half_height + 2.0 * half_height * i as f32 / stretches as f32;
            rings.push((y, radius, 0.0, 1.0));
        }
    }
    for k in (1..CAP_RINGS).rev() {
        let (sin, cos) = (quarter * k as f32 / CAP_RINGS as f32).sin_cos();
        rings.push((half_height + radius * cos, radius * sin, cos, sin));
    }
    rings.push((half_height + radius, 0.0, 1.0, 0.0));
    rings
}
