//! `objects.gltf`: the scene objects as glTF 2.0 nodes with meshes and one animation
//! (translation and rotation, linear, at the instants of the first character's BVH frames).
//!
//! Written incrementally: every data stream (an object's key times, translations,
//! rotations) is its own append-only file under `objects/`, appended at each flush; the
//! small JSON is then rewritten whole (temporary file and rename) with the lengths written
//! so far. The JSON never claims more bytes than its files hold, so the take is a valid glTF
//! after a kill.

use std::fs::File;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use glam::{Quat, Vec3};
use kdcap_scene::World;
use kdcap_scene::objects::ObjectView;
use serde_json::{Value, json};

use crate::TakeError;
use crate::manifest::write_atomically;
use crate::shapes::ShapeMesh;

const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const FLOAT: u32 = 5126;
const UNSIGNED_INT: u32 = 5125;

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

/// One object's track: its mesh and its keyframes.
#[derive(Debug)]
struct ObjectTrack {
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
        let mesh = ShapeMesh::of(view.shape).map_err(|reason| TakeError::format(gltf, reason))?;
        let stem = format!("objects/{index}");
        let mut mesh_stream = Stream::new(dir, format!("{stem}.mesh.bin"));
        for p in &mesh.positions {
            mesh_stream.push_floats(&p.to_array());
        }
        for i in &mesh.indices {
            mesh_stream.pending.extend_from_slice(&i.to_le_bytes());
        }
        Ok(Self {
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

/// Writes `objects.gltf` and its `objects/*.bin` streams.
#[derive(Debug)]
pub struct ObjectsGltf {
    dir: PathBuf,
    path: PathBuf,
    tracks: Vec<ObjectTrack>,
}

impl ObjectsGltf {
    /// Starts the export in the take folder `dir` (creates `dir/objects/`).
    pub fn create(dir: &Path) -> Result<Self, TakeError> {
        let objects = dir.join("objects");
        std::fs::create_dir_all(&objects).map_err(|e| TakeError::io(&objects, e))?;
        Ok(Self {
            dir: dir.to_owned(),
            path: dir.join("objects.gltf"),
            tracks: Vec::new(),
        })
    }

    /// Adds a keyframe of every object in `world` at its time (objects met for the first
    /// time get a node and the mesh of their shape now).
    pub fn record(&mut self, world: &World) -> Result<(), TakeError> {
        let time_s = world.time_s() as f32;
        for object in world.objects.iter() {
            let view = object.view(&world.physics);
            let known = self.tracks.iter().position(|t| t.name == view.name);
            let index = if let Some(i) = known {
                i
            } else {
                let track =
                    ObjectTrack::new(&self.dir, &self.path, self.tracks.len(), &view, time_s)?;
                self.tracks.push(track);
                self.tracks.len() - 1
            };
            let track = &mut self.tracks[index];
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
        }
        Ok(())
    }

    /// Appends the queued keyframes to their files, then rewrites the JSON.
    pub fn flush(&mut self) -> Result<(), TakeError> {
        for t in &mut self.tracks {
            t.mesh_stream.flush()?;
            t.times.flush()?;
            t.translations.flush()?;
            t.rotations.flush()?;
            t.keys_written = t.keys;
        }
        write_atomically(&self.path, &self.json().to_string())
    }

    /// The glTF JSON for what is on disk.
    fn json(&self) -> Value {
        let mut doc = Document::default();
        let mut nodes = Vec::new();
        let mut meshes = Vec::new();
        let mut samplers = Vec::new();
        let mut channels = Vec::new();
        for (i, t) in self.tracks.iter().enumerate() {
            let (lo, hi) = t.mesh.bounds();
            let vertices = t.mesh.positions.len() as u64;
            let buffer = doc.buffer(&t.mesh_stream);
            let positions = doc.view(buffer, 0, vertices * 12, Some(ARRAY_BUFFER));
            let indices = doc.view(
                buffer,
                vertices * 12,
                t.mesh.indices.len() as u64 * 4,
                Some(ELEMENT_ARRAY_BUFFER),
            );
            let position = doc.accessor(json!({
                "bufferView": positions, "componentType": FLOAT, "count": vertices,
                "type": "VEC3", "min": lo.to_array(), "max": hi.to_array(),
            }));
            let index = doc.accessor(json!({
                "bufferView": indices, "componentType": UNSIGNED_INT,
                "count": t.mesh.indices.len(), "type": "SCALAR",
            }));
            meshes.push(json!({
                "name": t.name,
                "primitives": [{"attributes": {"POSITION": position}, "indices": index, "mode": 4}],
            }));
            let (translation, rotation) = t.first;
            nodes.push(json!({
                "name": t.name, "mesh": i,
                "translation": translation.to_array(), "rotation": rotation.to_array(),
            }));
            // A linear sampler needs two keys at least.
            if t.keys_written < 2 {
                continue;
            }
            let n = t.keys_written;
            let streams = [(&t.times, 4), (&t.translations, 12), (&t.rotations, 16)];
            let [input, translation_out, rotation_out] = streams.map(|(stream, size)| {
                let buffer = doc.buffer(stream);
                doc.view(buffer, 0, n * size, None)
            });
            let input = doc.accessor(json!({
                "bufferView": input, "componentType": FLOAT, "count": n, "type": "SCALAR",
                "min": [t.first_time_s], "max": [t.last_time_s],
            }));
            let translations = doc.accessor(json!({
                "bufferView": translation_out, "componentType": FLOAT, "count": n, "type": "VEC3",
            }));
            let rotations = doc.accessor(json!({
                "bufferView": rotation_out, "componentType": FLOAT, "count": n, "type": "VEC4",
            }));
            for (output, path) in [(translations, "translation"), (rotations, "rotation")] {
                channels
                    .push(json!({"sampler": samplers.len(), "target": {"node": i, "path": path}}));
                samplers.push(json!({"input": input, "output": output, "interpolation": "LINEAR"}));
            }
        }
        let mut root = json!({
            "asset": {"version": "2.0", "generator": "kdcap-take"},
            "scene": 0,
            "scenes": [if nodes.is_empty() {
                json!({"name": "objects"})
            } else {
                json!({"name": "objects", "nodes": (0..nodes.len()).collect::<Vec<_>>()})
            }],
        });
        let fields = [
            ("nodes", nodes),
            ("meshes", meshes),
            ("buffers", doc.buffers),
            ("bufferViews", doc.views),
            ("accessors", doc.accessors),
        ];
        for (key, list) in fields {
            if !list.is_empty() {
                root[key] = Value::Array(list);
            }
        }
        if !channels.is_empty() {
            root["animations"] =
                json!([{"name": "take", "samplers": samplers, "channels": channels}]);
        }
        root
    }
}

/// The glTF arrays being built.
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

    fn accessor(&mut self, accessor: Value) -> usize {
        self.accessors.push(accessor);
        self.accessors.len() - 1
    }
}
