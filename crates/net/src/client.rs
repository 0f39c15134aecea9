//! The client: joins a server, keeps its clock in sync, streams its performer's samples and
//! records the states it receives.

use std::collections::BTreeMap;
use std::net::{Ipv4Addr, Ipv6Addr, SocketAddr};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use kdcap_mocap::{LiveSource, ReceiverAccess, SampleBuffer, Skeleton, monotonic_now_s};
use tokio::sync::mpsc;

use crate::NetError;
use crate::client_source::{ClientSource, SourceClock};
use crate::clock::{ClockEstimator, percentile};
use crate::control::{ControlMessage, Welcome, read_message, write_message};
use crate::datagram::{Datagram, SampleDatagram, decode_datagram};
use crate::pacing::Pacer;
use crate::report::{ClientReport, ReceivedCharacter, StepHash};
use crate::server::session::CLOSE_REPLACED;
use crate::server::session::lock;
use crate::server::transport_config;
use crate::tls::{SERVER_NAME, quic_client_config};

/// Clock probes sent before streaming starts.
const INITIAL_PROBES: u32 = 8;
/// Clock probes while streaming, one per this interval.
const PROBE_INTERVAL: Duration = Duration::from_millis(250);
/// How often the streaming thread polls its source.
const SOURCE_POLL: Duration = Duration::from_micros(500);
/// The rate a receiver's samples are forwarded at unless told (`--source-rate`): a usual
/// mocap and VMC rate.
pub const DEFAULT_RECEIVER_RATE_HZ: f64 = 120.0;

/// Settings of a client.
#[derive(Debug, Clone)]
pub struct ClientConfig {
    /// The server's address.
    pub server: SocketAddr,
    /// The character to play: its name, or its index in the scene.
    pub character: String,
    /// The session token the server printed.
    pub token: String,
    /// The server certificate's SHA-256 (hex) to trust.
    pub fingerprint: String,
    /// What to stream.
    pub source: ClientSource,
    /// Where a `udp:`/`vmc:` source listens and whom it hears (default: loopback only).
    pub receiver_access: ReceiverAccess,
    /// A `udp:`/`vmc:` source's samples are forwarded at this rate at most (the newest
    /// go, older ones in between are superseded); `None`: [`DEFAULT_RECEIVER_RATE_HZ`].
    /// Playback sources run at their own frame rate.
    pub source_rate_hz: Option<f64>,
    /// Wall-clock seconds to stay; `None`: until the server ends the session.
    pub seconds: Option<f64>,
    /// Where to hand the welcome and every state received (a viewer); `None`: only count.
    pub view: Option<ViewFeed>,
}

/// The channels a viewer of the shared scene reads: the welcome once (the scene text and the
/// character), then every state and objects datagram as it arrives.
#[derive(Debug, Clone)]
pub struct ViewFeed {
    /// Receives the welcome.
    pub welcome: std::sync::mpsc::Sender<Welcome>,
    /// Receives every state and objects datagram ([`Datagram::State`],
    /// [`Datagram::Objects`]); dropping its receiver makes the client leave.
    pub states: std::sync::mpsc::Sender<Datagram>,
}

/// What the downlink task counts.
#[derive(Debug, Default)]
struct Downlink {
    states: u64,
    objects: u64,
    malformed: u64,
    reordered: u64,
    /// Per character: first step, newest step, states received.
    per_character: BTreeMap<u16, (u64, u64, u64)>,
    /// Per character: what arrived.
    received: BTreeMap<u16, ReceivedCharacter>,
    last_step: u64,
    last_hash: u64,
}

/// Joins the server in `config`, streams until the seconds are up or the session ends, and
/// reports. Blocks; runs its own small network runtime.
pub fn run_client(config: &ClientConfig) -> Result<ClientReport, NetError> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .enable_all()
        .build()
        .map_err(|source| NetError::Socket {
            what: "starting the network runtime".into(),
            source,
        })?;
    runtime.block_on(session(config))
}

async fn connect(config: &ClientConfig) -> Result<(quinn::Endpoint, quinn::Connection), NetError> {
    let local: SocketAddr = if config.server.is_ipv4() {
        (Ipv4Addr::UNSPECIFIED, 0).into()
    } else {
        (Ipv6Addr::UNSPECIFIED, 0).into()
    };
    let mut endpoint = quinn::Endpoint::client(local).map_err(|source| NetError::Socket {
        what: format!("binding {local}"),
        source,
    })?;
    let mut client_config = quic_client_config(&config.fingerprint)?;
    client_config.transport_config(Arc::new(transport_config()));
    endpoint.set_default_client_config(client_config);
    let connecting = endpoint
        .connect(config.server, SERVER_NAME)
        .map_err(|e| NetError::Connection(format!("{}: {e}", config.server)))?;
    let connection = tokio::time::timeout(Duration::from_secs(10), connecting)
        .await
        .map_err(|_| NetError::Connection(format!("{}: no answer within 10 s", config.server)))?
        .map_err(|e| NetError::Connection(format!("{}: {e}", config.server)))?;
    Ok((endpoint, connection))
}

async fn join(
    config: &ClientConfig,
    skeleton: Option<Skeleton>,
    send: &mut quinn::SendStream,
    recv: &mut quinn::RecvStream,
) -> Result<Welcome, NetError> {
    let join = ControlMessage::Join {
        token: config.token.clone(),
        character: config.character.clone(),
        skeleton,
    };
    write_message(send, &join).await?;
    match read_message(recv).await? {
        Some(ControlMessage::Welcome(w)) => Ok(w),
        Some(ControlMessage::Refused { reason }) => Err(NetError::Refused(reason)),
        Some(other) => Err(NetError::Protocol(format!(
            "expected a welcome, got {other:?}"
        ))),
        None => Err(NetError::Protocol("the server closed the stream".into())),
    }
}

/// Sends probes until `INITIAL_PROBES` pongs came back (answering the server's pings).
async fn initial_sync(
    send: &mut quinn::SendStream,
    recv: &mut quinn::RecvStream,
    estimator: &mut ClockEstimator,
) -> Result<(), NetError> {
    for id in 0..INITIAL_PROBES {
        write_message(
            send,
            &ControlMessage::Ping {
                id,
                sent_s: monotonic_now_s(),
            },
        )
        .await?;
        loop {
            match read_message(recv).await? {
                Some(ControlMessage::Pong {
                    ping_sent_s,
                    received_s,
                    replied_s,
                    ..
                }) => {
                    estimator.add(ping_sent_s, received_s, replied_s, monotonic_now_s());
                    break;
                }
                Some(ControlMessage::Ping { id, sent_s }) => {
                    answer_ping(send, id, sent_s).await?;
                }
                Some(other) => {
                    return Err(NetError::Protocol(format!(
                        "expected a pong, got {other:?}"
                    )));
                }
                None => return Err(NetError::Protocol("the server closed the stream".into())),
            }
        }
    }
    Ok(())
}

async fn answer_ping(send: &mut quinn::SendStream, id: u32, sent_s: f64) -> Result<(), NetError> {
    let received_s = monotonic_now_s();
    let pong = ControlMessage::Pong {
        id,
        ping_sent_s: sent_s,
        received_s,
        replied_s: monotonic_now_s(),
    };
    write_message(send, &pong).await
}

async fn session(config: &ClientConfig) -> Result<ClientReport, NetError> {
    let rate_hz = config.source_rate_hz.unwrap_or(DEFAULT_RECEIVER_RATE_HZ);
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(NetError::BadOption {
            field: "--source-rate".into(),
            reason: format!("{rate_hz} must be a positive number of samples per second"),
        });
    }
    let started_s = monotonic_now_s();
    // A clip or script brings its own skeleton, which the server builds the character on.
    let playback = config.source.open_playback()?;
    let (endpoint, connection) = connect(config).await?;
    let (mut send, mut recv) = connection
        .open_bi()
        .await
        .map_err(|e| NetError::Connection(e.to_string()))?;
    let skeleton = playback.as_ref().map(|p| p.skeleton().clone());
    let welcome = join(config, skeleton, &mut send, &mut recv).await?;
    tracing::info!(character = %welcome.character_name, client_id = welcome.client_id, "joined");
    let states_feed = config.view.as_ref().map(|view| {
        // A viewer that went away does not stop the session.
        let _ = view.welcome.send(welcome.clone());
        view.states.clone()
    });
    let (source, clock) = config.source.open(
        playback,
        &welcome.skeleton,
        monotonic_now_s(),
        &config.receiver_access,
    )?;
    let mut estimator = ClockEstimator::default();
    initial_sync(&mut send, &mut recv, &mut estimator).await?;
    let offset = Arc::new(Mutex::new(estimator.offset_s().unwrap_or(0.0)));
    let stop = Arc::new(AtomicBool::new(false));
    let sent = Arc::new(AtomicU64::new(0));
    let unsent = Arc::new(AtomicU64::new(0));
    let paced = Arc::new(AtomicU64::new(0));
    let streamer = {
        let stream = Streamer {
            connection: connection.clone(),
            client_id: welcome.client_id,
            offset: offset.clone(),
            stop: stop.clone(),
            sent: sent.clone(),
            unsent: unsent.clone(),
            paced: paced.clone(),
            pacer: config
                .source
                .is_receiver()
                .then(|| Pacer::new(rate_hz, monotonic_now_s())),
        };
        std::thread::Builder::new()
            .name("kdcap-net-stream".into())
            .spawn(move || stream.run(source, clock))
            .map_err(|source| NetError::Socket {
                what: "starting the streaming thread".into(),
                source,
            })?
    };
    let downlink = Arc::new(Mutex::new(Downlink::default()));
    let receiver = tokio::spawn(receive_states(
        connection.clone(),
        downlink.clone(),
        states_feed,
    ));
    let ended = control_loop(config, &mut send, recv, &mut estimator, &offset, started_s).await;
    let close_reason = connection.close_reason();
    stop.store(true, Ordering::Relaxed);
    let _ = streamer.join();
    receiver.abort();
    connection.close(0_u32.into(), b"client done");
    let _ = tokio::time::timeout(Duration::from_secs(1), endpoint.wait_idle()).await;
    let (end_reason, session_end) = match (ended, close_reason) {
        (Ended::Replaced(reason), _) => return Err(NetError::Replaced(reason)),
        // Replaced, though the message did not arrive before the close.
        (_, Some(quinn::ConnectionError::ApplicationClosed(close)))
            if close.error_code == CLOSE_REPLACED.into() =>
        {
            return Err(NetError::Replaced(
                String::from_utf8_lossy(&close.reason).into_owned(),
            ));
        }
        // Closed here before the session ended: the viewer went away (see `receive_states`).
        (Ended::Over(_, session_end), Some(quinn::ConnectionError::LocallyClosed)) => {
            ("viewer closed".to_owned(), session_end)
        }
        (Ended::Over(reason, session_end), _) => (reason, session_end),
    };
    let wall_seconds = monotonic_now_s() - started_s;
    let down = lock(&downlink);
    let every = u64::from(welcome.state_every_steps.max(1));
    let states_lost: u64 = down
        .per_character
        .values()
        .map(|&(first, newest, got)| ((newest - first) / every + 1).saturating_sub(got))
        .sum();
    let seen = states_lost + down.states;
    let ms = |p: f64| percentile(estimator.rtts_s(), p) * 1000.0;
    Ok(ClientReport {
        character: welcome.character_name,
        client_id: welcome.client_id,
        samples_sent: sent.load(Ordering::Relaxed),
        samples_unsent: unsent.load(Ordering::Relaxed),
        samples_superseded: paced.load(Ordering::Relaxed),
        states_received: down.states,
        objects_received: down.objects,
        datagrams_malformed: down.malformed,
        states_lost,
        downlink_loss_fraction: if seen > 0 {
            states_lost as f64 / seen as f64
        } else {
            0.0
        },
        states_reordered: down.reordered,
        last_state_step: down.last_step,
        last_state_hash: format!("{:016x}", down.last_hash),
        state_rate_hz: if wall_seconds > 0.0 {
            down.states as f64 / wall_seconds
        } else {
            0.0
        },
        characters: down.received.values().cloned().collect(),
        session_end,
        rtt_ms_p50: ms(50.0),
        rtt_ms_p99: ms(99.0),
        clock_offset_s: estimator.offset_s().unwrap_or(0.0),
        wall_seconds,
        end_reason,
    })
}

/// How a client's session ended.
enum Ended {
    /// Why, and the server's end-of-session step and hash when it sent them.
    Over(String, Option<StepHash>),
    /// Another join took the character over; the server's reason.
    Replaced(String),
}

/// Probes the clock, answers the server's pings, waits for the end; says how it ended.
async fn control_loop(
    config: &ClientConfig,
    send: &mut quinn::SendStream,
    mut recv: quinn::RecvStream,
    estimator: &mut ClockEstimator,
    offset: &Mutex<f64>,
    started_s: f64,
) -> Ended {
    let (tx, mut rx) = mpsc::channel(64);
    let reader = tokio::spawn(async move {
        loop {
            let message = read_message(&mut recv).await;
            let stop = !matches!(message, Ok(Some(_)));
            if tx.send(message).await.is_err() || stop {
                break;
            }
        }
    });
    let deadline = config.seconds.map_or(Duration::MAX, |s| {
        Duration::from_secs_f64((s - (monotonic_now_s() - started_s)).max(0.0))
    });
    let sleep = tokio::time::sleep(deadline.min(Duration::from_hours(24 * 365)));
    tokio::pin!(sleep);
    let mut ticker = tokio::time::interval(PROBE_INTERVAL);
    let mut id = INITIAL_PROBES;
    let mut session_end = None;
    let reason = loop {
        tokio::select! {
            message = rx.recv() => match message {
                Some(Ok(Some(ControlMessage::Ping { id, sent_s }))) => {
                    if let Err(err) = answer_ping(send, id, sent_s).await {
                        break err.to_string();
                    }
                }
                Some(Ok(Some(ControlMessage::Pong { ping_sent_s, received_s, replied_s, .. }))) => {
                    estimator.add(ping_sent_s, received_s, replied_s, monotonic_now_s());
                    if let Some(o) = estimator.offset_s() {
                        *lock(offset) = o;
                    }
                }
                Some(Ok(Some(ControlMessage::Replaced { reason }))) => {
                    reader.abort();
                    return Ended::Replaced(reason);
                }
                Some(Ok(Some(ControlMessage::End { step, state_hash }))) => {
                    session_end = Some(StepHash { step, state_hash: format!("{state_hash:016x}") });
                    break "server ended the session".to_owned();
                }
                Some(Ok(Some(other))) => {
                    tracing::warn!(?other, "unexpected control message");
                }
                Some(Ok(None)) | None => break "the server closed the control stream".to_owned(),
                Some(Err(err)) => break err.to_string(),
            },
            _ = ticker.tick() => {
                id = id.wrapping_add(1);
                let ping = ControlMessage::Ping { id, sent_s: monotonic_now_s() };
                if let Err(err) = write_message(send, &ping).await {
                    break err.to_string();
                }
            }
            () = &mut sleep => {
                let leave = ControlMessage::Leave { reason: "seconds elapsed".into() };
                let _ = write_message(send, &leave).await;
                let _ = send.finish();
                break "seconds elapsed".to_owned();
            }
        }
    };
    reader.abort();
    Ended::Over(reason, session_end)
}

async fn receive_states(
    connection: quinn::Connection,
    downlink: Arc<Mutex<Downlink>>,
    feed: Option<std::sync::mpsc::Sender<Datagram>>,
) {
    while let Ok(bytes) = connection.read_datagram().await {
        let mut d = lock(&downlink);
        let state = match decode_datagram(&bytes) {
            Ok(Datagram::State(state)) => state,
            Ok(Datagram::Objects(objects)) => {
                d.objects += 1;
                if let Some(feed) = &feed
                    && feed.send(Datagram::Objects(objects)).is_err()
                {
                    drop(d);
                    connection.close(0_u32.into(), b"viewer closed");
                    return;
                }
                continue;
            }
            Ok(Datagram::Sample(_)) | Err(_) => {
                d.malformed += 1;
                continue;
            }
        };
        d.states += 1;
        let entry = d
            .per_character
            .entry(state.character)
            .or_insert((state.step, state.step, 0));
        let reordered = state.step < entry.1;
        entry.0 = entry.0.min(state.step);
        entry.1 = entry.1.max(state.step);
        entry.2 += 1;
        d.reordered += u64::from(reordered);
        let root = state
            .segments
            .first()
            .map_or([0.0; 3], |s| s.origin_m.to_array());
        let finite = state
            .segments
            .iter()
            .all(|s| s.origin_m.is_finite() && s.rotation.is_finite())
            && state.time_s.is_finite();
        let seen = d
            .received
            .entry(state.character)
            .or_insert(ReceivedCharacter {
                index: state.character,
                first_root_m: root,
                all_finite: true,
                ..ReceivedCharacter::default()
            });
        seen.states += 1;
        seen.all_finite &= finite;
        if !reordered {
            seen.last_root_m = root;
        }
        if state.step >= d.last_step {
            d.last_step = state.step;
            d.last_hash = state.state_hash;
        }
        if let Some(feed) = &feed
            && feed.send(Datagram::State(state)).is_err()
        {
            // The viewer was closed: leave the session.
            drop(d);
            connection.close(0_u32.into(), b"viewer closed");
            return;
        }
    }
}

/// The streaming thread: polls the source, stamps each sample on the server's clock, sends it.
struct Streamer {
    connection: quinn::Connection,
    client_id: u32,
    offset: Arc<Mutex<f64>>,
    stop: Arc<AtomicBool>,
    sent: Arc<AtomicU64>,
    unsent: Arc<AtomicU64>,
    /// Samples superseded by newer ones before they could go (pacing).
    paced: Arc<AtomicU64>,
    /// Paces a receiver's samples to the source's rate; `None` for playback.
    pacer: Option<Pacer>,
}

impl Streamer {
    fn run(mut self, mut source: Box<dyn LiveSource>, clock: SourceClock) {
        let mut samples = SampleBuffer::new();
        let mut datagram = SampleDatagram {
            client_id: self.client_id,
            ..SampleDatagram::default()
        };
        let mut bytes = Vec::new();
        let mut sequence = 0_u64;
        while !self.stop.load(Ordering::Relaxed) {
            let now = monotonic_now_s();
            let (poll_s, to_local) = match clock {
                SourceClock::SinceStart(start) => (now - start, start),
                SourceClock::Monotonic => (now, 0.0),
            };
            samples.clear();
            source.poll(poll_s, &mut samples);
            let offset = *lock(&self.offset);
            let allowed = self
                .pacer
                .as_mut()
                .map_or(samples.len(), |p| p.allow(samples.len(), now));
            let superseded = samples.len() - allowed;
            self.paced.fetch_add(superseded as u64, Ordering::Relaxed);
            for sample in samples.iter().skip(superseded) {
                let Some(&root) = sample.pose.translations.first() else {
                    continue;
                };
                datagram.sequence = sequence;
                sequence += 1;
                datagram.capture_time_s = sample.capture_time_s + to_local + offset;
                datagram.root_translation = root;
                datagram.rotations.clone_from(&sample.pose.rotations);
                let ok = datagram.encode_into(&mut bytes).is_ok()
                    && self
                        .connection
                        .send_datagram(bytes::Bytes::copy_from_slice(&bytes))
                        .is_ok();
                let counter = if ok { &self.sent } else { &self.unsent };
                counter.fetch_add(1, Ordering::Relaxed);
            }
            std::thread::sleep(SOURCE_POLL);
        }
    }
}
