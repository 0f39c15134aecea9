//! A user's own skinned glTF on a character: a blocky humanoid with Mixamo joint names
//! (`mixamorig:Hips` …), written here in code, named as a character's `mesh` in a scene; its
//! joints follow the simulated segments of the same names (a hand's boxes stay at the
//! character's hand), its extra joints (finger and toe ends) ride on their parents, and it
//! renders. Set `KDCAP_USER_MESH_DIR` to keep the glTF and the scene there (for screenshots).

#![expect(clippy::unwrap_used, reason = "tests panic on broken fixtures")]

use std::path::{Path, PathBuf};

use glam::Vec3;
use kdcap::sim::{SkinSet, Snapshot, fill_world_view};
use kdcap_render::{SkinnedMesh, SkinnedVertex};
use kdcap_scene::{RunOptions, Scene, World};

#[path = "../../render/tests/support/skinned_gltf.rs"]
mod skinned_gltf;

use skinned_gltf::{JointSpec, joint_positions, write_skinned_gltf};

/// (name, parent, offset from the parent, half-width of the box to the first child).
const JOINTS: [(&str, Option<usize>, [f32; 3], f32); 33] = [
    ("mixamorig:Hips", None, [0.0, 0.95, 0.0], 0.12),
    ("mixamorig:Spine", Some(0), [0.0, 0.10, 0.0], 0.12),
    ("mixamorig:Spine1", Some(1), [0.0, 0.12, 0.0], 0.13),
    ("mixamorig:Spine2", Some(2), [0.0, 0.12, 0.0], 0.14),
    ("mixamorig:Neck", Some(3), [0.0, 0.16, 0.0], 0.05),
    ("mixamorig:Head", Some(4), [0.0, 0.08, 0.0], 0.10),
    ("mixamorig:HeadTop_End", Some(5), [0.0, 0.20, 0.0], 0.0),
    ("mixamorig:LeftShoulder", Some(3), [0.05, 0.12, 0.0], 0.05),
    ("mixamorig:LeftArm", Some(7), [0.12, 0.0, 0.0], 0.045),
    ("mixamorig:LeftForeArm", Some(8), [0.28, 0.0, 0.0], 0.04),
    ("mixamorig:LeftHand", Some(9), [0.25, 0.0, 0.0], 0.035),
    (
        "mixamorig:LeftHandMiddle1",
        Some(10),
        [0.09, 0.0, 0.0],
        0.02,
    ),
    ("mixamorig:LeftHandMiddle4", Some(11), [0.06, 0.0, 0.0], 0.0),
    ("mixamorig:RightShoulder", Some(3), [-0.05, 0.12, 0.0], 0.05),
    ("mixamorig:RightArm", Some(13), [-0.12, 0.0, 0.0], 0.045),
    ("mixamorig:RightForeArm", Some(14), [-0.28, 0.0, 0.0], 0.04),
    ("mixamorig:RightHand", Some(15), [-0.25, 0.0, 0.0], 0.035),
    (
        "mixamorig:RightHandMiddle1",
        Some(16),
        [-0.09, 0.0, 0.0],
        0.02,
    ),
    (
        "mixamorig:RightHandMiddle4",
        Some(17),
        [-0.06, 0.0, 0.0],
        0.0,
    ),
    ("mixamorig:LeftUpLeg", Some(0), [0.09, -0.05, 0.0], 0.07),
    ("mixamorig:LeftLeg", Some(19), [0.0, -0.42, 0.0], 0.055),
    ("mixamorig:LeftFoot", Some(20), [0.0, -0.40, 0.0], 0.045),
    ("mixamorig:LeftToeBase", Some(21), [0.0, -0.06, 0.13], 0.04),
    ("mixamorig:LeftToe_End", Some(22), [0.0, 0.0, 0.06], 0.0),
    ("mixamorig:RightUpLeg", Some(0), [-0.09, -0.05, 0.0], 0.07),
    ("mixamorig:RightLeg", Some(24), [0.0, -0.42, 0.0], 0.055),
    ("mixamorig:RightFoot", Some(25), [0.0, -0.40, 0.0], 0.045),
    ("mixamorig:RightToeBase", Some(26), [0.0, -0.06, 0.13], 0.04),
    ("mixamorig:RightToe_End", Some(27), [0.0, 0.0, 0.06], 0.0),
    // Helper joints a rig often has: no segment of their own.
    ("mixamorig:LeftEye", Some(5), [0.03, 0.08, 0.08], 0.0),
    ("mixamorig:RightEye", Some(5), [-0.03, 0.08, 0.08], 0.0),
    ("mixamorig:LeftHandThumb1", Some(10), [0.03, 0.0, 0.03], 0.0),
    (
        "mixamorig:RightHandThumb1",
        Some(16),
        [-0.03, 0.0, 0.03],
        0.0,
    ),
];

fn joint_specs() -> Vec<JointSpec<'static>> {
    JOINTS
        .iter()
        .map(|&(name, parent, offset, _)| JointSpec {
            name,
            parent,
            translation: Vec3::from(offset),
        })
        .collect()
}

/// A box from `a` to `b` of half-width `w`, every vertex bound to `joint`.
fn push_box(
    a: Vec3,
    b: Vec3,
    w: f32,
    joint: u16,
    out: &mut Vec<SkinnedVertex>,
    idx: &mut Vec<u32>,
) {
    let axis = (b - a) * 0.5;
    let along = axis.normalize();
    let u = along.any_orthonormal_vector() * w;
    let v = along.cross(u.normalize()) * w;
    let c = (a + b) * 0.5;
    for (n, t1, t2) in [
        (u, v, axis),
        (-u, axis, v),
        (v, axis, u),
        (-v, u, axis),
        (axis, u, v),
        (-axis, v, u),
    ] {
        let base = out.len() as u32;
        for (s1, s2) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            out.push(SkinnedVertex {
                position: c + n + t1 * s1 + t2 * s2,
                normal: n.normalize(),
                uv: [0.0; 2],
                joints: [joint, 0, 0, 0],
                weights: [1.0, 0.0, 0.0, 0.0],
            });
        }
        idx.extend([base, base + 1, base + 2, base, base + 2, base + 3]);
    }
}

/// The humanoid's mesh: a box along each bone, bound to the bone's parent joint.
fn humanoid_mesh() -> SkinnedMesh {
    let joints = joint_specs();
    let at = joint_positions(&joints);
    let (mut vertices, mut indices) = (Vec::new(), Vec::new());
    for (j, &(_, _, _, w)) in JOINTS.iter().enumerate() {
        if w <= 0.0 {
            continue;
        }
        let child = JOINTS.iter().position(|c| c.1 == Some(j)).unwrap();
        let end = if j == 0 {
            at[0] + Vec3::Y * 0.1
        } else {
            at[child]
        };
        push_box(at[j], end, w, j as u16, &mut vertices, &mut indices);
    }
    SkinnedMesh::new(vertices, indices, JOINTS.len())
        .unwrap()
        .with_base_color([0.35, 0.2, 0.6, 1.0], None)
}

/// Writes the humanoid and a copy of the default scene naming it; returns the scene's path.
fn write_fixture(dir: &Path) -> PathBuf {
    write_skinned_gltf(&dir.join("humanoid.gltf"), &humanoid_mesh(), &joint_specs()).unwrap();
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let default = std::fs::read_to_string(workspace.join("scenes/default.ron")).unwrap();
    let scene = default.replace(
        "            scale: 1.0,\n",
        "            scale: 1.0,\n            mesh: \"humanoid.gltf\",\n",
    );
    assert_ne!(
        scene, default,
        "the default scene's character has a `scale: 1.0,` line"
    );
    let path = dir.join("user_mesh.ron");
    std::fs::write(&path, scene).unwrap();
    path
}

#[test]
fn a_mixamo_named_gltf_follows_the_characters_segments() {
    let temp = tempfile::tempdir().unwrap();
    let dir = std::env::var_os("KDCAP_USER_MESH_DIR")
        .map_or_else(|| temp.path().to_owned(), PathBuf::from);
    let scene = Scene::load(&write_fixture(&dir)).unwrap();
    let mut world = World::from_scene(&scene, &RunOptions::default()).unwrap();
    for _ in 0..480 {
        world.step();
    }
    let skins = SkinSet::for_world(&world);
    let mut snap = Snapshot::default();
    fill_world_view(&world, &mut snap);
    skins.fill(&mut snap);
    let character = &snap.characters[0];
    let skin = character.skin.as_ref().unwrap();
    assert!(skin.source.ends_with("humanoid.gltf"), "{}", skin.source);
    assert_eq!(skin.mesh.joint_count(), JOINTS.len());
    let mut matrices = Vec::new();
    skin.joint_matrices(&character.bodies, &mut matrices);
    assert_eq!(matrices.len(), JOINTS.len());
    assert!(matrices.iter().all(glam::Mat4::is_finite));
    // Each box, posed, lies on the body of the same name: its centre within 10 cm of that
    // body's bone (the mesh keeps its own proportions, so it does not match the character's
    // bones exactly) and nearer to it than to the other side's.
    let body = |name: &str| character.bodies.iter().find(|b| b.name == name).unwrap();
    let distance_to_bone = |p: Vec3, bone: [Vec3; 2]| {
        let d = bone[1] - bone[0];
        let t = ((p - bone[0]).dot(d) / d.length_squared()).clamp(0.0, 1.0);
        (bone[0] + d * t - p).length()
    };
    for (joint, segment, other) in [
        ("mixamorig:LeftForeArm", "left_forearm", "right_forearm"),
        ("mixamorig:RightForeArm", "right_forearm", "left_forearm"),
        ("mixamorig:LeftLeg", "left_shin", "right_shin"),
        ("mixamorig:Head", "head", "chest"),
        ("mixamorig:RightUpLeg", "right_thigh", "left_thigh"),
    ] {
        let j = JOINTS.iter().position(|p| p.0 == joint).unwrap() as u16;
        let vertices: Vec<Vec3> = skin
            .mesh
            .vertices()
            .iter()
            .filter(|v| v.joints[0] == j)
            .map(|v| matrices[usize::from(j)].transform_point3(v.position))
            .collect();
        let centre = vertices.iter().copied().sum::<Vec3>() / vertices.len() as f32;
        let gap = distance_to_bone(centre, body(segment).bone);
        let other_gap = distance_to_bone(centre, body(other).bone);
        assert!(
            gap < 0.1 && gap < other_gap,
            "{joint}: its box is {gap:.3} m from {segment}'s bone, {other_gap:.3} m from {other}'s"
        );
    }
    // The eyes have no segment: they ride on the head.
    let eye = JOINTS
        .iter()
        .position(|p| p.0 == "mixamorig:LeftEye")
        .unwrap();
    let head = JOINTS.iter().position(|p| p.0 == "mixamorig:Head").unwrap();
    assert!(matrices[eye].abs_diff_eq(matrices[head], 1e-4));
}

#[test]
fn a_mesh_that_does_not_load_leaves_the_mannequin() {
    let dir = tempfile::tempdir().unwrap();
    let path = write_fixture(dir.path());
    std::fs::remove_file(dir.path().join("humanoid.bin")).unwrap();
    let scene = Scene::load(&path).unwrap();
    let world = World::from_scene(&scene, &RunOptions::default()).unwrap();
    let mut snap = Snapshot::default();
    fill_world_view(&world, &mut snap);
    SkinSet::for_world(&world).fill(&mut snap);
    assert_eq!(
        snap.characters[0].skin.as_ref().unwrap().source,
        "mannequin"
    );
}
