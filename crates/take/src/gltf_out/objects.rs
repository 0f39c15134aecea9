//! The scene objects of `take.gltf`: a node with the mesh of its shape per object, and its
//! translation and rotation keys at time 0 and then on the first character's BVH frame grid.
//! An object on a rope also has a rope node: a thin capsule of unit length whose
//! translation, rotation and scale keys stretch it between the rope's two ends.

use std::path::Path;

use glam::{Quat, Vec3};
use kdcap_scene::World;
use kdcap_scene::objects::{ObjectView, ShapeSpec};
use serde_json::json;

use super::{ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER, FLOAT, Parts, Stream, UNSIGNED_INT};
use crate::TakeError;
use crate::shapes::ShapeMesh;

/// The radius of a rope's capsule, metres.
const ROPE_RADIUS_M: f32 = 0.01;

/// A rope's keys: its unit-length capsule (along Y) placed and stretched between its ends.
#[derive(Debug)]
struct RopeTrack {
    mesh: ShapeMesh,
    mesh_stream: Stream,
    translations: Stream,
    rotations: Stream,
    scales: Stream,
    first: [Vec3; 2],
    last: [Vec3; 2],
}

impl RopeTrack {
    fn new(dir: &Path, stem: &str, ends: (Vec3, Vec3)) -> Self {
        let mesh = ShapeMesh::of(&ShapeSpec::Capsule {
            half_height_m: 0.5,
            radius_m: ROPE_RADIUS_M,
        })
        .unwrap_or_default();
        let mut mesh_stream = Stream::new(dir, format!("{stem}.rope.mesh.bin"));
        push_mesh(&mut mesh_stream, &mesh);
        Self {
            mesh,
            mesh_stream,
            translations: Stream::new(dir, format!("{stem}.rope.translations.bin")),
            rotations: Stream::new(dir, format!("{stem}.rope.rotations.bin")),
            scales: Stream::new(dir, format!("{stem}.rope.scales.bin")),
            first: [ends.0, ends.1],
            last: [ends.0, ends.1],
        }
    }

    /// A key with the rope between `ends` (its last ends where it has none now).
    fn push(&mut self, ends: Option<(Vec3, Vec3)>) {
        if let Some((a, b)) = ends.filter(|(a, b)| a.is_finite() && b.is_finite()) {
            self.last = [a, b];
        }
        let (translation, rotation, scale) = stretched(self.last);
        self.translations.push_floats(&translation.to_array());
        self.rotations.push_floats(&rotation.to_array());
        self.scales.push_floats(&scale.to_array());
    }

    fn flush(&mut self) -> Result<(), TakeError> {
        self.mesh_stream.flush()?;
        self.translations.flush()?;
        self.rotations.flush()?;
        self.scales.flush()
    }
}

/// The TRS that puts a unit capsule along Y between `ends`.
fn stretched([a, b]: [Vec3; 2]) -> (Vec3, Quat, Vec3) {
    let along = b - a;
    let rotation = Quat::from_rotation_arc(Vec3::Y, along.normalize_or(Vec3::Y));
    // A zero scale makes a singular node matrix; a rope has some length.
    (
        (a + b) * 0.5,
        rotation,
        Vec3::new(1.0, along.length().max(1e-4), 1.0),
    )
}

/// Queues `mesh` (positions, then u32 indices) on `stream`.
fn push_mesh(stream: &mut Stream, mesh: &ShapeMesh) {
    for p in &mesh.positions {
        stream.push_floats(&p.to_array());
    }
    for i in &mesh.indices {
        stream.pending.extend_from_slice(&i.to_le_bytes());
    }
}

/// One object's track: its mesh and its keyframes.
#[derive(Debug)]
pub(super) struct ObjectTrack {
    name: String,
    mesh: ShapeMesh,
    mesh_stream: Stream,
    times: Stream,
    translations: Stream,
    rotations: Stream,
    first: (Vec3, Quat),
    first_time_s: f32,
    last_time_s: f32,
    keys: u64,
    keys_written: u64,
    rope: Option<RopeTrack>,
}

impl ObjectTrack {
    /// The track of `view`, the `index`th object met, first seen at `time_s`; its mesh is
    /// queued for `objects/<index>.mesh.bin`.
    fn new(
        dir: &Path,
        gltf: &Path,
        index: usize,
        view: &ObjectView<'_>,
        time_s: f32,
    ) -> Result<Self, TakeError> {
        let mesh = ShapeMesh::of(view.shape).map_err(|e| TakeError::format(gltf, e.to_string()))?;
        let stem = format!("objects/{index}");
        let mut mesh_stream = Stream::new(dir, format!("{stem}.mesh.bin"));
        push_mesh(&mut mesh_stream, &mesh);
        Ok(Self {
            rope: view.rope_m.map(|ends| RopeTrack::new(dir, &stem, ends)),
            name: view.name.to_owned(),
            mesh,
            mesh_stream,
            times: Stream::new(dir, format!("{stem}.times.bin")),
            translations: Stream::new(dir, format!("{stem}.translations.bin")),
            rotations: Stream::new(dir, format!("{stem}.rotations.bin")),
            first: (view.position_m, view.rotation.normalize()),
            first_time_s: time_s,
            last_time_s: f32::NEG_INFINITY,
            keys: 0,
            keys_written: 0,
        })
    }
}

/// Adds a keyframe of every object in `world` to `tracks` (objects met for the first time
/// get a track, its mesh queued, now).
pub(super) fn record(
    tracks: &mut Vec<ObjectTrack>,
    dir: &Path,
    gltf: &Path,
    world: &World,
) -> Result<(), TakeError> {
    let time_s = world.time_s() as f32;
    for object in world.objects.iter() {
        let view = object.view(&world.physics);
        let known = tracks.iter().position(|t| t.name == view.name);
        let index = if let Some(i) = known {
            i
        } else {
            tracks.push(ObjectTrack::new(dir, gltf, tracks.len(), &view, time_s)?);
            tracks.len() - 1
        };
        let track = &mut tracks[index];
        // Key times must increase strictly.
        if time_s <= track.last_time_s {
            continue;
        }
        let rotation = view.rotation.normalize();
        if !(view.position_m.is_finite() && rotation.is_finite()) {
            continue;
        }
        track.times.push_floats(&[time_s]);
        track.translations.push_floats(&view.position_m.to_array());
        track.rotations.push_floats(&rotation.to_array());
        track.last_time_s = time_s;
        track.keys += 1;
        if let Some(rope) = &mut track.rope {
            rope.push(view.rope_m);
        }
    }
    Ok(())
}

impl ObjectTrack {
    /// Appends the queued mesh and keys to their files.
    pub(super) fn flush(&mut self) -> Result<(), TakeError> {
        self.mesh_stream.flush()?;
        self.times.flush()?;
        self.translations.flush()?;
        self.rotations.flush()?;
        if let Some(rope) = &mut self.rope {
            rope.flush()?;
        }
        self.keys_written = self.keys;
        Ok(())
    }

    /// Adds the object's node, mesh and channels (for what is on disk) to `parts`.
    pub(super) fn add_to(&self, parts: &mut Parts) {
        let mesh = add_mesh(parts, &self.name, &self.mesh, &self.mesh_stream);
        let (translation, rotation) = self.first;
        let node = parts.node(json!({
            "name": self.name, "mesh": mesh,
            "translation": translation.to_array(), "rotation": rotation.to_array(),
        }));
        parts.scene_nodes.push(node);
        let rope_node = self.rope.as_ref().map(|rope| {
            let name = format!("{} rope", self.name);
            let mesh = add_mesh(parts, &name, &rope.mesh, &rope.mesh_stream);
            let (translation, rotation, scale) = stretched(rope.first);
            let node = parts.node(json!({
                "name": name, "mesh": mesh, "translation": translation.to_array(),
                "rotation": rotation.to_array(), "scale": scale.to_array(),
            }));
            parts.scene_nodes.push(node);
            (rope, node)
        });
        // A linear sampler needs two keys at least.
        if self.keys_written < 2 {
            return;
        }
        let n = self.keys_written;
        let input = parts.key_times(&self.times, n, self.first_time_s, self.last_time_s);
        let translations = parts.key_values(&self.translations, n, "VEC3");
        let rotations = parts.key_values(&self.rotations, n, "VEC4");
        parts.channel(node, "translation", input, translations);
        parts.channel(node, "rotation", input, rotations);
        if let Some((rope, node)) = rope_node {
            let translations = parts.key_values(&rope.translations, n, "VEC3");
            let rotations = parts.key_values(&rope.rotations, n, "VEC4");
            let scales = parts.key_values(&rope.scales, n, "VEC3");
            parts.channel(node, "translation", input, translations);
            parts.channel(node, "rotation", input, rotations);
            parts.channel(node, "scale", input, scales);
        }
    }
}

/// Adds a triangle mesh named `name` held by `stream` (positions, then indices); its index.
fn add_mesh(parts: &mut Parts, name: &str, mesh: &ShapeMesh, stream: &Stream) -> usize {
    let (lo, hi) = mesh.bounds();
    let vertices = mesh.positions.len() as u64;
    let doc = &mut parts.doc;
    let buffer = doc.buffer(stream);
    let positions = doc.view(buffer, 0, vertices * 12, Some(ARRAY_BUFFER));
    let indices = doc.view(
        buffer,
        vertices * 12,
        mesh.indices.len() as u64 * 4,
        Some(ELEMENT_ARRAY_BUFFER),
    );
    let position = doc.accessor(json!({
        "bufferView": positions, "componentType": FLOAT, "count": vertices,
        "type": "VEC3", "min": lo.to_array(), "max": hi.to_array(),
    }));
    let index = doc.accessor(json!({
        "bufferView": indices, "componentType": UNSIGNED_INT,
        "count": mesh.indices.len(), "type": "SCALAR",
    }));
    parts.meshes.push(json!({
        "name": name,
        "primitives": [{"attributes": {"POSITION": position}, "indices": index, "mode": 4}],
    }));
    parts.meshes.len() - 1
}
