//! Streaming poses as VMC bundles.

use std::net::{ToSocketAddrs, UdpSocket};

use crate::osc::{OscArg, TIME_TAG_IMMEDIATELY, begin_bundle, encode_bundle_message};
use crate::vmc::{BONE_ADDRESS, BoneMap, OK_ADDRESS, ROOT_ADDRESS, TIME_ADDRESS, VmcConfig};
use crate::{Pose, Skeleton};

/// Sends poses on one skeleton as VMC frames: one OSC bundle per pose holding `/VMC/Ext/Root/Pos`
/// (identity), a `/VMC/Ext/Bone/Pos` per joint that has a bone name (see [`BoneMap`]; the
/// root joint's carries the root translation), `/VMC/Ext/T` and `/VMC/Ext/OK`. Reuses one
/// buffer: no allocation per pose once it has grown.
#[derive(Debug)]
pub struct VmcSender {
    socket: UdpSocket,
    map: BoneMap,
    config: VmcConfig,
    joints: usize,
    bytes: Vec<u8>,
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
            bytes: Vec::new(),
            refused: 0,
        })
    }

    /// Sends the system refused because nobody was listening (the stream goes on regardless).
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
        self.bytes.clear();
        begin_bundle(&mut self.bytes, TIME_TAG_IMMEDIATELY);
        encode_bundle_message(
            &mut self.bytes,
            ROOT_ADDRESS,
            &transform_args("root", glam::Vec3::ZERO, glam::Quat::IDENTITY),
        );
        for joint in 0..self.joints {
            let Some(bone) = self.map.bone_for_joint(joint) else {
                continue;
            };
            let p = axes.position(pose.translations[joint] * metres_per_unit);
            let q = axes.rotation(pose.rotations[joint]);
            encode_bundle_message(&mut self.bytes, BONE_ADDRESS, &transform_args(bone, p, q));
        }
        encode_bundle_message(
            &mut self.bytes,
            TIME_ADDRESS,
            &[OscArg::Float(time_s as f32)],
        );
        encode_bundle_message(&mut self.bytes, OK_ADDRESS, &[OscArg::Int(1)]);
        if !crate::net::send_datagram(&self.socket, &self.bytes)? {
            self.refused += 1;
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
