//! Skinned meshes: vertices bound to up to four joints each, deformed on the GPU by the joint
//! matrices a [`crate::DrawList`] gives every frame (linear blend skinning).

use glam::Vec3;

use crate::error::RenderError;

/// One vertex of a [`SkinnedMesh`], in the mesh's bind space.
///
/// Keep in sync with `struct SkinnedVertexIn` in `shaders/skinned.wgsl` (`gpu_data` lays the
/// GPU copy out; this is its CPU source).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkinnedVertex {
    /// Position in bind space.
    pub position: Vec3,
    /// Unit normal in bind space.
    pub normal: Vec3,
    /// Texture coordinate.
    pub uv: [f32; 2],
    /// The four joints (indices into the mesh's joint list) that move this vertex.
    pub joints: [u16; 4],
    /// Each joint's weight, ≥ 0, summing to 1 (unused slots weigh 0).
    pub weights: [f32; 4],
}

/// A triangle mesh skinned to `joint_count` joints, checked on construction.
///
/// The renderer draws it with one skinning matrix per joint ([`crate::DrawList::push_skinned`]):
/// the world-from-bind transform of that joint (the joint's world transform times its inverse
/// bind matrix), so a vertex lands at `Σ wᵢ · Mᵢ · p`.
#[derive(Clone, Debug, PartialEq)]
pub struct SkinnedMesh {
    vertices: Vec<SkinnedVertex>,
    indices: Vec<u32>,
    joint_count: usize,
    base_color: [f32; 4],
    base_color_texture: Option<image::RgbaImage>,
}

impl SkinnedMesh {
    /// A mesh from `vertices`, triangle list `indices` and its `joint_count`. Fails when an
    /// index or joint is out of range, a value is not finite, or a vertex's weights do not sum
    /// to 1 (within 1e-3) — such a mesh would tear or vanish on screen.
    pub fn new(
        vertices: Vec<SkinnedVertex>,
        indices: Vec<u32>,
        joint_count: usize,
    ) -> Result<Self, RenderError> {
        let invalid = |reason: String| Err(RenderError::InvalidSkinnedMesh { reason });
        if indices.is_empty() || !indices.len().is_multiple_of(3) {
            return invalid(format!(
                "{} indices do not form whole triangles",
                indices.len()
            ));
        }
        if let Some(i) = indices.iter().find(|&&i| i as usize >= vertices.len()) {
            return invalid(format!(
                "index {i} is past the last of {} vertices",
                vertices.len()
            ));
        }
        if joint_count == 0 {
            return invalid("a skinned mesh needs at least one joint".to_owned());
        }
        for (n, v) in vertices.iter().enumerate() {
            let finite = v.position.is_finite()
                && v.normal.is_finite()
                && v.uv.iter().chain(&v.weights).all(|x| x.is_finite());
            if !finite {
                return invalid(format!("vertex {n} has a non-finite value"));
            }
            if let Some((j, _)) = v
                .joints
                .iter()
                .zip(&v.weights)
                .find(|&(&j, &w)| w > 0.0 && usize::from(j) >= joint_count)
            {
                return invalid(format!("vertex {n} is bound to joint {j} of {joint_count}"));
            }
            let sum: f32 = v.weights.iter().sum();
            if v.weights.iter().any(|&w| w < 0.0) || (sum - 1.0).abs() > 1e-3 {
                return invalid(format!(
                    "vertex {n}'s weights {:?} are not ≥ 0 summing to 1",
                    v.weights
                ));
            }
        }
        Ok(Self {
            vertices,
            indices,
            joint_count,
            base_color: [1.0; 4],
            base_color_texture: None,
        })
    }

    /// The same mesh with a linear RGBA base colour factor (multiplied by the draw's
    /// material colour) and optionally an sRGB base colour texture.
    #[must_use]
    pub fn with_base_color(
        mut self,
        base_color: [f32; 4],
        texture: Option<image::RgbaImage>,
    ) -> Self {
        self.base_color = base_color;
        self.base_color_texture = texture;
        self
    }

    /// Its vertices.
    pub fn vertices(&self) -> &[SkinnedVertex] {
        &self.vertices
    }

    /// Its triangle list.
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }

    /// How many joint matrices a draw of it takes.
    pub fn joint_count(&self) -> usize {
        self.joint_count
    }

    /// Linear RGBA base colour factor.
    pub fn base_color(&self) -> [f32; 4] {
        self.base_color
    }

    /// The base colour texture, if any.
    pub fn base_color_texture(&self) -> Option<&image::RgbaImage> {
        self.base_color_texture.as_ref()
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Axis-aligned bounds in bind space, (min, max).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.vertices.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), v| (lo.min(v.position), hi.max(v.position)),
        )
    }
}

/// Names a skinned mesh uploaded with [`crate::Renderer::upload_skinned_mesh`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SkinnedMeshId(pub(crate) u32);

#[cfg(test)]
mod tests {
    use super::*;

    fn vertex(joints: [u16; 4], weights: [f32; 4]) -> SkinnedVertex {
        SkinnedVertex {
            position: Vec3::ZERO,
            normal: Vec3::Y,
            uv: [0.0; 2],
            joints,
            weights,
        }
    }

    #[test]
    fn bad_meshes_say_why() {
        let ok = vertex([0, 1, 0, 0], [0.5, 0.5, 0.0, 0.0]);
        assert!(SkinnedMesh::new(vec![ok; 3], vec![0, 1, 2], 2).is_ok());
        let cases = [
            (vec![ok; 3], vec![0, 1], 2, "whole triangles"),
            (vec![ok; 3], vec![0, 1, 3], 2, "index 3"),
            (vec![ok; 3], vec![0, 1, 2], 1, "joint 1 of 1"),
            (
                vec![vertex([0; 4], [0.5, 0.0, 0.0, 0.0]); 3],
                vec![0, 1, 2],
                1,
                "summing to 1",
            ),
            (
                vec![vertex([0; 4], [f32::NAN, 0.0, 0.0, 0.0]); 3],
                vec![0, 1, 2],
                1,
                "non-finite",
            ),
        ];
        for (vertices, indices, joints, why) in cases {
            let err = SkinnedMesh::new(vertices, indices, joints).unwrap_err();
            assert!(err.to_string().contains(why), "{err}");
        }
    }
}
