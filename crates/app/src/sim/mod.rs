//! The simulation side of the GUI: the thread that owns the world, the commands the UI sends
//! it and the snapshots it publishes.

mod command;
mod latency;
mod pacer;
mod plot_history;
pub mod priority;
mod push_view;
mod remote_view;
mod scene_world;
mod skins;
mod snapshot;
mod take_session;
mod thread;
mod transport;
mod world_view;

pub use command::{SimCommand, TimedCommand, TransportCommand};
pub use latency::{LatencySummary, LatencyWindow};
pub use pacer::Pacer;
pub use plot_history::{PlotHistory, SAMPLE_S, SharedPlots};
pub use remote_view::RemoteView;
pub use scene_world::SceneSim;
pub use skins::{CharacterSkin, SkinSet};
pub use snapshot::{
    BodyView, CharacterView, ContactView, GraspTargetView, HandView, ObjectShape, ObjectView,
    PushView, SimStats, Snapshot, SnapshotSlot, TakeView, TransportView,
};
pub use take_session::TakeConfig;
pub use thread::{SimHandle, SimOptions, SimWorld};
pub use transport::{TransportSource, TransportState};
pub use world_view::fill_world_view;
