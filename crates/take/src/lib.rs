//! Takes of kdcap: record a run, replay it bit for bit, export it.
//!
//! Layer 4, above `kdcap-scene` (it records what the scene's world delivers and does). It
//! must not depend on networking, rendering or UI; the CLI (`kdcap run --record DIR`,
//! `kdcap replay DIR`) and the GUI call it.
//!
//! A take is a folder (every file is described in `FORMAT.md`):
//! - `scene.ron` — the scene file, byte for byte; `run.ron` — the run options in effect, the
//!   scene's folder, the run length and the characters ([`TakeManifest`]);
//! - `inputs/<character>.samples` — every sample each source delivered, poll by poll
//!   ([`SamplesWriter`], [`SamplesFile`]);
//! - `commands.ron` — every command applied, with its step ([`RecordedCommand`]);
//! - `<character>.bvh` — the simulated motion on the input skeleton, at the source's frame
//!   rate on the simulation clock ([`MotionConverter`], [`BvhStream`]);
//! - `take.gltf` with `characters/*.bin` and `objects/*.bin` — the take as one glTF scene:
//!   every character as its skeleton's nodes with a skin and the mannequin mesh
//!   ([`kdcap_mannequin`]), animated at its BVH frames (every joint's rotation, the root's
//!   translation), and the scene objects as nodes with meshes, keyed with the first
//!   character's BVH frames ([`TakeGltf`], [`ShapeMesh`]);
//! - `report.json` — the run's [`kdcap_scene::Report`], written at the end.
//!
//! A take starts at a SMPTE [`Timecode`] (`HH:MM:SS:FF`, the UTC time of day at the take's
//! frame rate).
//!
//! Everything is written incrementally by [`TakeRecorder`] and flushed at least every
//! [`FLUSH_SIM_S`] of simulated time or [`FLUSH_WALL_S`] of wall time, whichever comes first,
//! so a killed run loses at most the last half second. Write errors are values handed to an
//! error handler at once; the recording stops, the simulation goes on.
//!
//! [`replay_take`] rebuilds the world from the recorded samples ([`RecordedSource`]) and
//! commands: with no change it reproduces the run bit for bit (same `state_hash`, same
//! output bytes). What it reads proves its integrity: `run.ron` gives the SHA-256 of every
//! such file ([`FileDigest`]), checked as the take is read ([`TakeContents::read_with`],
//! [`Integrity`]), with the format number, file names confined to the take and size limits.
//!
//! ```
//! use kdcap_take::{RecordedSource, SamplesFile, SourceHeader};
//! use kdcap_mocap::{LiveSource, SampleBuffer, Skeleton};
//! let file = SamplesFile {
//!     header: SourceHeader { name: "none".into(), metres_per_unit: 1.0, duration_s: 0.0,
//!         skeleton: Skeleton { joints: vec![] } },
//!     polls: vec![],
//!     truncated: false,
//! };
//! let mut source = RecordedSource::new(file);
//! let mut out = SampleBuffer::new();
//! source.poll(1.0, &mut out);
//! assert!(out.is_empty());
//! ```

mod bvh_stream;
mod error;
mod frame_grid;
mod gltf_out;
mod integrity;
mod manifest;
mod motion;
mod recorder;
mod samples;
mod session;
mod shapes;
mod timecode;

pub use bvh_stream::{BvhStream, FRAMES_FIELD_DIGITS};
pub use error::TakeError;
pub use frame_grid::{FALLBACK_FRAME_TIME_S, FRAME_TIME_WAIT_S};
pub use gltf_out::{GltfCharacter, TAKE_GLTF, TakeGltf};
pub use integrity::{FileDigest, Integrity, MAX_COMMANDS_BYTES, MAX_RON_BYTES, MAX_SAMPLES_BYTES};
pub use manifest::{
    BvhUnits, RecordedCommand, RecordedOptions, TAKE_FORMAT, TakeCharacter, TakeManifest,
};
pub use motion::MotionConverter;
pub use recorder::{FLUSH_SIM_S, FLUSH_WALL_S, TakeRecorder, TakeSetup, TakeSummary};
pub use samples::{
    RecordedPoll, RecordedSource, SAMPLES_MAGIC, SAMPLES_VERSION, SamplesFile, SamplesWriter,
    SourceHeader,
};
pub use session::{
    ReplayChanges, RunOutcome, TakeContents, replay_take, run_scene, run_scene_with_units,
};
pub use shapes::ShapeMesh;
pub use timecode::{MAX_TIMECODE_FPS, Timecode, TimecodeError, timecode_fps, utc_seconds_of_day};
