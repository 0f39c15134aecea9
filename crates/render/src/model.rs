//! Static glTF models: meshes with their base colours (and base colour textures), loaded on the
//! CPU and uploaded with [`crate::Renderer::upload_model`].

use std::path::{Path, PathBuf};

use glam::{Mat3, Mat4, Vec3};
use image::RgbaImage;

use crate::error::RenderError;
use crate::gpu_data::MeshVertex;
use crate::mesh::MeshData;

/// Names a model uploaded to a [`crate::Renderer`]; use it in [`crate::Shape::Model`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ModelId(pub(crate) u32);

/// One mesh primitive of a model with its material, already in model space.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelPart {
    pub(crate) mesh: MeshData,
    pub(crate) base_color: [f32; 4],
    pub(crate) base_color_texture: Option<RgbaImage>,
}

impl ModelPart {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.mesh.indices.len() / 3
    }

    /// Linear RGBA base colour factor.
    pub fn base_color(&self) -> [f32; 4] {
        self.base_color
    }

    /// The base colour texture (sRGB-encoded), if the material has one.
    pub fn base_color_texture(&self) -> Option<&RgbaImage> {
        self.base_color_texture.as_ref()
    }

    /// Axis-aligned bounds of the part, (min, max), in model units.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.mesh.vertices.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), v| (lo.min(v.position.into()), hi.max(v.position.into())),
        )
    }
}

/// A static model: the triangle meshes of a glTF file's default scene with node transforms
/// applied. Animations, skins and morph targets are ignored (with a warning).
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// Where it was loaded from.
    pub path: PathBuf,
    /// Its parts, one per glTF mesh primitive.
    pub parts: Vec<ModelPart>,
}

impl Model {
    /// Loads the `.gltf` (with external or embedded buffers) or `.glb` file at `path`.
    pub fn load_gltf(path: impl AsRef<Path>) -> Result<Self, RenderError> {
        let path = path.as_ref();
        let (document, buffers, images) = import_gltf(path)?;
        let unsupported = |feature: String| RenderError::GltfUnsupported {
            path: path.to_owned(),
            feature,
        };
        if document.animations().len() > 0 || document.skins().len() > 0 {
            tracing::warn!(path = %path.display(), "glTF animations and skins are ignored: drawing the static pose (a skinned mesh loads with SkinnedModel::load_gltf)");
        }
        let scene = document
            .default_scene()
            .or_else(|| document.scenes().next())
            .ok_or_else(|| unsupported("a file without scenes".to_owned()))?;
        let mut parts = Vec::new();
        let mut stack: Vec<(gltf::Node<'_>, Mat4)> =
            scene.nodes().map(|node| (node, Mat4::IDENTITY)).collect();
        while let Some((node, parent)) = stack.pop() {
            let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
            if let Some(mesh) = node.mesh() {
                for primitive in mesh.primitives() {
                    parts.push(load_part(
                        &primitive,
                        world,
                        &buffers,
                        &images,
                        &unsupported,
                    )?);
                }
            }
            stack.extend(node.children().map(|child| (child, world)));
        }
        if parts.is_empty() {
            return Err(unsupported("a scene without triangle meshes".to_owned()));
        }
        Ok(Self {
            path: path.to_owned(),
            parts,
        })
    }
}

fn load_part(
    primitive: &gltf::Primitive<'_>,
    world: Mat4,
    buffers: &[gltf::buffer::Data],
    images: &[gltf::image::Data],
    unsupported: &impl Fn(String) -> RenderError,
) -> Result<ModelPart, RenderError> {
    if primitive.mode() != gltf::mesh::Mode::Triangles {
        return Err(unsupported(format!(
            "primitive mode {:?} (only triangle lists are drawn)",
            primitive.mode()
        )));
    }
    if primitive.morph_targets().len() > 0 {
        tracing::warn!("glTF morph targets are ignored");
    }
    let reader = primitive.reader(|buffer| buffers.get(buffer.index()).map(|data| &data.0[..]));
    let positions: Vec<Vec3> = reader
        .read_positions()
        .ok_or_else(|| unsupported("a primitive without POSITION".to_owned()))?
        .map(Vec3::from)
        .collect();
    let mut indices: Vec<u32> = match reader.read_indices() {
        Some(indices) => indices.into_u32().collect(),
        None => (0..positions.len() as u32).collect(),
    };
    if !indices.len().is_multiple_of(3) || indices.iter().any(|&i| i as usize >= positions.len()) {
        return Err(unsupported(
            "indices that do not form whole triangles".to_owned(),
        ));
    }
    let normals: Vec<Vec3> = match reader.read_normals() {
        Some(normals) => normals.map(Vec3::from).collect(),
        None => smooth_normals(&positions, &indices),
    };
    let uvs: Vec<[f32; 2]> = match reader.read_tex_coords(0) {
        Some(uvs) => uvs.into_f32().collect(),
        None => vec![[0.0, 0.0]; positions.len()],
    };
    let normal_matrix = Mat3::from_mat4(world).inverse().transpose();
    let vertices = positions
        .iter()
        .zip(&normals)
        .zip(&uvs)
        .map(|((&p, &n), &uv)| MeshVertex {
            position: world.transform_point3(p).to_array(),
            stretch: 0.0,
            normal: (normal_matrix * n).normalize_or(Vec3::Y).to_array(),
            uv,
        })
        .collect();
    if world.determinant() < 0.0 {
        // A mirroring node transform flips the winding; restore counter-clockwise.
        for tri in indices.chunks_mut(3) {
            tri.swap(1, 2);
        }
    }
    let pbr = primitive.material().pbr_metallic_roughness();
    let base_color_texture = match pbr.base_color_texture() {
        Some(info) => {
            let index = info.texture().source().index();
            let data = images
                .get(index)
                .ok_or_else(|| unsupported(format!("a missing image {index}")))?;
            Some(to_rgba(data).ok_or_else(|| {
                unsupported(format!(
                    "base colour texture pixel format {:?}",
                    data.format
                ))
            })?)
        }
        None => None,
    };
    Ok(ModelPart {
        mesh: MeshData { vertices, indices },
        base_color: pbr.base_color_factor(),
        base_color_texture,
    })
}

/// Area-weighted vertex normals for meshes that have none.
fn smooth_normals(positions: &[Vec3], indices: &[u32]) -> Vec<Vec3> {
    let mut normals = vec![Vec3::ZERO; positions.len()];
    for tri in indices.chunks_exact(3) {
        let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| i as usize);
        let face = (positions[b] - positions[a]).cross(positions[c] - positions[a]);
        for i in [a, b, c] {
            normals[i] += face;
        }
    }
    normals.iter().map(|n| n.normalize_or(Vec3::Y)).collect()
}

pub(crate) fn to_rgba(data: &gltf::image::Data) -> Option<RgbaImage> {
    use gltf::image::Format;
    let pixels: Vec<u8> = match data.format {
        Format::R8G8B8A8 => data.pixels.clone(),
        Format::R8G8B8 => data
            .pixels
            .chunks_exact(3)
            .flat_map(|p| [p[0], p[1], p[2], 255])
            .collect(),
        Format::R8 => data.pixels.iter().flat_map(|&l| [l, l, l, 255]).collect(),
        Format::R8G8 => data
            .pixels
            .chunks_exact(2)
            .flat_map(|p| [p[0], p[0], p[0], p[1]])
            .collect(),
        _ => return None,
    };
    RgbaImage::from_raw(data.width, data.height, pixels)
}

/// The document, buffers and images of the glTF or GLB file at `path`; the error names it.
pub(crate) fn import_gltf(
    path: &Path,
) -> Result<
    (
        gltf::Document,
        Vec<gltf::buffer::Data>,
        Vec<gltf::image::Data>,
    ),
    RenderError,
> {
    gltf::import(path).map_err(|source| RenderError::Gltf {
        path: path.to_owned(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smooth_normals_of_a_flat_quad_point_up() {
        let positions = [Vec3::ZERO, Vec3::Z, Vec3::new(1.0, 0.0, 1.0), Vec3::X];
        let normals = smooth_normals(&positions, &[0, 1, 2, 0, 2, 3]);
        for n in normals {
            assert!((n - Vec3::Y).length() < 1e-6, "{n}");
        }
    }
}
