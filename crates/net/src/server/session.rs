//! The session's shared state on the server: one slot per character (who holds it, its
//! uplink, its counters) and the handling of one QUIC connection from join to leave.

use std::sync::atomic::{AtomicU32, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};
use std::time::Duration;

use kdcap_mocap::{Pose, Sample, Skeleton, monotonic_now_s};
use tokio::sync::{mpsc, oneshot, watch};

use crate::clock::ClockEstimator;
use crate::control::{ControlMessage, Welcome, read_message, write_message};
use crate::datagram::{Datagram, SampleDatagram, decode_datagram};
use crate::net_source::{SourceStats, Uplink, UplinkSender};

/// How long a new connection has to open its control stream and join, seconds.
const JOIN_TIMEOUT: Duration = Duration::from_secs(5);
/// How often the server pings each client for its round trip.
const PING_INTERVAL: Duration = Duration::from_millis(200);
/// Samples allowed in a burst above the rate limit.
const RATE_BURST: f64 = 32.0;
/// Refusal reasons kept for the report.
const MAX_REFUSALS_KEPT: usize = 100;
/// Sample ages kept per character for the percentiles.
const MAX_AGES_KEPT: usize = 200_000;

pub(crate) fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

/// The counters of one character's link, over all its connections.
#[derive(Debug, Default)]
pub(crate) struct LinkStats {
    pub(crate) joins: u64,
    pub(crate) samples_received: u64,
    pub(crate) rate_limited: u64,
    pub(crate) queue_full: u64,
    pub(crate) malformed: u64,
    pub(crate) wrong_joint_count: u64,
    pub(crate) lost: u64,
    pub(crate) rtts_s: Vec<f64>,
    pub(crate) ages_s: Vec<f64>,
}

/// Who holds a character now.
#[derive(Debug)]
pub(crate) struct Holder {
    pub(crate) client_id: u32,
    pub(crate) connection: quinn::Connection,
    /// Tells the holder's connection task why it was replaced (take-over allowed).
    replaced: oneshot::Sender<String>,
}

/// What a character's samples must be on and where they go: replaced when a client joins
/// with another skeleton (the simulation then rebuilds the character on it).
#[derive(Debug)]
pub(crate) struct Link {
    pub(crate) skeleton: Skeleton,
    pub(crate) skeleton_id: u32,
    rest: Pose,
    uplink: UplinkSender,
}

impl Link {
    pub(crate) fn new(skeleton: Skeleton, uplink: UplinkSender) -> Self {
        Self {
            skeleton_id: kdcap_mocap::udp::packet::skeleton_id(&skeleton),
            rest: Pose::rest(&skeleton),
            skeleton,
            uplink,
        }
    }
}

/// One character of the scene, as the network sees it.
#[derive(Debug)]
pub(crate) struct Slot {
    pub(crate) name: String,
    pub(crate) index: u16,
    pub(crate) link: Mutex<Link>,
    pub(crate) holder: Mutex<Option<Holder>>,
    pub(crate) stats: Mutex<LinkStats>,
    /// Written by the character's [`NetSource`](crate::NetSource) after every poll.
    pub(crate) source: Arc<Mutex<SourceStats>>,
}

impl Slot {
    pub(crate) fn new(
        name: String,
        index: u16,
        skeleton: Skeleton,
        uplink: UplinkSender,
        source: Arc<Mutex<SourceStats>>,
    ) -> Self {
        Self {
            name,
            index,
            link: Mutex::new(Link::new(skeleton, uplink)),
            holder: Mutex::new(None),
            stats: Mutex::new(LinkStats::default()),
            source,
        }
    }
}

/// Session-wide counters.
#[derive(Debug, Default)]
pub(crate) struct SessionCounters {
    pub(crate) refused_joins: u64,
    pub(crate) refusals: Vec<String>,
    pub(crate) protocol_errors: u64,
    /// Connection attempts answered with a QUIC Retry (address not yet validated).
    pub(crate) retries_sent: u64,
    /// Validated connection attempts refused because [`Shared::max_pending`] handshakes and
    /// joins were already under way.
    pub(crate) handshakes_refused: u64,
    /// Joins that took a played character over (`allow_takeover`).
    pub(crate) takeovers: u64,
}

/// What every connection task shares.
#[derive(Debug)]
pub(crate) struct Shared {
    pub(crate) token: String,
    pub(crate) scene_text: String,
    pub(crate) physics_dt_s: f64,
    pub(crate) state_every_steps: u16,
    pub(crate) max_sample_rate_hz: f64,
    /// Joined clients at once at most (`--max-clients`).
    pub(crate) max_connections: usize,
    /// Connections between their first packet and an accepted join at once at most.
    pub(crate) max_pending: usize,
    /// Whether a join may take a played character over (else it is refused).
    pub(crate) allow_takeover: bool,
    pub(crate) slots: Vec<Slot>,
    /// Builds the sources of joining clients' own skeletons and asks the simulation to
    /// rebuild their characters on them.
    pub(crate) remote: crate::server::remote::RemoteSkeletons,
    pub(crate) counters: Mutex<SessionCounters>,
    pub(crate) next_client_id: AtomicU32,
    /// Joined clients now.
    pub(crate) connections: AtomicUsize,
    /// Handshakes and joins under way now.
    pub(crate) pending: AtomicUsize,
    /// Set to `Some((step, hash))` when the session ends.
    pub(crate) end: watch::Receiver<Option<(u64, u64)>>,
}

impl Shared {
    fn refuse_reason(&self, reason: String) -> String {
        tracing::warn!(%reason, "join refused");
        let mut c = lock(&self.counters);
        c.refused_joins += 1;
        if c.refusals.len() < MAX_REFUSALS_KEPT {
            c.refusals.push(reason.clone());
        }
        reason
    }

    /// The slot a join asks for, or why not.
    fn check_join(&self, token: &str, character: &str) -> Result<&Slot, String> {
        if token.is_empty() {
            return Err("no token given (pass the token the server printed)".into());
        }
        if !constant_time_eq(token.as_bytes(), self.token.as_bytes()) {
            return Err("wrong token".into());
        }
        let by_index = character
            .parse::<usize>()
            .ok()
            .and_then(|i| self.slots.get(i));
        by_index
            .or_else(|| self.slots.iter().find(|s| s.name == character))
            .ok_or_else(|| {
                let names: Vec<&str> = self.slots.iter().map(|s| s.name.as_str()).collect();
                format!(
                    "the scene has no character `{character}` (it has {})",
                    names.join(", ")
                )
            })
    }
}

fn constant_time_eq(a: &[u8], b: &[u8]) -> bool {
    a.len() == b.len() && a.iter().zip(b).fold(0_u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

/// One of a bounded number of places (pending handshakes, joined clients), freed when dropped.
struct Seat<'a>(&'a AtomicUsize);

impl<'a> Seat<'a> {
    /// A seat of `count`, unless `limit` are taken.
    fn take(count: &'a AtomicUsize, limit: usize) -> Option<Self> {
        if count.fetch_add(1, Ordering::SeqCst) >= limit {
            count.fetch_sub(1, Ordering::SeqCst);
            return None;
        }
        Some(Self(count))
    }
}

impl Drop for Seat<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

/// What to do with a new connection attempt: an address not yet validated gets a QUIC Retry
/// (stateless: a forged or spoofed Initial costs the server one small packet and no state);
/// a validated one is handled on its own task.
pub(crate) fn admit(incoming: quinn::Incoming, shared: &Arc<Shared>) {
    if !incoming.remote_address_validated() {
        if incoming.may_retry() && incoming.retry().is_ok() {
            lock(&shared.counters).retries_sent += 1;
        }
        return;
    }
    tokio::spawn(handle_incoming(incoming, shared.clone()));
}

/// Handles one validated connection: handshake, join (or refusal), then samples in and clock
/// probes both ways until the client leaves, the connection drops or the session ends. Until
/// its join is accepted it holds one of [`Shared::max_pending`] seats; after, one of
/// [`Shared::max_connections`] — so connections that never join cannot use up the clients'.
async fn handle_incoming(incoming: quinn::Incoming, shared: Arc<Shared>) {
    let remote = incoming.remote_address();
    let Some(pending) = Seat::take(&shared.pending, shared.max_pending) else {
        lock(&shared.counters).handshakes_refused += 1;
        tracing::warn!(%remote, "handshake refused: too many under way");
        incoming.refuse();
        return;
    };
    let connection = match incoming.await {
        Ok(c) => c,
        Err(err) => {
            tracing::info!(%remote, %err, "handshake failed");
            return;
        }
    };
    let Ok(Ok((mut send, mut recv))) =
        tokio::time::timeout(JOIN_TIMEOUT, connection.accept_bi()).await
    else {
        lock(&shared.counters).protocol_errors += 1;
        connection.close(1_u32.into(), b"no control stream");
        return;
    };
    let join = tokio::time::timeout(JOIN_TIMEOUT, read_message(&mut recv)).await;
    let (token, character, skeleton) = match join {
        Ok(Ok(Some(ControlMessage::Join {
            token,
            character,
            skeleton,
        }))) => (token, character, skeleton),
        other => {
            // Not a join (or not in time, or not our protocol version): refuse with why.
            let reason = match other {
                Err(_) => "no join within 5 s".to_owned(),
                Ok(Err(err)) => format!("not a valid join: {err}"),
                Ok(Ok(m)) => format!("expected a join, got {m:?}"),
            };
            let reason = shared.refuse_reason(format!("{remote}: {reason}"));
            refuse(&connection, &mut send, reason).await;
            return;
        }
    };
    let slot = match shared.check_join(&token, &character) {
        Ok(slot) => slot,
        Err(reason) => {
            let reason = shared.refuse_reason(format!("{remote}: {reason}"));
            refuse(&connection, &mut send, reason).await;
            return;
        }
    };
    let Some(_joined) = Seat::take(&shared.connections, shared.max_connections) else {
        let reason = shared.refuse_reason(format!(
            "{remote}: too many clients ({} at most; kdcap serve --max-clients)",
            shared.max_connections
        ));
        refuse(&connection, &mut send, reason).await;
        return;
    };
    drop(pending);
    let client_id = shared.next_client_id.fetch_add(1, Ordering::SeqCst);
    let replaced = match claim(&shared, slot, client_id, &connection, skeleton) {
        Ok(replaced) => replaced,
        Err(reason) => {
            let reason = shared.refuse_reason(format!("{remote}: {reason}"));
            refuse(&connection, &mut send, reason).await;
            return;
        }
    };
    let (skeleton, skeleton_id) = {
        let link = lock(&slot.link);
        (link.skeleton.clone(), link.skeleton_id)
    };
    let welcome = ControlMessage::Welcome(Welcome {
        client_id,
        character: slot.index,
        character_name: slot.name.clone(),
        scene_text: shared.scene_text.clone(),
        skeleton,
        skeleton_id,
        physics_dt_s: shared.physics_dt_s,
        state_every_steps: shared.state_every_steps,
    });
    if let Err(err) = write_message(&mut send, &welcome).await {
        tracing::info!(%remote, %err, "client left before its welcome");
        release(slot, client_id);
        return;
    }
    tracing::info!(%remote, client_id, character = %slot.name, "client joined");
    let datagrams = tokio::spawn(receive_samples(
        shared.clone(),
        slot.index as usize,
        client_id,
        connection.clone(),
    ));
    control_loop(&shared, slot, &connection, send, recv, replaced).await;
    datagrams.abort();
    release(slot, client_id);
}

/// Frees `slot` if `client_id` still holds it.
fn release(slot: &Slot, client_id: u32) {
    let mut holder = lock(&slot.holder);
    if holder.as_ref().is_some_and(|h| h.client_id == client_id) {
        *holder = None;
        tracing::info!(client_id, character = %slot.name, "client gone; the character holds its last pose");
    }
}

async fn refuse(connection: &quinn::Connection, send: &mut quinn::SendStream, reason: String) {
    let refusal = ControlMessage::Refused { reason };
    if write_message(send, &refusal).await.is_ok() {
        let _ = send.finish();
        // Give the refusal time to arrive before the close overtakes it.
        let _ = tokio::time::timeout(Duration::from_secs(1), send.stopped()).await;
    }
    connection.close(2_u32.into(), b"join refused");
}

/// The QUIC close code of a connection whose character was taken over.
pub(crate) const CLOSE_REPLACED: u32 = 3;

/// Gives `slot` to the new client, or says why not: a played character is refused unless
/// take-over is allowed, and then its holder is told why it is replaced; a skeleton the
/// character cannot be built on is refused. The source restarts its numbering, or, when the
/// client brings another skeleton than the character's, a new source on it takes over and
/// the simulation rebuilds the character on it. Returns what tells this client, in turn,
/// that it was replaced.
fn claim(
    shared: &Shared,
    slot: &Slot,
    client_id: u32,
    connection: &quinn::Connection,
    skeleton: Option<Skeleton>,
) -> Result<oneshot::Receiver<String>, String> {
    let mut holder = lock(&slot.holder);
    if let Some(current) = holder.as_ref()
        && !shared.allow_takeover
    {
        return Err(format!(
            "character `{}` is already played (by client {} from {}); the server refuses take-over unless started with --allow-takeover",
            slot.name,
            current.client_id,
            current.connection.remote_address()
        ));
    }
    let new_skeleton = skeleton.filter(|s| *s != lock(&slot.link).skeleton);
    let rebuild = new_skeleton
        .map(|s| shared.remote.rebuild(slot, s))
        .transpose()?;
    let (replaced, replaced_rx) = oneshot::channel();
    let previous = holder.replace(Holder {
        client_id,
        connection: connection.clone(),
        replaced,
    });
    drop(holder);
    if let Some(previous) = previous {
        tracing::info!(character = %slot.name, old = previous.client_id, new = client_id, "character taken over");
        lock(&shared.counters).takeovers += 1;
        let reason = format!(
            "character `{}` taken over by a new join (client {client_id} from {})",
            slot.name,
            connection.remote_address()
        );
        // Gone already: close it here.
        if previous.replaced.send(reason).is_err() {
            previous
                .connection
                .close(CLOSE_REPLACED.into(), b"character taken over by a new join");
        }
    }
    match rebuild {
        Some((link, request)) => {
            *lock(&slot.link) = link;
            shared.remote.send(request);
        }
        None => {
            lock(&slot.link).uplink.offer(Uplink::Restart);
        }
    }
    lock(&slot.stats).joins += 1;
    Ok(replaced_rx)
}

/// Answers pings, pings the client, forwards the end of the session or why the client was
/// replaced.
async fn control_loop(
    shared: &Shared,
    slot: &Slot,
    connection: &quinn::Connection,
    mut send: quinn::SendStream,
    mut recv: quinn::RecvStream,
    mut replaced: oneshot::Receiver<String>,
) {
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
    let mut end = shared.end.clone();
    let mut ticker = tokio::time::interval(PING_INTERVAL);
    let mut estimator = ClockEstimator::default();
    let mut ping_id = 0_u32;
    loop {
        tokio::select! {
            message = rx.recv() => match message {
                Some(Ok(Some(ControlMessage::Ping { id, sent_s }))) => {
                    let received_s = monotonic_now_s();
                    let pong = ControlMessage::Pong { id, ping_sent_s: sent_s, received_s, replied_s: monotonic_now_s() };
                    if write_message(&mut send, &pong).await.is_err() { break; }
                }
                Some(Ok(Some(ControlMessage::Pong { ping_sent_s, received_s, replied_s, .. }))) => {
                    estimator.add(ping_sent_s, received_s, replied_s, monotonic_now_s());
                    if let Some(&rtt) = estimator.rtts_s().last() {
                        lock(&slot.stats).rtts_s.push(rtt);
                    }
                }
                Some(Ok(Some(ControlMessage::Leave { reason }))) => {
                    tracing::info!(character = %slot.name, %reason, "client left");
                    break;
                }
                Some(Ok(Some(other))) => {
                    tracing::warn!(character = %slot.name, ?other, "unexpected control message");
                    lock(&shared.counters).protocol_errors += 1;
                }
                Some(Ok(None)) | None => break,
                Some(Err(err)) => {
                    tracing::info!(character = %slot.name, %err, "control stream ended");
                    break;
                }
            },
            _ = ticker.tick() => {
                ping_id = ping_id.wrapping_add(1);
                let ping = ControlMessage::Ping { id: ping_id, sent_s: monotonic_now_s() };
                if write_message(&mut send, &ping).await.is_err() { break; }
            }
            Ok(reason) = &mut replaced => {
                let _ = write_message(&mut send, &ControlMessage::Replaced { reason }).await;
                let _ = send.finish();
                let _ = tokio::time::timeout(Duration::from_secs(1), send.stopped()).await;
                connection.close(CLOSE_REPLACED.into(), b"character taken over by a new join");
                break;
            }
            changed = end.changed() => {
                let ended = *end.borrow();
                if let (Ok(()), Some((step, state_hash))) = (changed, ended) {
                    let _ = write_message(&mut send, &ControlMessage::End { step, state_hash }).await;
                    let _ = send.finish();
                    let _ = tokio::time::timeout(Duration::from_secs(1), send.stopped()).await;
                }
                connection.close(0_u32.into(), b"session over");
                break;
            }
        }
    }
    reader.abort();
}

/// A token bucket: `rate` per second, up to `burst` at once.
struct RateLimit {
    rate: f64,
    tokens: f64,
    last_s: f64,
}

impl RateLimit {
    fn allow(&mut self, now_s: f64) -> bool {
        self.tokens = (self.tokens + (now_s - self.last_s) * self.rate).min(RATE_BURST);
        self.last_s = now_s;
        if self.tokens >= 1.0 {
            self.tokens -= 1.0;
            true
        } else {
            false
        }
    }
}

/// A sequence number further than this from the span seen so far starts a new span (a sender
/// that restarted its numbering, or a forged number) instead of counting the gap as lost:
/// about 36 minutes at 480 samples/s.
const MAX_SEQUENCE_JUMP: u64 = 1 << 20;

/// Sequence range seen on one connection, for the loss count.
#[derive(Debug, Default)]
struct SequenceSpan {
    first: Option<u64>,
    newest: u64,
    received: u64,
    /// Lost in the spans before this one.
    lost_before: u64,
}

impl SequenceSpan {
    fn note(&mut self, sequence: u64) {
        match self.first {
            Some(first)
                if (first..=self.newest).contains(&sequence)
                    || sequence.abs_diff(first).min(sequence.abs_diff(self.newest))
                        <= MAX_SEQUENCE_JUMP =>
            {
                self.first = Some(first.min(sequence));
                self.newest = self.newest.max(sequence);
                self.received = self.received.saturating_add(1);
            }
            _ => {
                self.lost_before = self.lost_before.saturating_add(self.span_lost());
                *self = Self {
                    first: Some(sequence),
                    newest: sequence,
                    received: 1,
                    lost_before: self.lost_before,
                };
            }
        }
    }

    fn span_lost(&self) -> u64 {
        self.first.map_or(0, |first| {
            (self.newest - first)
                .saturating_add(1)
                .saturating_sub(self.received)
        })
    }

    fn lost(&self) -> u64 {
        self.lost_before.saturating_add(self.span_lost())
    }
}

async fn receive_samples(
    shared: Arc<Shared>,
    slot_index: usize,
    client_id: u32,
    connection: quinn::Connection,
) {
    let Some(slot) = shared.slots.get(slot_index) else {
        return;
    };
    let mut limit = RateLimit {
        rate: shared.max_sample_rate_hz,
        tokens: RATE_BURST,
        last_s: monotonic_now_s(),
    };
    let mut span = SequenceSpan::default();
    let mut counted_lost = 0;
    while let Ok(bytes) = connection.read_datagram().await {
        let now_s = monotonic_now_s();
        let decoded = decode_datagram(&bytes);
        let mut stats = lock(&slot.stats);
        let sample = match decoded {
            Ok(Datagram::Sample(s)) if s.client_id == client_id => s,
            other => {
                stats.malformed += 1;
                if let Err(err) = other {
                    tracing::debug!(character = %slot.name, %err, "malformed datagram dropped");
                }
                continue;
            }
        };
        stats.samples_received += 1;
        span.note(sample.sequence);
        let lost = span.lost();
        // Late arrivals fill gaps: the connection's share is replaced, not added to.
        stats.lost = stats.lost.saturating_sub(counted_lost).saturating_add(lost);
        counted_lost = lost;
        if !limit.allow(now_s) {
            stats.rate_limited += 1;
            continue;
        }
        let age = now_s - sample.capture_time_s;
        if age.is_finite() && stats.ages_s.len() < MAX_AGES_KEPT {
            stats.ages_s.push(age);
        }
        let link = lock(&slot.link);
        let Some(sample) = to_sample(&link, &sample) else {
            stats.wrong_joint_count += 1;
            continue;
        };
        if !link.uplink.offer(Uplink::Sample(sample)) {
            stats.queue_full += 1;
        }
    }
}

/// The datagram's pose on the character's skeleton (other joints' translations from its
/// offsets); `None` when the joint count differs.
fn to_sample(link: &Link, datagram: &SampleDatagram) -> Option<Sample> {
    if datagram.rotations.len() != link.rest.rotations.len() {
        return None;
    }
    let mut pose = link.rest.clone();
    pose.translations[0] = datagram.root_translation;
    pose.rotations.copy_from_slice(&datagram.rotations);
    Some(Sample {
        sequence: datagram.sequence,
        capture_time_s: datagram.capture_time_s,
        pose,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn span_of(sequences: &[u64]) -> SequenceSpan {
        let mut span = SequenceSpan::default();
        for &s in sequences {
            span.note(s);
        }
        span
    }

    #[test]
    fn gaps_are_lost_and_late_arrivals_fill_them() {
        assert_eq!(span_of(&[5, 6, 9]).lost(), 2);
        assert_eq!(span_of(&[5, 6, 9, 7, 8]).lost(), 0);
        assert_eq!(
            span_of(&[5, 5, 6]).lost(),
            0,
            "a duplicate is not a negative loss"
        );
    }

    #[test]
    fn a_forged_extreme_sequence_starts_a_new_span_instead_of_overflowing() {
        assert_eq!(span_of(&[0, 1, u64::MAX]).lost(), 0);
        // 0, 1 | MAX | 2, 4: only 3 is missing.
        assert_eq!(span_of(&[0, 1, u64::MAX, 2, 4]).lost(), 1);
        assert_eq!(span_of(&[u64::MAX, 0, u64::MAX - 2]).lost(), 0);
        let far = span_of(&[10, 10 + MAX_SEQUENCE_JUMP + 1]);
        assert_eq!(far.lost(), 0, "{far:?}");
    }
}
