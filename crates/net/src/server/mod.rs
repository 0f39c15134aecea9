//! The server: owns the one simulation, admits clients that hold the token, gives each a
//! character, feeds that character from the client's samples and sends everyone the state.

mod remote;
pub(crate) mod session;
mod simulation;

use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU32, AtomicUsize};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use kdcap_mocap::ConditioningConfig;
use kdcap_scene::{RunOptions, Scene, World, open_source};
use tokio::sync::watch;

use crate::NetError;
use crate::clock::percentile;
use crate::datagram::{MAX_OBJECTS, MAX_SEGMENTS};
use crate::net_source::{NetSource, SourceStats};
use crate::report::{ClientLinkReport, ServerReport};
use crate::tls::{ServerIdentity, random_token};
use session::{SessionCounters, Shared, Slot, lock};

/// Settings of a server.
#[derive(Debug, Clone)]
pub struct ServerConfig {
    /// The scene file.
    pub scene: PathBuf,
    /// Address to listen on (port 0: any free port).
    pub listen: SocketAddr,
    /// Folder of the server certificate (made there on first run).
    pub cert_dir: PathBuf,
    /// The session token; `None`: a fresh random one.
    pub token: Option<String>,
    /// Send the state every this many physics steps; `None`: once per 120 Hz mocap frame.
    pub state_every_steps: Option<u16>,
    /// Samples per second accepted from one client at most (more are dropped, counted).
    pub max_sample_rate_hz: f64,
    /// Joined clients at once at most (`--max-clients`); a connection takes a place only once
    /// its join (token, character) is accepted.
    pub max_connections: usize,
    /// Connections between their validated first packet and an accepted join at once at most;
    /// more are refused at the QUIC level, so unauthenticated traffic cannot hold the
    /// clients' places.
    pub max_pending_handshakes: usize,
    /// Let a join take over a character that is already played (the first client is told
    /// why and closed); otherwise such a join is refused.
    pub allow_takeover: bool,
    /// Conditioning of every remote character's samples (on the server's clock).
    pub conditioning: ConditioningConfig,
}

impl ServerConfig {
    /// Defaults for `scene` on `listen`: certificates in [`default_cert_dir`](crate::tls::default_cert_dir),
    /// a random token, 480 samples/s per client, 16 clients, 32 pending handshakes, no
    /// take-over, freshness window 150 ms.
    pub fn new(scene: PathBuf, listen: SocketAddr) -> Self {
        Self {
            scene,
            listen,
            cert_dir: crate::tls::default_cert_dir(),
            token: None,
            state_every_steps: None,
            max_sample_rate_hz: 480.0,
            max_connections: 16,
            max_pending_handshakes: 32,
            allow_takeover: false,
            conditioning: ConditioningConfig {
                freshness_window_s: 0.15,
                ..ConditioningConfig::default()
            },
        }
    }
}

/// A bound server, ready to [`run`](Server::run).
pub struct Server {
    runtime: tokio::runtime::Runtime,
    endpoint: quinn::Endpoint,
    world: World,
    rebuilds: std::sync::mpsc::Receiver<remote::RebuildRequest>,
    shared: Arc<Shared>,
    end: watch::Sender<Option<(u64, u64)>>,
    token: String,
    fingerprint: String,
    local_addr: SocketAddr,
}

impl std::fmt::Debug for Server {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Server")
            .field("local_addr", &self.local_addr)
            .field("fingerprint", &self.fingerprint)
            .finish_non_exhaustive()
    }
}

/// Datagrams waiting to be sent at most, bytes: a few frames' worth, so a congested link drops
/// the oldest states and samples instead of queueing seconds of them.
const DATAGRAM_SEND_BUFFER: usize = 16 * 1024;

/// The QUIC transport settings both sides use: keep-alives, a short idle timeout (a killed
/// client is noticed within seconds), a short datagram queue, and BBR congestion control,
/// which does not take random loss for congestion the way loss-based controllers do (with
/// Cubic, 10 % loss shrank the window until states stopped flowing).
pub(crate) fn transport_config() -> quinn::TransportConfig {
    let mut transport = quinn::TransportConfig::default();
    transport.datagram_send_buffer_size(DATAGRAM_SEND_BUFFER);
    transport.congestion_controller_factory(Arc::new(quinn::congestion::BbrConfig::default()));
    transport.keep_alive_interval(Some(Duration::from_millis(500)));
    // 3 s always fits a quinn VarInt.
    if let Ok(idle) = quinn::IdleTimeout::try_from(Duration::from_secs(3)) {
        transport.max_idle_timeout(Some(idle));
    }
    transport
}

impl Server {
    /// Loads the scene, builds the world with a network source in place of every
    /// character's own, loads or makes the certificate and binds the endpoint.
    pub fn bind(config: &ServerConfig) -> Result<Self, NetError> {
        if !(config.max_sample_rate_hz.is_finite() && config.max_sample_rate_hz > 0.0) {
            return Err(NetError::BadOption {
                field: "max_sample_rate_hz".into(),
                reason: format!("{} must be > 0", config.max_sample_rate_hz),
            });
        }
        let scene_text = std::fs::read_to_string(&config.scene).map_err(|source| NetError::Io {
            path: config.scene.clone(),
            source,
        })?;
        let scene = Scene::load(&config.scene)?;
        let mut world = World::from_scene(&scene, &RunOptions::default())?;
        let dt = world.dt_s();
        let state_every_steps = config
            .state_every_steps
            .unwrap_or_else(|| ((1.0 / 120.0) / dt).round().clamp(1.0, 1000.0) as u16)
            .max(1);
        if world.objects.len() > MAX_OBJECTS {
            return Err(NetError::BadOption {
                field: "objects".into(),
                reason: format!(
                    "{} objects are more than a session sends (at most {MAX_OBJECTS})",
                    world.objects.len()
                ),
            });
        }
        let mut slots = Vec::with_capacity(world.characters.len());
        for (index, character) in world.characters.iter_mut().enumerate() {
            if character.character.bodies().len() > MAX_SEGMENTS {
                return Err(NetError::BadOption {
                    field: format!("character `{}`", character.name),
                    reason: format!(
                        "{} segments do not fit one state datagram (at most {MAX_SEGMENTS})",
                        character.character.bodies().len()
                    ),
                });
            }
            let counters = Arc::new(Mutex::new(SourceStats::default()));
            let spec = &scene.characters[index];
            let metres_per_unit = if spec.root.is_identity() {
                1.0
            } else {
                let source = scene
                    .resolved_source(index)
                    .unwrap_or_else(|| spec.source.clone());
                open_source(&source, spec.unit_scale)?.metres_per_unit * spec.scale
            };
            let (skeleton, uplink) = swap_in_net_source(
                character,
                config.conditioning,
                spec.unit_scale,
                &counters,
                |s| spec.root.wrap(s, metres_per_unit),
            );
            slots.push(Slot::new(
                character.name.clone(),
                index as u16,
                skeleton,
                uplink,
                counters,
            ));
        }
        let identity = ServerIdentity::load_or_create(&config.cert_dir)?;
        let token = match &config.token {
            Some(t) if !t.is_empty() => t.clone(),
            _ => random_token()?,
        };
        let runtime = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(2)
            .enable_all()
            .build()
            .map_err(|source| NetError::Socket {
                what: "starting the network runtime".into(),
                source,
            })?;
        let mut server_config = identity.quic_server_config()?;
        server_config.transport_config(Arc::new(transport_config()));
        let endpoint = {
            let _guard = runtime.enter();
            quinn::Endpoint::server(server_config, config.listen).map_err(|source| {
                NetError::Socket {
                    what: format!("binding {}", config.listen),
                    source,
                }
            })?
        };
        let local_addr = endpoint.local_addr().map_err(|source| NetError::Socket {
            what: "reading the bound address".into(),
            source,
        })?;
        let (remote, rebuilds) =
            remote::RemoteSkeletons::new(scene.characters.clone(), config.conditioning);
        let (end, end_rx) = watch::channel(None);
        let shared = Arc::new(Shared {
            token: token.clone(),
            scene_text,
            physics_dt_s: dt,
            state_every_steps,
            max_sample_rate_hz: config.max_sample_rate_hz,
            max_connections: config.max_connections.max(1),
            max_pending: config.max_pending_handshakes.max(1),
            allow_takeover: config.allow_takeover,
            slots,
            remote,
            counters: Mutex::new(SessionCounters::default()),
            next_client_id: AtomicU32::new(1),
            connections: AtomicUsize::new(0),
            pending: AtomicUsize::new(0),
            end: end_rx,
        });
        Ok(Self {
            runtime,
            endpoint,
            world,
            rebuilds,
            shared,
            end,
            token,
            fingerprint: identity.fingerprint(),
            local_addr,
        })
    }

    /// The session token clients must present.
    pub fn token(&self) -> &str {
        &self.token
    }

    /// SHA-256 hex of the server certificate.
    pub fn fingerprint(&self) -> &str {
        &self.fingerprint
    }

    /// The address the server listens on.
    pub fn local_addr(&self) -> SocketAddr {
        self.local_addr
    }

    /// Runs the session: accepts clients and steps the simulation in real time for
    /// `seconds` of simulated time, then tells every client the session is over and reports.
    pub fn run(self, seconds: f64) -> Result<ServerReport, NetError> {
        self.run_with_status(seconds, Duration::MAX, |_| {})
    }

    /// [`Server::run`], calling `status` with every character's link figures so far every
    /// `every` of wall-clock time (for a status line).
    pub fn run_with_status(
        self,
        seconds: f64,
        every: Duration,
        mut status: impl FnMut(&[ClientLinkReport]),
    ) -> Result<ServerReport, NetError> {
        if !(seconds.is_finite() && seconds > 0.0) {
            return Err(NetError::BadOption {
                field: "--seconds".into(),
                reason: format!("{seconds} must be a positive number of seconds"),
            });
        }
        let Self {
            runtime,
            endpoint,
            world,
            rebuilds,
            shared,
            end,
            ..
        } = self;
        let accept = {
            let endpoint = endpoint.clone();
            let shared = shared.clone();
            runtime.spawn(async move {
                while let Some(incoming) = endpoint.accept().await {
                    session::admit(incoming, &shared);
                }
            })
        };
        let sim_shared = shared.clone();
        let sim = std::thread::Builder::new()
            .name("kdcap-net-sim".into())
            .spawn(move || {
                let rebuilds = remote::Rebuilds::new(rebuilds);
                simulation::run_simulation(world, rebuilds, &sim_shared, seconds)
            })
            .map_err(|source| NetError::Socket {
                what: "starting the simulation thread".into(),
                source,
            })?;
        let mut last_status = std::time::Instant::now();
        while !sim.is_finished() {
            std::thread::sleep(Duration::from_millis(20));
            if last_status.elapsed() >= every {
                last_status = std::time::Instant::now();
                let links: Vec<ClientLinkReport> = shared
                    .slots
                    .iter()
                    .map(|slot| link_report(slot, lock(&slot.holder).is_some()))
                    .collect();
                status(&links);
            }
        }
        let outcome = sim
            .join()
            .map_err(|_| NetError::Protocol("the simulation thread panicked".into()))?;
        let connected: Vec<bool> = shared
            .slots
            .iter()
            .map(|s| lock(&s.holder).is_some())
            .collect();
        let _ = end.send(Some(outcome.last_step_hash));
        runtime.block_on(async {
            // Let the connections send their end messages, then close.
            tokio::time::sleep(Duration::from_millis(300)).await;
            endpoint.close(0_u32.into(), b"session over");
            let _ = tokio::time::timeout(Duration::from_secs(2), endpoint.wait_idle()).await;
        });
        accept.abort();
        let counters = lock(&shared.counters);
        let clients = shared
            .slots
            .iter()
            .zip(connected)
            .map(|(slot, connected)| link_report(slot, connected))
            .collect();
        let report = ServerReport {
            scene: outcome.report,
            clients,
            refused_joins: counters.refused_joins,
            refusals: counters.refusals.clone(),
            protocol_errors: counters.protocol_errors,
            retries_sent: counters.retries_sent,
            handshakes_refused: counters.handshakes_refused,
            takeovers: counters.takeovers,
            state_every_steps: u64::from(shared.state_every_steps),
            states_sent: outcome.states_sent,
            state_send_errors: outcome.state_send_errors,
            recent_states: outcome.recent_states.into(),
            lag_seconds: outcome.lag_s,
        };
        drop(counters);
        runtime.shutdown_timeout(Duration::from_millis(500));
        Ok(report)
    }
}

/// Puts a network source (wrapped by `wrap`) in place of `character`'s scene source; returns the scene source's
/// skeleton (what the remote samples must be on) and the source's feed. The capture volume
/// is judged in the skeleton's units: `unit_scale` metres per unit, or as detected.
fn swap_in_net_source(
    character: &mut kdcap_scene::DrivenCharacter,
    config: ConditioningConfig,
    unit_scale: Option<f32>,
    counters: &Arc<Mutex<SourceStats>>,
    wrap: impl FnOnce(Box<dyn kdcap_mocap::LiveSource>) -> Box<dyn kdcap_mocap::LiveSource>,
) -> (kdcap_mocap::Skeleton, crate::net_source::UplinkSender) {
    let name = format!("remote:{}", character.name);
    // The world was built on the scene's source; its skeleton is the character's.
    let (empty, _) = NetSource::new(
        name.clone(),
        kdcap_mocap::Skeleton { joints: Vec::new() },
        config,
        counters.clone(),
    );
    let scene_source = character.replace_source(Box::new(empty));
    let skeleton = scene_source.skeleton().clone();
    let config = ConditioningConfig {
        metres_per_unit: unit_scale
            .unwrap_or_else(|| kdcap_mocap::UnitScale::detect(&skeleton).metres_per_unit as f32),
        ..config
    };
    let (source, uplink) = NetSource::new(name, skeleton.clone(), config, counters.clone());
    // The scene's root modifiers (placement, facing, mirror) apply to the remote samples too.
    character.replace_source(wrap(Box::new(source)));
    (skeleton, uplink)
}

fn link_report(slot: &Slot, connected_at_end: bool) -> ClientLinkReport {
    let stats = lock(&slot.stats);
    let source = lock(&slot.source);
    let conditioning = source.conditioning;
    let ms = |v: &[f64], p: f64| percentile(v, p) * 1000.0;
    let rejected_by_conditioning = conditioning.rejected();
    let samples_rejected =
        rejected_by_conditioning + stats.rate_limited + stats.queue_full + stats.wrong_joint_count;
    let seen = stats.lost.saturating_add(stats.samples_received);
    ClientLinkReport {
        character: slot.name.clone(),
        joins: stats.joins,
        reconnects: stats.joins.saturating_sub(1),
        connected_at_end,
        samples_received: stats.samples_received,
        samples_accepted: conditioning.accepted,
        samples_rejected,
        samples_stale: conditioning.stale,
        samples_out_of_order: conditioning.out_of_order + conditioning.duplicate,
        samples_rate_limited: stats.rate_limited,
        samples_dropped_queue_full: stats.queue_full,
        datagrams_malformed: stats.malformed,
        samples_lost: stats.lost,
        // lost ≤ seen: a fraction in [0, 1].
        uplink_loss_fraction: if seen > 0 {
            stats.lost as f64 / seen as f64
        } else {
            0.0
        },
        rtt_ms_p50: ms(&stats.rtts_s, 50.0),
        rtt_ms_p99: ms(&stats.rtts_s, 99.0),
        sample_age_ms_p50: ms(&stats.ages_s, 50.0),
        sample_age_ms_p99: ms(&stats.ages_s, 99.0),
        sample_to_step_ms_p50: ms(&source.step_ages_s, 50.0),
        sample_to_step_ms_p99: ms(&source.step_ages_s, 99.0),
    }
}
