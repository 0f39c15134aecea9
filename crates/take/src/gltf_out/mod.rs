//! `take.gltf`: the take as one glTF 2.0 scene — every character as a skeleton of nodes with
//! its skin and mannequin mesh, every scene object as a node with the mesh of its shape — and
//! one animation, `take`: per character a rotation channel for every joint and the root's
//! translation at its BVH frames, per object a translation and a rotation channel.
//!
//! Written incrementally: every data stream (a character's key times, root translations, one
//! joint's rotations; an object's key times, translations, rotations) is its own append-only
//! file under `characters/` or `objects/`, appended at each flush; the small JSON is then
//! rewritten whole (temporary file and rename) with the lengths written so far. The JSON never
//! claims more bytes than its files hold, so the take is a valid glTF after a kill.

mod characters;
mod objects;

use std::fs::File;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use kdcap_mocap::Pose;
use kdcap_physics::CharacterSpec;
use kdcap_scene::World;
use serde_json::{Value, json};

use crate::TakeError;
use crate::manifest::write_atomically;
use characters::CharacterTrack;
use objects::ObjectTrack;

const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const FLOAT: u32 = 5126;
const UNSIGNED_SHORT: u32 = 5123;
const UNSIGNED_INT: u32 = 5125;

/// The file name of a take's glTF.
pub const TAKE_GLTF: &str = "take.gltf";

/// An append-only binary file that backs one glTF buffer.
#[derive(Debug)]
struct Stream {
    uri: String,
    path: PathBuf,
    file: Option<File>,
    pending: Vec<u8>,
    written: u64,
}

impl Stream {
    fn new(dir: &Path, uri: String) -> Self {
        Self {
            path: dir.join(&uri),
            uri,
            file: None,
            pending: Vec::new(),
            written: 0,
        }
    }

    fn push_floats(&mut self, values: &[f32]) {
        for v in values {
            self.pending.extend_from_slice(&v.to_le_bytes());
        }
    }

    fn flush(&mut self) -> Result<(), TakeError> {
        if self.pending.is_empty() {
            return Ok(());
        }
        let file = match &mut self.file {
            Some(f) => f,
            None => self
                .file
                .insert(File::create(&self.path).map_err(|e| TakeError::io(&self.path, e))?),
        };
        file.write_all(&self.pending)
            .map_err(|e| TakeError::io(&self.path, e))?;
        self.written += self.pending.len() as u64;
        self.pending.clear();
        Ok(())
    }
}

/// A character of the take, as [`TakeGltf::create`] needs it.
#[derive(Debug, Clone, Copy)]
pub struct GltfCharacter<'a> {
    /// Its name (the skin's, the mesh node's).
    pub name: &'a str,
    /// Its file stem (its buffers' names).
    pub file_stem: &'a str,
    /// How it was built: its skeleton, units and segments.
    pub spec: &'a CharacterSpec,
}

/// Writes `take.gltf` and its `characters/*.bin` and `objects/*.bin` streams.
#[derive(Debug)]
pub struct TakeGltf {
    dir: PathBuf,
    path: PathBuf,
    characters: Vec<CharacterTrack>,
    objects: Vec<ObjectTrack>,
    extras: Value,
}

impl TakeGltf {
    /// Starts the export in the take folder `dir` (creates `dir/characters/` and
    /// `dir/objects/`), with a skeleton, skin and mannequin per character.
    pub fn create(dir: &Path, characters: &[GltfCharacter<'_>]) -> Result<Self, TakeError> {
        for sub in ["characters", "objects"] {
            let folder = dir.join(sub);
            std::fs::create_dir_all(&folder).map_err(|e| TakeError::io(&folder, e))?;
        }
        let path = dir.join(TAKE_GLTF);
        let characters = characters
            .iter()
            .map(|c| CharacterTrack::new(dir, &path, c))
            .collect::<Result<_, _>>()?;
        Ok(Self {
            dir: dir.to_owned(),
            path,
            characters,
            objects: Vec::new(),
            extras: Value::Null,
        })
    }

    /// Sets the glTF's root `extras` (written at the next flush).
    pub fn set_extras(&mut self, extras: Value) {
        self.extras = extras;
    }

    /// Queues BVH frames of the `character`th character: frames `k, k + 1, …` (counted from the
    /// first one ever given) at `k × frame_time_s`.
    pub fn push_frames(&mut self, character: usize, frames: &[Pose], frame_time_s: f64) {
        if let Some(track) = self.characters.get_mut(character) {
            track.push_frames(frames, frame_time_s);
        }
    }

    /// Adds a keyframe of every object in `world` at its time (objects met for the first
    /// time get a node and the mesh of their shape now).
    pub fn record_objects(&mut self, world: &World) -> Result<(), TakeError> {
        objects::record(&mut self.objects, &self.dir, &self.path, world)
    }

    /// Appends the queued keyframes to their files, then rewrites the JSON.
    pub fn flush(&mut self) -> Result<(), TakeError> {
        for c in &mut self.characters {
            c.flush()?;
        }
        for t in &mut self.objects {
            t.flush()?;
        }
        write_atomically(&self.path, &self.json().to_string())
    }

    /// The glTF JSON for what is on disk.
    fn json(&self) -> Value {
        let mut parts = Parts::default();
        for c in &self.characters {
            c.add_to(&mut parts);
        }
        for t in &self.objects {
            t.add_to(&mut parts);
        }
        let mut scene = json!({"name": "take"});
        if !parts.scene_nodes.is_empty() {
            scene["nodes"] = json!(parts.scene_nodes);
        }
        let mut root = json!({
            "asset": {"version": "2.0", "generator": "kdcap-take"},
            "scene": 0,
            "scenes": [scene],
        });
        if !self.extras.is_null() {
            root["extras"] = self.extras.clone();
        }
        let fields = [
            ("nodes", parts.nodes),
            ("meshes", parts.meshes),
            ("skins", parts.skins),
            ("materials", parts.materials),
            ("buffers", parts.doc.buffers),
            ("bufferViews", parts.doc.views),
            ("accessors", parts.doc.accessors),
        ];
        for (key, list) in fields {
            if !list.is_empty() {
                root[key] = Value::Array(list);
            }
        }
        if !parts.channels.is_empty() {
            root["animations"] = json!([{
                "name": "take", "samplers": parts.samplers, "channels": parts.channels,
            }]);
        }
        root
    }
}

/// The glTF arrays being built.
#[derive(Debug, Default)]
struct Parts {
    doc: Document,
    nodes: Vec<Value>,
    scene_nodes: Vec<usize>,
    meshes: Vec<Value>,
    skins: Vec<Value>,
    materials: Vec<Value>,
    samplers: Vec<Value>,
    channels: Vec<Value>,
}

impl Parts {
    /// Adds `node`; its index.
    fn node(&mut self, node: Value) -> usize {
        self.nodes.push(node);
        self.nodes.len() - 1
    }

    /// Adds an animation channel driving `path` of `node` with a linear sampler.
    fn channel(&mut self, node: usize, path: &str, input: usize, output: usize) {
        self.channels.push(json!({
            "sampler": self.samplers.len(), "target": {"node": node, "path": path},
        }));
        self.samplers
            .push(json!({"input": input, "output": output, "interpolation": "LINEAR"}));
    }

    /// The accessor of `count` key times from `first` to `last` held by `stream`.
    fn key_times(&mut self, stream: &Stream, count: u64, first: f32, last: f32) -> usize {
        let view = self.doc.stream_view(stream, count * 4);
        self.doc.accessor(json!({
            "bufferView": view, "componentType": FLOAT, "count": count, "type": "SCALAR",
            "min": [first], "max": [last],
        }))
    }

    /// The accessor of `count` values of `kind` (`VEC3`, `VEC4`) of f32 held by `stream`.
    fn key_values(&mut self, stream: &Stream, count: u64, kind: &str) -> usize {
        let floats = if kind == "VEC3" { 3 } else { 4 };
        let view = self.doc.stream_view(stream, count * 4 * floats);
        self.doc.accessor(json!({
            "bufferView": view, "componentType": FLOAT, "count": count, "type": kind,
        }))
    }
}

/// The buffers, views and accessors being built.
#[derive(Debug, Default)]
struct Document {
    buffers: Vec<Value>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Document {
    fn buffer(&mut self, stream: &Stream) -> usize {
        self.buffers
            .push(json!({"uri": stream.uri, "byteLength": stream.written}));
        self.buffers.len() - 1
    }

    fn view(&mut self, buffer: usize, offset: u64, length: u64, target: Option<u32>) -> usize {
        let mut view = json!({"buffer": buffer, "byteOffset": offset, "byteLength": length});
        if let Some(target) = target {
            view["target"] = json!(target);
        }
        self.views.push(view);
        self.views.len() - 1
    }

    /// A buffer for `stream` and a view of its first `length` bytes.
    fn stream_view(&mut self, stream: &Stream, length: u64) -> usize {
        let buffer = self.buffer(stream);
        self.view(buffer, 0, length, None)
    }

    fn accessor(&mut self, accessor: Value) -> usize {
        self.accessors.push(accessor);
        self.accessors.len() - 1
    }
}
