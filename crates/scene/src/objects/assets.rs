//! The glTF meshes of the project's `assets/` folder, compiled into the binary, and their
//! triangles for colliders.

use glam::{Mat4, Vec3};

use super::AssetError;

/// The names a mesh shape's `asset` may take.
pub const ASSET_NAMES: [&str; 1] = ["stapler"];

/// The glTF text of the asset called `name` (`assets/<name>.gltf`, buffers embedded).
pub fn asset_gltf(name: &str) -> Option<&'static [u8]> {
    match name {
        "stapler" => Some(include_bytes!("../../../../assets/stapler.gltf")),
        _ => None,
    }
}

/// Triangles of a mesh: vertices (metres, in the asset's scene frame with node transforms
/// applied) and counter-clockwise index triples.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MeshTriangles {
    /// Vertex positions, metres.
    pub vertices: Vec<Vec3>,
    /// Triangles as indices into `vertices`.
    pub indices: Vec<[u32; 3]>,
}

/// The triangles of asset `asset` (of its node `node` and that node's children, or of the
/// whole default scene), every coordinate times `scale`.
pub fn mesh_triangles(
    asset: &str,
    node: Option<&str>,
    scale: f32,
) -> Result<MeshTriangles, AssetError> {
    let bytes = asset_gltf(asset).ok_or_else(|| AssetError::Unknown(asset.to_owned()))?;
    let unreadable = |e: gltf::Error| AssetError::Unreadable {
        asset: asset.to_owned(),
        reason: e.to_string(),
    };
    let gltf::Gltf { document, blob } = gltf::Gltf::from_slice(bytes).map_err(unreadable)?;
    let buffers = gltf::import_buffers(&document, None, blob).map_err(unreadable)?;
    let scene = document
        .default_scene()
        .or_else(|| document.scenes().next())
        .ok_or_else(|| AssetError::NoScene(asset.to_owned()))?;
    let mut out = MeshTriangles::default();
    let mut found = node.is_none();
    for root in scene.nodes() {
        collect(
            &root,
            Mat4::IDENTITY,
            node.is_none(),
            node,
            &buffers,
            &mut out,
            &mut found,
        )?;
    }
    if !found {
        return Err(AssetError::NoNode {
            asset: asset.to_owned(),
            node: node.unwrap_or_default().to_owned(),
        });
    }
    if out.indices.is_empty() {
        return Err(AssetError::NoTriangles(asset.to_owned()));
    }
    for v in &mut out.vertices {
        *v *= scale;
    }
    Ok(out)
}

/// Walks `node` and its children with the parent transform `parent`; takes the triangles of
/// the nodes at or below the wanted one (`inside`).
fn collect(
    node: &gltf::Node<'_>,
    parent: Mat4,
    inside: bool,
    wanted: Option<&str>,
    buffers: &[gltf::buffer::Data],
    out: &mut MeshTriangles,
    found: &mut bool,
) -> Result<(), AssetError> {
    let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
    let here = wanted.is_some_and(|w| node.name() == Some(w));
    *found |= here;
    let inside = inside || here;
    if inside && let Some(mesh) = node.mesh() {
        for primitive in mesh.primitives() {
            if primitive.mode() != gltf::mesh::Mode::Triangles {
                continue;
            }
            let reader = primitive.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
            let base = out.vertices.len() as u32;
            let positions = reader.read_positions().ok_or(AssetError::NoPositions)?;
            let before = out.vertices.len();
            out.vertices
                .extend(positions.map(|p| world.transform_point3(Vec3::from(p))));
            let count = (out.vertices.len() - before) as u32;
            let indices: Vec<u32> = match reader.read_indices() {
                Some(i) => i.into_u32().collect(),
                None => (0..count).collect(),
            };
            for t in indices.chunks_exact(3) {
                if t.iter().any(|&i| i >= count) {
                    return Err(AssetError::IndexPastVertices);
                }
                out.indices.push([base + t[0], base + t[1], base + t[2]]);
            }
        }
    }
    for child in node.children() {
        collect(&child, world, inside, wanted, buffers, out, found)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stapler_parts_load_with_node_transforms_and_scale() {
        let whole = mesh_triangles("stapler", None, 1.0).unwrap();
        let arm = mesh_triangles("stapler", Some("arm"), 1.0).unwrap();
        let base = mesh_triangles("stapler", Some("base"), 2.0).unwrap();
        assert_eq!(whole.indices.len(), arm.indices.len() + base.indices.len());
        // The arm sits above the base (its node is 4.5 cm up), the base doubled in size.
        let top = |m: &MeshTriangles| m.vertices.iter().map(|v| v.y).fold(f32::MIN, f32::max);
        assert!(top(&arm) > 0.04, "{}", top(&arm));
        let base1 = mesh_triangles("stapler", Some("base"), 1.0).unwrap();
        assert!((top(&base) - 2.0 * top(&base1)).abs() < 1e-6);
    }

    #[test]
    fn unknown_assets_and_nodes_are_refused() {
        assert!(
            mesh_triangles("teapot", None, 1.0)
                .unwrap_err()
                .to_string()
                .contains("no asset")
        );
        assert!(
            mesh_triangles("stapler", Some("lid"), 1.0)
                .unwrap_err()
                .to_string()
                .contains("no node `lid`")
        );
    }
}
