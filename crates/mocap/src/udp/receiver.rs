//! The non-blocking UDP receiver of kdcap pose packets.

use std::net::{SocketAddr, ToSocketAddrs, UdpSocket};

use crate::clock_sync::{ClockMapper, ClockSync};
use crate::udp::packet::{self, Packet};
use crate::{AllowedSenders, LiveSource, Pose, SampleBuffer, Skeleton, SourceCounters};

/// Datagrams drained per poll at most, so a flood cannot stall the caller.
const MAX_DATAGRAMS_PER_POLL: usize = 4096;
/// Receive buffer: the largest UDP payload, so oversized datagrams are seen whole (and rejected
/// by length) instead of silently truncated into something that might parse.
const RECEIVE_BUFFER_LEN: usize = 65_536;

/// Receives kdcap pose packets on a UDP socket and turns them into [`Sample`](crate::Sample)s on one skeleton.
///
/// The socket is non-blocking: [`LiveSource::poll`] drains what has arrived and returns. Each
/// datagram is decoded; undecodable ones count as `malformed`, packets for another skeleton (by
/// [`packet::skeleton_id`] or joint count) as `wrong_skeleton` in [`LiveSource::source_counters`].
/// Everything else becomes a sample: the packet's rotations, the root translation from the
/// packet, every other joint's translation from the skeleton's offsets, the sender's sequence,
/// and its capture time mapped onto the poll clock by the [`ClockSync`]. Values are not judged
/// here — wrap the receiver in [`Conditioned`](crate::Conditioned) for that.
#[derive(Debug)]
pub struct UdpReceiver {
    name: String,
    socket: UdpSocket,
    skeleton: Skeleton,
    skeleton_id: u32,
    rest: Pose,
    clock: ClockMapper,
    buffer: Vec<u8>,
    packet: Packet,
    senders: AllowedSenders,
    counters: SourceCounters,
}

impl UdpReceiver {
    /// Binds a non-blocking socket on `addr` (e.g. `"127.0.0.1:9763"`, or port 0 for any) for
    /// poses on `skeleton`, accepting loopback senders only until [`allowing`](Self::allowing)
    /// says otherwise ([`ReceiverAccess`](crate::ReceiverAccess) gives both).
    pub fn bind(
        addr: impl ToSocketAddrs,
        skeleton: Skeleton,
        clock_sync: ClockSync,
    ) -> std::io::Result<Self> {
        let socket = UdpSocket::bind(addr)?;
        socket.set_nonblocking(true)?;
        let port = socket.local_addr()?.port();
        Ok(Self {
            name: format!("udp:{port}"),
            skeleton_id: packet::skeleton_id(&skeleton),
            rest: Pose::rest(&skeleton),
            skeleton,
            socket,
            clock: ClockMapper::new(clock_sync),
            buffer: vec![0; RECEIVE_BUFFER_LEN],
            packet: Packet::default(),
            senders: AllowedSenders::Loopback,
            counters: SourceCounters::default(),
        })
    }

    /// Accepts datagrams from `senders` (made by [`bind`](Self::bind): loopback only); others
    /// are dropped and counted as `foreign_sender`.
    #[must_use]
    pub fn allowing(mut self, senders: AllowedSenders) -> Self {
        self.senders = senders;
        self
    }

    /// The address the socket is bound to (to learn the port after binding port 0).
    pub fn local_addr(&self) -> std::io::Result<SocketAddr> {
        self.socket.local_addr()
    }

    fn handle_datagram(&mut self, len: usize, now_s: f64, out: &mut SampleBuffer) {
        self.counters.received += 1;
        if let Err(err) = self.packet.decode_into(&self.buffer[..len]) {
            self.counters.malformed += 1;
            tracing::trace!(source = %self.name, %err, "dropped malformed datagram");
            return;
        }
        if self.packet.skeleton_id != self.skeleton_id
            || self.packet.rotations.len() != self.skeleton.joint_count()
        {
            self.counters.wrong_skeleton += 1;
            tracing::trace!(
                source = %self.name,
                skeleton_id = self.packet.skeleton_id,
                joints = self.packet.rotations.len(),
                "dropped packet for another skeleton"
            );
            return;
        }
        let capture_time_s = self.clock.map_to_local(self.packet.capture_time_s, now_s);
        out.push_with(|sample| {
            sample.sequence = self.packet.sequence;
            sample.capture_time_s = capture_time_s;
            sample.pose.clone_from(&self.rest);
            sample.pose.translations[0] = self.packet.root_translation;
            sample
                .pose
                .rotations
                .copy_from_slice(&self.packet.rotations);
        });
    }
}

impl LiveSource for UdpReceiver {
    fn name(&self) -> &str {
        &self.name
    }

    fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    fn poll(&mut self, now_s: f64, out: &mut SampleBuffer) {
        for _ in 0..MAX_DATAGRAMS_PER_POLL {
            let Some((len, from)) =
                crate::net::receive_datagram(&self.socket, &mut self.buffer, &self.name)
            else {
                break;
            };
            if crate::net::sender_allowed(&self.senders, from, &mut self.counters, &self.name) {
                self.handle_datagram(len, now_s, out);
            }
        }
    }

    fn source_counters(&self) -> SourceCounters {
        self.counters
    }
}
