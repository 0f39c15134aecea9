//! The characters of `take.gltf`: per character its input skeleton as a tree of nodes (joint
//! names and offsets in metres, at the rest pose), a skin over every joint, the mannequin
//! mesh bound to it, and the BVH's motion as animation channels (every joint's rotation, the
//! root's translation) at the BVH's frames.
//!
//! The mannequin ([`kdcap_mannequin`]) is made around the segments' capsules; each segment's
//! vertices follow its frame joint, whose world rotation is the segment body's (the BVH's
//! rule), so the skinned mesh moves with the simulated bodies. The inverse bind matrices are
//! those of the skeleton's rest pose, which is the layout the segments were built in.

use std::path::Path;

use glam::{Mat4, Vec3};
use kdcap_mannequin::{Mannequin, segments_of};
use kdcap_mocap::Pose;
use serde_json::json;

use super::{
    ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER, FLOAT, GltfCharacter, Parts, Stream, UNSIGNED_INT,
    UNSIGNED_SHORT,
};
use crate::TakeError;

/// The mannequin's colour (linear RGB): a neutral light grey.
const MANNEQUIN_RGB: [f32; 3] = [0.6, 0.6, 0.58];

/// One character's skeleton, skin, mesh and keys.
#[derive(Debug)]
pub(super) struct CharacterTrack {
    name: String,
    joints: Vec<(String, Option<usize>, Vec3)>,
    vertices: u64,
    indices: u64,
    bounds: (Vec3, Vec3),
    skin: Stream,
    times: Stream,
    root: Stream,
    rotations: Vec<Stream>,
    metres_per_unit: f32,
    /// BVH frames given so far (frame `k` is due at `k × frame time`).
    frames: u64,
    /// Keys queued and written (a frame whose time does not follow the last key's is
    /// skipped).
    keys: u64,
    keys_written: u64,
    last_time_s: f32,
}

impl CharacterTrack {
    /// The track of `character`; its skin and mesh are queued for
    /// `characters/<stem>.skin.bin`.
    pub(super) fn new(
        dir: &Path,
        gltf: &Path,
        character: &GltfCharacter<'_>,
    ) -> Result<Self, TakeError> {
        let spec = character.spec;
        let skeleton = &spec.skeleton;
        let m = spec.metres_per_unit;
        let mesh = Mannequin::build(&segments_of(spec))
            .map_err(|e| TakeError::format(gltf, format!("{}: {e}", character.name)))?;
        let frame_joints: Vec<usize> = spec.segments.iter().map(|s| s.frame_joint).collect();
        let rest = Pose::rest(skeleton).forward_kinematics(skeleton);
        let stem = format!("characters/{}", character.file_stem);
        let mut skin = Stream::new(dir, format!("{stem}.skin.bin"));
        for p in &mesh.positions {
            skin.push_floats(&p.to_array());
        }
        for n in &mesh.normals {
            skin.push_floats(&n.to_array());
        }
        let mut weights = Vec::with_capacity(mesh.weights.len());
        for (j, w) in mesh.joints.iter().zip(&mesh.weights) {
            let (joints, w) = on_skeleton(*j, *w, &frame_joints);
            for joint in joints {
                skin.pending.extend_from_slice(&joint.to_le_bytes());
            }
            weights.push(w);
        }
        for w in &weights {
            skin.push_floats(w);
        }
        for i in &mesh.indices {
            skin.pending.extend_from_slice(&i.to_le_bytes());
        }
        for (position, rotation) in rest.positions.iter().zip(&rest.rotations) {
            let bind = Mat4::from_rotation_translation(*rotation, *position * m).inverse();
            skin.push_floats(&bind.to_cols_array());
        }
        let bounds = mesh.positions.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        Ok(Self {
            name: character.name.to_owned(),
            joints: skeleton
                .joints
                .iter()
                .map(|j| (j.name.clone(), j.parent, j.offset * m))
                .collect(),
            vertices: mesh.positions.len() as u64,
            indices: mesh.indices.len() as u64,
            bounds,
            skin,
            times: Stream::new(dir, format!("{stem}.times.bin")),
            root: Stream::new(dir, format!("{stem}.root.bin")),
            rotations: (0..skeleton.joint_count())
                .map(|j| Stream::new(dir, format!("{stem}.{j}.rotations.bin")))
                .collect(),
            metres_per_unit: m,
            frames: 0,
            keys: 0,
            keys_written: 0,
            last_time_s: f32::NEG_INFINITY,
        })
    }

    /// Queues BVH frames (one value per joint, finite: the BVH stream's), continuing the
    /// frame count at `frame_time_s` per frame.
    pub(super) fn push_frames(&mut self, frames: &[Pose], frame_time_s: f64) {
        for pose in frames {
            let time_s = (self.frames as f64 * frame_time_s) as f32;
            self.frames += 1;
            // Key times must increase strictly (they do unless a take runs for days).
            let fits =
                pose.rotations.len() == self.rotations.len() && !pose.translations.is_empty();
            if time_s <= self.last_time_s || !fits {
                continue;
            }
            self.times.push_floats(&[time_s]);
            self.root
                .push_floats(&(pose.translations[0] * self.metres_per_unit).to_array());
            for (stream, rotation) in self.rotations.iter_mut().zip(&pose.rotations) {
                stream.push_floats(&rotation.normalize().to_array());
            }
            self.last_time_s = time_s;
            self.keys += 1;
        }
    }

    /// Appends the queued skin and keys to their files.
    pub(super) fn flush(&mut self) -> Result<(), TakeError> {
        self.skin.flush()?;
        self.times.flush()?;
        self.root.flush()?;
        for stream in &mut self.rotations {
            stream.flush()?;
        }
        self.keys_written = self.keys;
        Ok(())
    }

    /// Adds the skeleton's nodes, the skin, the mesh and its node, and the channels (for what
    /// is on disk) to `parts`.
    pub(super) fn add_to(&self, parts: &mut Parts) {
        let base = parts.nodes.len();
        for (j, (name, _, offset)) in self.joints.iter().enumerate() {
            let children: Vec<usize> = (0..self.joints.len())
                .filter(|&c| self.joints[c].1 == Some(j))
                .map(|c| base + c)
                .collect();
            let mut node = json!({"name": name, "translation": offset.to_array()});
            if !children.is_empty() {
                node["children"] = json!(children);
            }
            parts.node(node);
        }
        parts.scene_nodes.extend(
            (0..self.joints.len())
                .filter(|&j| self.joints[j].1.is_none())
                .map(|j| base + j),
        );

        let n = self.vertices;
        let joints = self.joints.len() as u64;
        let doc = &mut parts.doc;
        let buffer = doc.buffer(&self.skin);
        let mut at = 0;
        let mut view = |length: u64, target: Option<u32>| {
            let view = doc.view(buffer, at, length, target);
            at += length;
            view
        };
        let views = [
            view(n * 12, Some(ARRAY_BUFFER)),
            view(n * 12, Some(ARRAY_BUFFER)),
            view(n * 8, Some(ARRAY_BUFFER)),
            view(n * 16, Some(ARRAY_BUFFER)),
            view(self.indices * 4, Some(ELEMENT_ARRAY_BUFFER)),
            view(joints * 64, None),
        ];
        let (lo, hi) = self.bounds;
        let accessors = [
            json!({"componentType": FLOAT, "count": n, "type": "VEC3",
                   "min": lo.to_array(), "max": hi.to_array()}),
            json!({"componentType": FLOAT, "count": n, "type": "VEC3"}),
            json!({"componentType": UNSIGNED_SHORT, "count": n, "type": "VEC4"}),
            json!({"componentType": FLOAT, "count": n, "type": "VEC4"}),
            json!({"componentType": UNSIGNED_INT, "count": self.indices, "type": "SCALAR"}),
            json!({"componentType": FLOAT, "count": joints, "type": "MAT4"}),
        ];
        let [position, normal, joint_ids, weights, indices, binds] = std::array::from_fn(|k| {
            let mut accessor = accessors[k].clone();
            accessor["bufferView"] = json!(views[k]);
            doc.accessor(accessor)
        });
        let material = parts.materials.len();
        parts.materials.push(json!({
            "name": format!("{} mannequin", self.name),
            "pbrMetallicRoughness": {
                "baseColorFactor": [MANNEQUIN_RGB[0], MANNEQUIN_RGB[1], MANNEQUIN_RGB[2], 1.0],
                "metallicFactor": 0.0, "roughnessFactor": 0.7,
            },
        }));
        let mesh = parts.meshes.len();
        parts.meshes.push(json!({
            "name": format!("{} mannequin", self.name),
            "primitives": [{
                "attributes": {"POSITION": position, "NORMAL": normal,
                               "JOINTS_0": joint_ids, "WEIGHTS_0": weights},
                "indices": indices, "material": material, "mode": 4,
            }],
        }));
        let skin = parts.skins.len();
        parts.skins.push(json!({
            "name": self.name,
            "inverseBindMatrices": binds,
            "skeleton": base,
            "joints": (base..base + self.joints.len()).collect::<Vec<_>>(),
        }));
        let mesh_node = parts.node(json!({"name": self.name, "mesh": mesh, "skin": skin}));
        parts.scene_nodes.push(mesh_node);

        // A linear sampler needs two keys at least.
        if self.keys_written < 2 {
            return;
        }
        let k = self.keys_written;
        let input = parts.key_times(&self.times, k, 0.0, self.last_time_s);
        let root = parts.key_values(&self.root, k, "VEC3");
        parts.channel(base, "translation", input, root);
        for (j, stream) in self.rotations.iter().enumerate() {
            let output = parts.key_values(stream, k, "VEC4");
            parts.channel(base + j, "rotation", input, output);
        }
    }
}

/// A mannequin vertex's segment influences as influences of the segments' frame joints on the
/// skeleton (two segments on one frame joint add up), largest first; unused slots hold joint 0
/// with weight 0 (a joint other than 0 with weight 0 is a validator warning).
fn on_skeleton(
    segments: [u16; 4],
    weights: [f32; 4],
    frame_joints: &[usize],
) -> ([u16; 4], [f32; 4]) {
    let mut merged: Vec<(u16, f32)> = Vec::with_capacity(4);
    for (s, w) in segments.iter().zip(weights) {
        if w <= 0.0 {
            continue;
        }
        let joint = frame_joints[usize::from(*s)] as u16;
        match merged.iter_mut().find(|(j, _)| *j == joint) {
            Some((_, total)) => *total += w,
            None => merged.push((joint, w)),
        }
    }
    merged.sort_by(|a, b| b.1.total_cmp(&a.1));
    let mut joints = [0; 4];
    let mut out = [0.0; 4];
    for (k, (j, w)) in merged.into_iter().enumerate() {
        joints[k] = j;
        out[k] = w;
    }
    (joints, out)
}
