//! Skinned glTF models: the first skinned mesh of a file with its skin's joints (names,
//! hierarchy, bind pose), for an app to pose by mapping the joints onto its own skeleton.

use std::path::{Path, PathBuf};

use glam::{Mat4, Vec3};

use crate::error::RenderError;
use crate::model::import_gltf;
use crate::skin::{SkinnedMesh, SkinnedVertex};

/// One joint of a glTF skin.
#[derive(Clone, Debug, PartialEq)]
pub struct SkinJoint {
    /// The joint node's name (empty when it has none).
    pub name: String,
    /// The nearest ancestor node that is a joint of the same skin (`None` for a root).
    pub parent: Option<usize>,
    /// The joint's transform in the bind pose, in the mesh's bind space: the inverse of its
    /// inverse bind matrix.
    pub bind_from_joint: Mat4,
}

/// A skinned mesh loaded from glTF: every triangle primitive of the first node that has both a
/// mesh and a skin, merged into one [`SkinnedMesh`] bound to that skin's joints.
#[derive(Clone, Debug, PartialEq)]
pub struct SkinnedModel {
    /// Where it was loaded from.
    pub path: PathBuf,
    /// The mesh, in bind space, its joint indices those of [`Self::joints`].
    pub mesh: SkinnedMesh,
    /// The skin's joints in the skin's order.
    pub joints: Vec<SkinJoint>,
}

impl SkinnedModel {
    /// Loads the `.gltf` or `.glb` file at `path`. Fails, saying why, when it has no skinned
    /// mesh or the skin's data are unusable (missing `JOINTS_0`/`WEIGHTS_0`, a singular inverse
    /// bind matrix, weights that are all zero).
    pub fn load_gltf(path: impl AsRef<Path>) -> Result<Self, RenderError> {
        let path = path.as_ref();
        let (document, buffers, images) = import_gltf(path)?;
        let unsupported = |feature: String| RenderError::GltfUnsupported {
            path: path.to_owned(),
            feature,
        };
        let node = document
            .nodes()
            .find(|n| n.mesh().is_some() && n.skin().is_some())
            .ok_or_else(|| unsupported("a file without a skinned mesh".to_owned()))?;
        let (Some(mesh), Some(skin)) = (node.mesh(), node.skin()) else {
            return Err(unsupported("a file without a skinned mesh".to_owned()));
        };
        let get = |buffer: gltf::Buffer<'_>| buffers.get(buffer.index()).map(|d| &d.0[..]);
        let joint_nodes: Vec<usize> = skin.joints().map(|j| j.index()).collect();
        let inverse_binds: Vec<Mat4> = match skin.reader(get).read_inverse_bind_matrices() {
            Some(m) => m.map(|c| Mat4::from_cols_array_2d(&c)).collect(),
            None => vec![Mat4::IDENTITY; joint_nodes.len()],
        };
        if inverse_binds.len() != joint_nodes.len() {
            return Err(unsupported(format!(
                "a skin with {} joints and {} inverse bind matrices",
                joint_nodes.len(),
                inverse_binds.len()
            )));
        }
        let mut parent_node = vec![None; document.nodes().len()];
        for n in document.nodes() {
            for child in n.children() {
                parent_node[child.index()] = Some(n.index());
            }
        }
        let joints = joint_nodes
            .iter()
            .zip(&inverse_binds)
            .map(|(&index, inverse_bind)| {
                let bind_from_joint = inverse_bind.inverse();
                if !bind_from_joint.is_finite() || inverse_bind.determinant().abs() < 1e-12 {
                    return Err(unsupported(format!(
                        "joint node {index}'s inverse bind matrix is singular"
                    )));
                }
                let mut up = parent_node[index];
                let parent = loop {
                    match up {
                        None => break None,
                        Some(p) => match joint_nodes.iter().position(|&j| j == p) {
                            Some(k) => break Some(k),
                            None => up = parent_node[p],
                        },
                    }
                };
                let name = document
                    .nodes()
                    .nth(index)
                    .and_then(|n| n.name().map(str::to_owned))
                    .unwrap_or_default();
                Ok(SkinJoint {
                    name,
                    parent,
                    bind_from_joint,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut vertices = Vec::new();
        let mut indices = Vec::new();
        let mut material = None;
        for primitive in mesh.primitives() {
            if primitive.mode() != gltf::mesh::Mode::Triangles {
                continue;
            }
            let base = vertices.len() as u32;
            read_primitive(&primitive, &buffers, &mut vertices, &unsupported)?;
            let reader = primitive.reader(get);
            let count = vertices.len() as u32 - base;
            match reader.read_indices() {
                Some(read) => indices.extend(read.into_u32().map(|i| base + i)),
                None => indices.extend(base..base + count),
            }
            material.get_or_insert_with(|| primitive.material());
        }
        let mut mesh = SkinnedMesh::new(vertices, indices, joints.len())
            .map_err(|e| unsupported(e.to_string()))?;
        if let Some(material) = material {
            let pbr = material.pbr_metallic_roughness();
            let texture = pbr
                .base_color_texture()
                .and_then(|info| images.get(info.texture().source().index()))
                .and_then(crate::model::to_rgba);
            mesh = mesh.with_base_color(pbr.base_color_factor(), texture);
        }
        Ok(Self {
            path: path.to_owned(),
            mesh,
            joints,
        })
    }
}

fn read_primitive(
    primitive: &gltf::Primitive<'_>,
    buffers: &[gltf::buffer::Data],
    out: &mut Vec<SkinnedVertex>,
    unsupported: &impl Fn(String) -> RenderError,
) -> Result<(), RenderError> {
    let reader = primitive.reader(|buffer| buffers.get(buffer.index()).map(|d| &d.0[..]));
    let positions: Vec<Vec3> = reader
        .read_positions()
        .ok_or_else(|| unsupported("a primitive without POSITION".to_owned()))?
        .map(Vec3::from)
        .collect();
    let joints: Vec<[u16; 4]> = reader
        .read_joints(0)
        .ok_or_else(|| unsupported("a skinned primitive without JOINTS_0".to_owned()))?
        .into_u16()
        .collect();
    let weights: Vec<[f32; 4]> = reader
        .read_weights(0)
        .ok_or_else(|| unsupported("a skinned primitive without WEIGHTS_0".to_owned()))?
        .into_f32()
        .collect();
    let normals: Vec<Vec3> = match reader.read_normals() {
        Some(n) => n.map(Vec3::from).collect(),
        None => vec![Vec3::Y; positions.len()],
    };
    let uvs: Vec<[f32; 2]> = match reader.read_tex_coords(0) {
        Some(uv) => uv.into_f32().collect(),
        None => vec![[0.0; 2]; positions.len()],
    };
    let n = positions.len();
    if [joints.len(), weights.len(), normals.len(), uvs.len()]
        .iter()
        .any(|&len| len != n)
    {
        return Err(unsupported(
            "a primitive whose attributes differ in length".to_owned(),
        ));
    }
    for i in 0..n {
        let w = weights[i];
        let sum: f32 = w.iter().sum();
        if !(sum > 0.0 && sum.is_finite()) {
            return Err(unsupported(format!("vertex {i} with weights {w:?}")));
        }
        out.push(SkinnedVertex {
            position: positions[i],
            normal: normals[i].normalize_or(Vec3::Y),
            uv: uvs[i],
            joints: joints[i],
            // Exporters write weights rounded to 8 or 16 bits: renormalise.
            weights: w.map(|x| x / sum),
        });
    }
    Ok(())
}
