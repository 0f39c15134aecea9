//! The reports of `kdcap serve` and `kdcap join` (JSON). Field names are a stable interface,
//! documented in `crates/net/PROTOCOL.md` ("Reports").

use kdcap_scene::Report;
use serde::{Deserialize, Serialize};

/// What the server measured: the scene's report plus the session's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ServerReport {
    /// The simulation's report, as `kdcap run` writes it.
    pub scene: Report,
    /// One entry per character of the scene (its remote actor's link), in scene order.
    pub clients: Vec<ClientLinkReport>,
    /// Joins refused (wrong or missing token, unknown or taken character, version, full).
    pub refused_joins: u64,
    /// The reasons of the refused joins, in order (at most 100 kept).
    pub refusals: Vec<String>,
    /// Connections that never sent a valid join in time, or broke the protocol.
    pub protocol_errors: u64,
    /// Connection attempts answered with a QUIC Retry (address validation: a sender must
    /// prove it receives at its address before the server keeps any state for it).
    pub retries_sent: u64,
    /// Validated connection attempts refused because too many handshakes and joins were
    /// already under way (`ServerConfig::max_pending_handshakes`).
    pub handshakes_refused: u64,
    /// Joins that took a played character over (`kdcap serve --allow-takeover`).
    pub takeovers: u64,
    /// The state went out every this many physics steps.
    pub state_every_steps: u64,
    /// State and objects datagrams sent (all characters and objects, all clients).
    pub states_sent: u64,
    /// State and objects datagrams that could not be sent (connection gone, too large).
    pub state_send_errors: u64,
    /// Wall-clock seconds the simulation let go because it fell more than 0.1 s behind real
    /// time (0 when it kept up throughout).
    pub lag_seconds: f64,
    /// The last states sent: step and state hash (hex), oldest first (at most 512).
    pub recent_states: Vec<StepHash>,
}

/// A step and the world's state hash after it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct StepHash {
    /// Physics steps since the start.
    pub step: u64,
    /// `World::state_hash` after that step.
    pub state_hash: String,
}

/// One character's remote actor, as the server saw it (over all its connections).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ClientLinkReport {
    /// The character's name.
    pub character: String,
    /// Accepted joins for this character.
    pub joins: u64,
    /// Joins after the first (a client coming back).
    pub reconnects: u64,
    /// Whether a client held the character when the session ended.
    pub connected_at_end: bool,
    /// Sample datagrams received and decoded for this character.
    pub samples_received: u64,
    /// Samples conditioning accepted.
    pub samples_accepted: u64,
    /// Samples thrown out: by conditioning (stale, out of order, duplicate, non-finite,
    /// implausible, wrong joint set), over the rate limit, or for lack of queue room.
    pub samples_rejected: u64,
    /// Of those: stale (outside the freshness window on the server's clock).
    pub samples_stale: u64,
    /// Of those: older than one already accepted (reordered on the way; the newest wins).
    pub samples_out_of_order: u64,
    /// Of those: over the per-client sample rate limit.
    pub samples_rate_limited: u64,
    /// Of those: dropped because the queue to the simulation was full.
    pub samples_dropped_queue_full: u64,
    /// Datagrams on this client's connection that did not decode as its samples.
    pub datagrams_malformed: u64,
    /// Sequence numbers never received (lost on the way), summed over connections.
    pub samples_lost: u64,
    /// `samples_lost / (samples_lost + samples_received)`.
    pub uplink_loss_fraction: f64,
    /// Round trip of the server's pings, milliseconds, median.
    pub rtt_ms_p50: f64,
    /// Round trip of the server's pings, milliseconds, 99th percentile.
    pub rtt_ms_p99: f64,
    /// Age of samples on arrival (server receive time − capture time on the server's clock),
    /// milliseconds, median.
    pub sample_age_ms_p50: f64,
    /// The same, 99th percentile.
    pub sample_age_ms_p99: f64,
    /// Capture → the simulation step that used the sample (its state is the first to contain
    /// it), milliseconds on the server's clock, median over accepted samples.
    pub sample_to_step_ms_p50: f64,
    /// The same, 99th percentile.
    pub sample_to_step_ms_p99: f64,
}

/// What a client measured.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ClientReport {
    /// The character it played.
    pub character: String,
    /// The id the server gave it.
    pub client_id: u32,
    /// Samples sent.
    pub samples_sent: u64,
    /// Samples the connection refused to send (too large, no datagram support).
    pub samples_unsent: u64,
    /// A receiver's samples not forwarded because newer ones superseded them: more arrived
    /// than the source's rate (`kdcap join --source-rate`).
    #[serde(default)]
    pub samples_superseded: u64,
    /// State datagrams received (all characters).
    pub states_received: u64,
    /// Objects datagrams received (scene objects' poses, all batches).
    #[serde(default)]
    pub objects_received: u64,
    /// Datagrams received that were not valid states.
    pub datagrams_malformed: u64,
    /// States that should have arrived between the first and the last received (per
    /// character, from the step numbers) but did not.
    pub states_lost: u64,
    /// `states_lost / (states_lost + states_received)`.
    pub downlink_loss_fraction: f64,
    /// States that arrived after a later one (reordered on the way).
    pub states_reordered: u64,
    /// The newest step a state arrived for.
    pub last_state_step: u64,
    /// The state hash that came with it (hex).
    pub last_state_hash: String,
    /// States received per second of the session, Hz.
    pub state_rate_hz: f64,
    /// What arrived per character, in scene order of the characters seen.
    pub characters: Vec<ReceivedCharacter>,
    /// The step and hash of the server's end-of-session message, when it came.
    pub session_end: Option<StepHash>,
    /// Round trip of the clock-sync pings, milliseconds, median.
    pub rtt_ms_p50: f64,
    /// The same, 99th percentile.
    pub rtt_ms_p99: f64,
    /// The estimated offset of the server's clock from the client's, seconds.
    pub clock_offset_s: f64,
    /// Wall-clock seconds connected.
    pub wall_seconds: f64,
    /// Why the session ended for this client (`seconds elapsed`, `server ended the session`,
    /// `viewer closed`, or the connection's error).
    pub end_reason: String,
}

/// The states one client received for one character.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ReceivedCharacter {
    /// The character's index in the scene.
    pub index: u16,
    /// States received for it.
    pub states: u64,
    /// Its root segment's origin in the first state received, metres.
    pub first_root_m: [f32; 3],
    /// Its root segment's origin in the newest state received, metres.
    pub last_root_m: [f32; 3],
    /// Whether every value received for it was finite.
    pub all_finite: bool,
}

impl ServerReport {
    /// The report as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

impl ClientReport {
    /// The report as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}
