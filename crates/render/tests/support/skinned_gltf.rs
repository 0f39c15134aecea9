//! Writes a skinned mesh as a glTF 2.0 file (JSON + one .bin), so tests make their skinned
//! models in code. Joints are nodes with translations only (the bind pose); the mesh's
//! node carries the skin.

use std::fmt::Write as _;
use std::path::Path;

use glam::{Mat4, Vec3};
use kdcap_render::SkinnedMesh;

/// A joint of the written skin.
pub struct JointSpec<'a> {
    /// Node name.
    pub name: &'a str,
    /// Index of the parent joint (earlier in the list), `None` for a root.
    pub parent: Option<usize>,
    /// Translation from the parent joint (or the scene origin), in the bind pose.
    pub translation: Vec3,
}

/// The joints' bind-pose positions in the mesh's space.
pub fn joint_positions(joints: &[JointSpec<'_>]) -> Vec<Vec3> {
    let mut out: Vec<Vec3> = Vec::with_capacity(joints.len());
    for j in joints {
        let base = j.parent.map_or(Vec3::ZERO, |p| out[p]);
        out.push(base + j.translation);
    }
    out
}

/// Writes `mesh` bound to `joints` to `path` (`NAME.gltf`, with `NAME.bin` beside it).
pub fn write_skinned_gltf(
    path: &Path,
    mesh: &SkinnedMesh,
    joints: &[JointSpec<'_>],
) -> std::io::Result<()> {
    let mut bin: Vec<u8> = Vec::new();
    let mut views = String::new();
    let mut accessors = String::new();
    let mut next = 0;
    let mut add = |bytes: &[u8], count: usize, kind: &str, component: u32, minmax: &str| {
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        let index = next;
        next += 1;
        if index > 0 {
            views.push(',');
            accessors.push(',');
        }
        let _ = write!(
            views,
            r#"{{"buffer":0,"byteOffset":{},"byteLength":{}}}"#,
            bin.len(),
            bytes.len()
        );
        let _ = write!(
            accessors,
            r#"{{"bufferView":{index},"componentType":{component},"count":{count},"type":"{kind}"{minmax}}}"#
        );
        bin.extend_from_slice(bytes);
        index
    };
    let v = mesh.vertices();
    let f32s = |values: Vec<f32>| {
        values
            .iter()
            .flat_map(|x| x.to_le_bytes())
            .collect::<Vec<u8>>()
    };
    let (lo, hi) = mesh.bounds();
    let position = add(
        &f32s(v.iter().flat_map(|v| v.position.to_array()).collect()),
        v.len(),
        "VEC3",
        5126,
        &format!(
            r#","min":[{},{},{}],"max":[{},{},{}]"#,
            lo.x, lo.y, lo.z, hi.x, hi.y, hi.z
        ),
    );
    let normal = add(
        &f32s(v.iter().flat_map(|v| v.normal.to_array()).collect()),
        v.len(),
        "VEC3",
        5126,
        "",
    );
    let joint_bytes: Vec<u8> = v
        .iter()
        .flat_map(|v| v.joints)
        .flat_map(u16::to_le_bytes)
        .collect();
    let joint_index = add(&joint_bytes, v.len(), "VEC4", 5123, "");
    let weight = add(
        &f32s(v.iter().flat_map(|v| v.weights).collect()),
        v.len(),
        "VEC4",
        5126,
        "",
    );
    let index_bytes: Vec<u8> = mesh
        .indices()
        .iter()
        .flat_map(|i| i.to_le_bytes())
        .collect();
    let indices = add(&index_bytes, mesh.indices().len(), "SCALAR", 5125, "");
    let positions = joint_positions(joints);
    let inverse_binds = add(
        &f32s(
            positions
                .iter()
                .flat_map(|p| Mat4::from_translation(-*p).to_cols_array())
                .collect(),
        ),
        joints.len(),
        "MAT4",
        5126,
        "",
    );
    // Node 0 is the mesh; joint k is node k + 1.
    let mut nodes = String::from(r#"{"name":"body","mesh":0,"skin":0}"#);
    for (k, j) in joints.iter().enumerate() {
        let children: Vec<String> = joints
            .iter()
            .enumerate()
            .filter(|(_, c)| c.parent == Some(k))
            .map(|(i, _)| (i + 1).to_string())
            .collect();
        let t = j.translation;
        let _ = write!(
            nodes,
            r#",{{"name":"{}","translation":[{},{},{}]{}}}"#,
            j.name,
            t.x,
            t.y,
            t.z,
            if children.is_empty() {
                String::new()
            } else {
                format!(r#","children":[{}]"#, children.join(","))
            }
        );
    }
    let roots: Vec<String> = std::iter::once("0".to_owned())
        .chain(
            joints
                .iter()
                .enumerate()
                .filter(|(_, j)| j.parent.is_none())
                .map(|(i, _)| (i + 1).to_string()),
        )
        .collect();
    let joint_nodes: Vec<String> = (1..=joints.len()).map(|i| i.to_string()).collect();
    let [r, g, b, a] = mesh.base_color();
    let bin_name = path.with_extension("bin");
    let bin_file = bin_name
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let json = format!(
        r#"{{"asset":{{"version":"2.0","generator":"kdcap tests"}},"scene":0,"scenes":[{{"nodes":[{roots}]}}],"nodes":[{nodes}],"meshes":[{{"primitives":[{{"attributes":{{"POSITION":{position},"NORMAL":{normal},"JOINTS_0":{joint_index},"WEIGHTS_0":{weight}}},"indices":{indices},"material":0}}]}}],"materials":[{{"pbrMetallicRoughness":{{"baseColorFactor":[{r},{g},{b},{a}],"metallicFactor":0}}}}],"skins":[{{"joints":[{joint_nodes}],"inverseBindMatrices":{inverse_binds}}}],"buffers":[{{"uri":"{bin_file}","byteLength":{}}}],"bufferViews":[{views}],"accessors":[{accessors}]}}"#,
        bin.len(),
        roots = roots.join(","),
        joint_nodes = joint_nodes.join(","),
    );
    std::fs::write(&bin_name, &bin)?;
    std::fs::write(path, json)
}
