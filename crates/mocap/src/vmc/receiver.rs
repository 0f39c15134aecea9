//! The non-blocking VMC receiver.

use std::net::{SocketAddr, ToSocketAddrs, UdpSocket};

use glam::{Quat, Vec3};

use crate::osc::{OscMessage, OscPacket, parse_packet};
use crate::vmc::{BONE_ADDRESS, BoneMap, OK_ADDRESS, ROOT_ADDRESS, VmcConfig};
use crate::{AllowedSenders, LiveSource, Pose, SampleBuffer, Skeleton, SourceCounters};

/// Datagrams drained per poll at most.
const MAX_DATAGRAMS_PER_POLL: usize = 4096;
/// The largest UDP payload.
const RECEIVE_BUFFER_LEN: usize = 65_536;

/// Receives VMC bone messages over UDP and turns each completed frame into a [`Sample`](crate::Sample).
///
/// A frame is complete at `/VMC/Ext/OK`, or at the end of a top-level bundle that carried root
/// or bone messages without one — unless the sender marks frame ends with OK and the bundle
/// brought fewer root/bone messages than its last OK-ended frame: then the bundle is one
/// datagram of a frame split to fit the network's datagram size (as [`super::VmcSender`] and
/// other VMC senders split them), and the frame goes on to its OK. Bones a frame does not mention keep their last value (their
/// rest rotation until first received). VMC carries no sequence numbers or capture stamps, so
/// frames are numbered in arrival order and stamped with the poll's `now_s` (receive time).
/// Undecodable datagrams and root/bone messages with the wrong arguments count as `malformed`;
/// bones that map to no joint are ignored and counted by [`VmcReceiver::unmapped_bones`].
#[derive(Debug)]
pub struct VmcReceiver {
    name: String,
    socket: UdpSocket,
    skeleton: Skeleton,
    map: BoneMap,
    config: VmcConfig,
    buffer: Vec<u8>,
    frame: Pose,
    /// Avatar root transform from Root/Pos (kdcap frame, metres).
    root: (Vec3, Quat),
    /// The Hips bone's transform relative to the root (kdcap frame, metres).
    hips: (Vec3, Quat),
    pending: bool,
    /// The sender marks frame ends with `/VMC/Ext/OK` (it has sent one).
    ends_with_ok: bool,
    /// Root/bone messages since the last frame was completed.
    frame_messages: usize,
    /// Root/bone messages of the last frame an OK completed: a bundle without OK that brings
    /// fewer is part of a frame split over several datagrams, not a frame of its own.
    full_frame_messages: Option<usize>,
    next_sequence: u64,
    senders: AllowedSenders,
    counters: SourceCounters,
    unmapped_bones: u64,
}

impl VmcReceiver {
    /// Binds a non-blocking socket on `addr` (VMC's usual port is 39539) for `skeleton`,
    /// accepting loopback senders only until [`allowing`](Self::allowing) says otherwise.
    pub fn bind(
        addr: impl ToSocketAddrs,
        skeleton: Skeleton,
        config: VmcConfig,
    ) -> std::io::Result<Self> {
        config.validate()?;
        let socket = UdpSocket::bind(addr)?;
        socket.set_nonblocking(true)?;
        let port = socket.local_addr()?.port();
        let frame = Pose::rest(&skeleton);
        let root_offset_m = frame.root_translation() / config.skeleton_units_per_metre;
        Ok(Self {
            name: format!("vmc:{port}"),
            map: BoneMap::for_skeleton(&skeleton),
            skeleton,
            socket,
            config,
            buffer: vec![0; RECEIVE_BUFFER_LEN],
            frame,
            root: (Vec3::ZERO, Quat::IDENTITY),
            hips: (root_offset_m, Quat::IDENTITY),
            pending: false,
            ends_with_ok: false,
            frame_messages: 0,
            full_frame_messages: None,
            next_sequence: 0,
            senders: AllowedSenders::Loopback,
            counters: SourceCounters::default(),
            unmapped_bones: 0,
        })
    }

    /// Accepts datagrams from `senders` (made by [`bind`](Self::bind): loopback only); others
    /// are dropped and counted as `foreign_sender`.
    #[must_use]
    pub fn allowing(mut self, senders: AllowedSenders) -> Self {
        self.senders = senders;
        self
    }

    /// The address the socket is bound to.
    pub fn local_addr(&self) -> std::io::Result<SocketAddr> {
        self.socket.local_addr()
    }

    /// The bone ↔ joint assignment in use.
    pub fn bone_map(&self) -> &BoneMap {
        &self.map
    }

    /// Bone messages whose name maps to no joint, since the receiver was made.
    pub fn unmapped_bones(&self) -> u64 {
        self.unmapped_bones
    }

    fn handle_datagram(&mut self, len: usize, now_s: f64, out: &mut SampleBuffer) {
        self.counters.received += 1;
        let buffer = std::mem::take(&mut self.buffer);
        match parse_packet(&buffer[..len]) {
            Ok(packet) => {
                self.handle_packet(&packet, now_s, out);
                let whole_frame = !self.ends_with_ok
                    || self
                        .full_frame_messages
                        .is_some_and(|full| self.frame_messages >= full);
                if matches!(packet, OscPacket::Bundle(_)) && whole_frame {
                    self.complete_frame(now_s, out);
                }
            }
            Err(err) => {
                self.counters.malformed += 1;
                tracing::trace!(source = %self.name, %err, "dropped malformed OSC datagram");
            }
        }
        self.buffer = buffer;
    }

    fn handle_packet(&mut self, packet: &OscPacket<'_>, now_s: f64, out: &mut SampleBuffer) {
        match packet {
            OscPacket::Message(message) => self.handle_message(message, now_s, out),
            OscPacket::Bundle(bundle) => {
                // A checked packet's elements are all `Ok`.
                for element in bundle.elements().flatten() {
                    self.handle_packet(&element, now_s, out);
                }
            }
        }
    }

    fn handle_message(&mut self, message: &OscMessage<'_>, now_s: f64, out: &mut SampleBuffer) {
        let address = message.address();
        if address == OK_ADDRESS {
            self.ends_with_ok = true;
            if self.pending {
                self.full_frame_messages = Some(self.frame_messages);
            }
            self.complete_frame(now_s, out);
            return;
        }
        let is_root = address == ROOT_ADDRESS;
        if !is_root && address != BONE_ADDRESS {
            return;
        }
        let Some((name, position, rotation)) = transform_args(message) else {
            self.counters.malformed += 1;
            tracing::trace!(source = %self.name, address, "dropped VMC message with bad arguments");
            return;
        };
        let axes = self.config.axes;
        let (position, rotation) = (axes.position(position), axes.rotation(rotation));
        if is_root {
            self.root = (position, rotation);
        } else {
            match self.map.joint_for_bone(name) {
                Some(0) => self.hips = (position, rotation),
                Some(joint) => self.frame.rotations[joint] = rotation,
                None => {
                    self.unmapped_bones += 1;
                    return;
                }
            }
        }
        self.pending = true;
        self.frame_messages += 1;
    }

    fn complete_frame(&mut self, now_s: f64, out: &mut SampleBuffer) {
        if !self.pending {
            return;
        }
        self.pending = false;
        self.frame_messages = 0;
        let (root_p, root_q) = self.root;
        let (hips_p, hips_q) = self.hips;
        if let (Some(t), Some(r)) = (
            self.frame.translations.first_mut(),
            self.frame.rotations.first_mut(),
        ) {
            *t = (root_p + root_q * hips_p) * self.config.skeleton_units_per_metre;
            *r = root_q * hips_q;
        }
        out.push_with(|sample| {
            sample.sequence = self.next_sequence;
            sample.capture_time_s = now_s;
            sample.pose.clone_from(&self.frame);
        });
        self.next_sequence += 1;
    }
}

/// `(name, position, rotation)` from `s f f f f f f f` (extra trailing arguments, such as
/// VMC 2.1's root scale and offset, are allowed).
fn transform_args<'a>(message: &OscMessage<'a>) -> Option<(&'a str, Vec3, Quat)> {
    let mut args = message.args();
    let crate::osc::OscArg::String(name) = args.next()?.ok()? else {
        return None;
    };
    let mut v = [0.0_f32; 7];
    for slot in &mut v {
        *slot = args.next()?.ok()?.as_f32()?;
    }
    Some((
        name,
        Vec3::new(v[0], v[1], v[2]),
        Quat::from_xyzw(v[3], v[4], v[5], v[6]),
    ))
}

impl LiveSource for VmcReceiver {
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

#[cfg(test)]
mod tests {
    use std::net::UdpSocket;
    use std::time::{Duration, Instant};

    use super::*;
    use crate::Joint;
    use crate::osc::{OscArg, encode_message};
    use crate::vmc::VmcAxes;

    fn skeleton(names: &[&str]) -> Skeleton {
        Skeleton {
            joints: names
                .iter()
                .enumerate()
                .map(|(i, n)| Joint {
                    name: (*n).into(),
                    parent: i.checked_sub(1),
                    offset: Vec3::new(0.0, 1.0, 0.0),
                    channels: vec![],
                    end_site: None,
                })
                .collect(),
        }
    }

    fn bone(name: &str, q: Quat) -> Vec<u8> {
        let mut out = Vec::new();
        let f = OscArg::Float;
        let args = [
            OscArg::String(name),
            f(0.0),
            f(0.0),
            f(0.0),
            f(q.x),
            f(q.y),
            f(q.z),
            f(q.w),
        ];
        encode_message(&mut out, BONE_ADDRESS, &args);
        out
    }

    fn message(address: &str, args: &[OscArg<'_>]) -> Vec<u8> {
        let mut out = Vec::new();
        encode_message(&mut out, address, args);
        out
    }

    /// Sends `datagrams` to a fresh receiver and polls until all arrived.
    fn receive(names: &[&str], datagrams: &[Vec<u8>]) -> (VmcReceiver, Vec<crate::Sample>) {
        let config = VmcConfig {
            axes: VmcAxes::AsIs,
            ..VmcConfig::default()
        };
        let mut receiver = VmcReceiver::bind("127.0.0.1:0", skeleton(names), config).unwrap();
        let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
        for d in datagrams {
            socket.send_to(d, receiver.local_addr().unwrap()).unwrap();
        }
        let mut out = SampleBuffer::new();
        let deadline = Instant::now() + Duration::from_secs(5);
        while receiver.source_counters().received < datagrams.len() as u64 {
            assert!(Instant::now() < deadline);
            receiver.poll(1.5, &mut out);
            std::thread::sleep(Duration::from_millis(1));
        }
        (receiver, out.to_vec())
    }

    #[test]
    fn loose_messages_make_a_frame_at_ok_and_bad_input_is_counted() {
        let q = Quat::from_rotation_x(0.5);
        let datagrams = [
            bone("Head", q),
            bone("NoSuchBone", q),
            message(BONE_ADDRESS, &[OscArg::String("Head"), OscArg::Float(1.0)]),
            message(BONE_ADDRESS, &[OscArg::Int(3)]),
            b"garbage!".to_vec(),
            message(
                "/VMC/Ext/Blend/Val",
                &[OscArg::String("Joy"), OscArg::Float(1.0)],
            ),
            message(OK_ADDRESS, &[OscArg::Int(1)]),
            // An OK with nothing new since the last frame makes no frame.
            message(OK_ADDRESS, &[OscArg::Int(1)]),
        ];
        let (receiver, out) = receive(&["Hips", "Spine", "Head"], &datagrams);
        assert_eq!(out.len(), 1);
        assert_eq!((out[0].sequence, out[0].capture_time_s), (0, 1.5));
        assert_eq!(out[0].pose.rotations[2], q);
        assert_eq!(out[0].pose.rotations[1], Quat::IDENTITY, "never sent: rest");
        assert_eq!(
            out[0].pose.translations[0],
            Vec3::new(0.0, 1.0, 0.0),
            "root offset"
        );
        let counters = receiver.source_counters();
        assert_eq!((counters.received, counters.malformed), (8, 3));
        assert_eq!(receiver.unmapped_bones(), 1);
    }

    #[test]
    fn root_and_hips_compose_into_the_root_joint() {
        let root_q = Quat::from_rotation_y(0.3);
        let hips_q = Quat::from_rotation_x(0.2);
        let f = OscArg::Float;
        let root = [
            OscArg::String("root"),
            f(1.0),
            f(0.0),
            f(2.0),
            f(root_q.x),
            f(root_q.y),
            f(root_q.z),
            f(root_q.w),
        ];
        let hips = [
            OscArg::String("Hips"),
            f(0.0),
            f(0.9),
            f(0.1),
            f(hips_q.x),
            f(hips_q.y),
            f(hips_q.z),
            f(hips_q.w),
        ];
        let datagrams = [
            message(ROOT_ADDRESS, &root),
            message(BONE_ADDRESS, &hips),
            message(OK_ADDRESS, &[]),
        ];
        let (_, out) = receive(&["Hips", "Head"], &datagrams);
        let expected_t = Vec3::new(1.0, 0.0, 2.0) + root_q * Vec3::new(0.0, 0.9, 0.1);
        assert!(out[0].pose.translations[0].distance(expected_t) < 1e-6);
        assert!(out[0].pose.rotations[0].angle_between(root_q * hips_q) < 1e-6);
    }

    #[test]
    fn an_empty_skeleton_does_not_panic() {
        let (receiver, out) = receive(
            &[],
            &[bone("Hips", Quat::IDENTITY), message(OK_ADDRESS, &[])],
        );
        assert!(out.is_empty());
        assert_eq!(receiver.unmapped_bones(), 1);
    }
}
