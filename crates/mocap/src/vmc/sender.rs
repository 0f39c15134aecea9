//! Streaming poses as VMC bundles.

use std::net::{ToSocketAddrs, UdpSocket};

use crate::osc::{OscArg, TIME_TAG_IMMEDIATELY, begin_bundle, encode_bundle_message};
use crate::vmc::{BONE_ADDRESS, BoneMap, OK_ADDRESS, ROOT_ADDRESS, TIME_ADDRESS, VmcConfig};
use crate::{Pose, Skeleton};

/// The largest datagram a [`VmcSender`] sends: the UDP payload of a 1500-byte Ethernet frame
/// (1500 − 20 IPv4 header − 8 UDP header), so that no frame is fragmented on the way.
pub const MAX_DATAGRAM_BYTES: usize = 1472;

/// Sends poses on one skeleton as VMC frames: `/VMC/Ext/OK` (see below),
/// `/VMC/Ext/Root/Pos` (identity), a `/VMC/Ext/Bone/Pos` per joint that has a bone name (see [`BoneMap`]; the root joint's
/// carries the root translation), `/VMC/Ext/T` and `/VMC/Ext/OK`, in that order, in as many OSC
/// bundles as it takes to keep each datagram within [`MAX_DATAGRAM_BYTES`] (as VMC senders do:
/// a 21-joint frame takes two, a 31-joint CMU frame two). A receiver collects bones across
/// datagrams and completes the frame at `/VMC/Ext/OK`, which is in the last one; the OK that
/// opens the first one ends the frame before (a no-op where its last datagram arrived) and
/// tells a receiver that this sender ends frames with OK. Reuses one
/// buffer: no allocation per pose once it has grown.
#[derive(Debug)]
pub struct VmcSender {
    socket: UdpSocket,
    map: BoneMap,
    config: VmcConfig,
    joints: usize,
    datagram: Datagram,
    refused: u64,
}

impl VmcSender {
    /// A sender from an ephemeral local port to `to`, for poses on `skeleton`.
    pub fn connect(
        to: impl ToSocketAddrs,
        skeleton: &Skeleton,
        config: VmcConfig,
    ) -> std::io::Result<Self> {
        config.validate()?;
        let socket = crate::net::connected_socket(to)?;
        Ok(Self {
            socket,
            map: BoneMap::for_skeleton(skeleton),
            config,
            joints: skeleton.joint_count(),
            datagram: Datagram::default(),
            refused: 0,
        })
    }

    /// Datagrams the system refused because nobody was listening (the stream goes on
    /// regardless).
    pub fn refused_sends(&self) -> u64 {
        self.refused
    }

    /// Sends one frame; `time_s` goes out as `/VMC/Ext/T`.
    pub fn send_pose(&mut self, time_s: f64, pose: &Pose) -> std::io::Result<()> {
        if pose.rotations.len() != self.joints || pose.translations.len() != self.joints {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!("pose is not on the sender's {}-joint skeleton", self.joints),
            ));
        }
        let axes = self.config.axes;
        let metres_per_unit = 1.0 / self.config.skeleton_units_per_metre;
        let mut send = |bytes: &[u8]| -> std::io::Result<()> {
            if !crate::net::send_datagram(&self.socket, bytes)? {
                self.refused += 1;
            }
            Ok(())
        };
        let datagram = &mut self.datagram;
        datagram.begin();
        // Opening with OK (it ends the frame before, already ended) tells a receiver from the
        // first datagram on that this sender ends frames with OK, so that it does not take the
        // end of this frame's first bundle for the end of the frame.
        datagram.push(OK_ADDRESS, &[OscArg::Int(1)], &mut send)?;
        datagram.push(
            ROOT_ADDRESS,
            &transform_args("root", glam::Vec3::ZERO, glam::Quat::IDENTITY),
            &mut send,
        )?;
        for joint in 0..self.joints {
            let Some(bone) = self.map.bone_for_joint(joint) else {
                continue;
            };
            let p = axes.position(pose.translations[joint] * metres_per_unit);
            let q = axes.rotation(pose.rotations[joint]);
            datagram.push(BONE_ADDRESS, &transform_args(bone, p, q), &mut send)?;
        }
        datagram.push(TIME_ADDRESS, &[OscArg::Float(time_s as f32)], &mut send)?;
        datagram.push(OK_ADDRESS, &[OscArg::Int(1)], &mut send)?;
        send(datagram.bytes())
    }
}

/// The bundle being built for the next datagram; one buffer, reused.
#[derive(Debug, Default)]
struct Datagram {
    bytes: Vec<u8>,
    /// Where the elements start (after `#bundle` and the time tag).
    elements_at: usize,
}

impl Datagram {
    /// Starts an empty bundle.
    fn begin(&mut self) {
        self.bytes.clear();
        begin_bundle(&mut self.bytes, TIME_TAG_IMMEDIATELY);
        self.elements_at = self.bytes.len();
    }

    /// The bundle so far.
    fn bytes(&self) -> &[u8] {
        &self.bytes
    }

    /// Appends one message; when that would take the datagram past [`MAX_DATAGRAM_BYTES`],
    /// first `send`s the bundle without it and starts the next bundle (same header) with it.
    fn push(
        &mut self,
        address: &str,
        args: &[OscArg<'_>],
        send: &mut impl FnMut(&[u8]) -> std::io::Result<()>,
    ) -> std::io::Result<()> {
        let at = self.bytes.len();
        encode_bundle_message(&mut self.bytes, address, args);
        if self.bytes.len() > MAX_DATAGRAM_BYTES && at > self.elements_at {
            send(&self.bytes[..at])?;
            self.bytes.copy_within(at.., self.elements_at);
            let carried = self.bytes.len() - at;
            self.bytes.truncate(self.elements_at + carried);
        }
        Ok(())
    }
}

fn transform_args(name: &str, p: glam::Vec3, q: glam::Quat) -> [OscArg<'_>; 8] {
    [
        OscArg::String(name),
        OscArg::Float(p.x),
        OscArg::Float(p.y),
        OscArg::Float(p.z),
        OscArg::Float(q.x),
        OscArg::Float(q.y),
        OscArg::Float(q.z),
        OscArg::Float(q.w),
    ]
}
