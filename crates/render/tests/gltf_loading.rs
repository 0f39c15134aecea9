//! glTF loading on the CPU: our stapler asset, and errors that name the file and the feature.

use std::path::{Path, PathBuf};

use kdcap_render::{Model, RenderError};

fn stapler_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/stapler.gltf")
}

#[test]
fn stapler_loads_with_materials_texture_and_node_transforms() {
    let model = Model::load_gltf(stapler_path()).unwrap();
    assert_eq!(model.parts.len(), 3);
    for part in &model.parts {
        assert_eq!(part.triangle_count(), 12);
    }
    let textured: Vec<_> = model
        .parts
        .iter()
        .filter_map(|p| p.base_color_texture())
        .collect();
    assert_eq!(textured.len(), 1);
    assert_eq!(textured[0].dimensions(), (8, 8));
    let arm = model
        .parts
        .iter()
        .find(|p| p.base_color()[0] > 0.7 && p.base_color()[1] < 0.1)
        .expect("the red arm");
    let (lo, hi) = arm.bounds();
    // The arm node is raised to y = 0.045 and tilted 8° about +Z: its front end is higher.
    assert!(lo.y > 0.02 && hi.y < 0.08, "{lo} {hi}");
    assert!((hi.x - lo.x) < 0.16 && (hi.x - lo.x) > 0.14);
    // The hinge is the arm's child: translated (-0.068, -0.02) in the arm's tilted frame.
    let hinge = model
        .parts
        .iter()
        .find(|p| p.base_color()[2] > 0.55)
        .expect("the hinge");
    let (lo, hi) = hinge.bounds();
    let centre = (lo + hi) * 0.5;
    let tilt = 8_f32.to_radians();
    let expected_x = -0.068 * tilt.cos() + 0.02 * tilt.sin();
    assert!((centre.x - expected_x).abs() < 2e-3, "{centre}");
}

fn write(dir: &Path, name: &str, json: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, json).expect("write the test glTF");
    path
}

/// A one-triangle glTF with `mode` and `extensions_required` substituted in.
fn triangle_gltf(mode: u32, extensions_required: &str) -> String {
    // Three vec3 positions (36 bytes) as base64.
    let floats: [f32; 9] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    let bytes: Vec<u8> = floats.iter().flat_map(|f| f.to_le_bytes()).collect();
    let data = base64_encode(&bytes);
    format!(
        r#"{{"asset":{{"version":"2.0"}},"extensionsRequired":[{extensions_required}],"extensionsUsed":[{extensions_required}],
        "scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"mode":{mode}}}]}}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}}],
        "bufferViews":[{{"buffer":0,"byteLength":36}}],
        "buffers":[{{"byteLength":36,"uri":"data:application/octet-stream;base64,{data}"}}]}}"#
    )
}

fn base64_encode(bytes: &[u8]) -> String {
    const TABLE: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = u32::from(b[0]) << 16 | u32::from(b[1]) << 8 | u32::from(b[2]);
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(TABLE[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[test]
fn a_plain_triangle_without_normals_loads() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "triangle.gltf", &triangle_gltf(4, ""));
    let model = Model::load_gltf(&path).unwrap();
    assert_eq!(model.parts.len(), 1);
    assert_eq!(model.parts[0].triangle_count(), 1);
}

#[test]
fn points_are_unsupported_and_the_error_names_file_and_feature() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "points.gltf", &triangle_gltf(0, ""));
    let err = Model::load_gltf(&path).unwrap_err();
    let message = err.to_string();
    assert!(
        matches!(err, RenderError::GltfUnsupported { .. }),
        "{message}"
    );
    assert!(
        message.contains("points.gltf") && message.contains("Points"),
        "{message}"
    );
}

#[test]
fn required_compression_extension_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(
        dir.path(),
        "draco.gltf",
        &triangle_gltf(4, r#""KHR_draco_mesh_compression""#),
    );
    let message = Model::load_gltf(&path).unwrap_err().to_string();
    assert!(message.contains("draco.gltf"), "{message}");
    assert!(
        message.contains("KHR_draco_mesh_compression") || message.contains("extensionsRequired"),
        "{message}"
    );
}

#[test]
fn missing_and_malformed_files_name_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nowhere.gltf");
    let message = Model::load_gltf(&missing).unwrap_err().to_string();
    assert!(message.contains("nowhere.gltf"), "{message}");
    let broken = write(dir.path(), "broken.gltf", "{ not json");
    let err = Model::load_gltf(&broken).unwrap_err();
    assert!(
        matches!(err, RenderError::Gltf { .. }) && err.to_string().contains("broken.gltf"),
        "{err}"
    );
}
