//! Scenes of kdcap: the scene file, the simulation world and the headless runner.
//!
//! Layer 3: it builds characters (`kdcap-physics`), drives them with the KD controller
//! (`kdcap-kd`) from live sources (`kdcap-mocap` playback, the `kdcap-performer` stand-in) and
//! reports on the run. It must not depend on networking, rendering or UI.
//!
//! Scene objects ([`objects`]: boxes, spheres, capsules, glTF meshes; ropes, hinges, buoyancy,
//! a wind-up drive, thrust, a car, slalom gates) live in [`World::objects`], are stepped with
//! the characters and are changed by [`Command::Object`]. [`tune`] searches a character's gains
//! for a goal stated as measured quantities.
//!
//! ```
//! use std::path::Path;
//! let scene = kdcap_scene::Scene::parse(
//!     r#"(characters: [(name: "actor", source: Performance("default.ron"), preset: "stapler")],
//!         objects: [(name: "ball", shape: Sphere(radius_m: 0.1), position: (0, 1, 1))])"#,
//!     Path::new("inline.ron"),
//!     Path::new("."),
//! )?;
//! assert_eq!(scene.characters[0].gains().kp, 200.0);
//! assert_eq!(scene.objects[0].name, "ball");
//! # Ok::<(), kdcap_scene::SceneError>(())
//! ```

mod advice;
mod binned_median;
mod command_error;
mod commands;
mod contact;
mod controller_commands;
mod driven;
mod error;
mod fall;
mod faults;
mod file;
mod file_limits;
mod foot_planting;
mod grasp_targets;
mod grounding;
mod let_go;
pub mod limits;
mod live_source;
pub mod objects;
pub mod paths;
pub mod push;
pub mod reactions;
mod rebuild;
mod report;
mod root_modifiers;
mod run_statistics;
mod runner;
mod scripted;
mod source_feed;
mod source_health;
mod sources;
pub mod target_frame;
mod target_track;
pub mod tune;
mod watchdog;
mod world;

pub use advice::{character_stability_warnings, stability_warnings};
pub use command_error::{CommandError, TargetError};
pub use commands::{Command, CommandList, TimedCommand};
pub use contact::CharacterContacts;
pub use controller_commands::{MAX_TIME_OFFSET_S, limb_class_named};
pub use driven::DrivenCharacter;
pub use error::{FieldError, SceneError};
pub use faults::{FaultInjector, FaultPlan, InjectedFaults, inject_faults};
pub use file::{CharacterSpec, DEFAULT_PHYSICS_DT_S, Ground, Scene, SourceSpec};
pub use file_limits::{MAX_SCENE_BYTES, MAX_SCENE_DEPTH};
pub use grasp_targets::TargetName;
pub use kdcap_kd::GainOverrides;
pub use let_go::LET_GO_AFTER_S;
pub use live_source::vmc_humanoid_clip;
pub use objects::{ObjectCommand, ObjectReport, ObjectSpec, SceneObject, SceneObjects};
pub use paths::PathRule;
pub use reactions::Reactions;
pub use rebuild::Rebuilt;
pub use report::{CharacterReport, Report, median};
pub use root_modifiers::{ModifiedSource, RootModifierError, RootModifiers};
pub use runner::{
    Run, RunObserver, StepTimes, WallClockPaced, prepare_headless, run_headless, world_report,
};
pub use source_health::{STALE_AFTER_S, SampleRejections};
pub use sources::{OpenedSource, open_source, open_source_with};
pub use target_frame::TargetFrame;
pub use watchdog::{Divergence, Watchdog, WatchdogSettings};
pub use world::{RunOptions, SourceOverride, StepTiming, World, open_scene_sources};
