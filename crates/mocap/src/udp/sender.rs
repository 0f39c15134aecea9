//! The UDP sender of kdcap pose packets.

use std::net::{ToSocketAddrs, UdpSocket};

use crate::udp::packet::{self, Packet, PacketError};
use crate::{Pose, Skeleton};

/// Why a pose could not be sent.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SendError {
    /// The socket failed.
    #[error("UDP send failed: {0}")]
    Io(#[from] std::io::Error),
    /// The pose cannot be encoded (no joints, or too many).
    #[error(transparent)]
    Packet(#[from] PacketError),
    /// The pose is not on the sender's skeleton.
    #[error("pose has {pose} rotations, the skeleton has {skeleton} joints")]
    JointCount {
        /// Rotations in the pose.
        pose: usize,
        /// Joints in the skeleton.
        skeleton: usize,
    },
}

/// Sends poses on one skeleton as kdcap packets to one address, numbering them.
///
/// It sends what it is given: values are not checked (a receiver must not trust them anyway).
/// Sending reuses one packet and one byte buffer: no allocation per pose.
#[derive(Debug)]
pub struct UdpSender {
    socket: UdpSocket,
    joints: usize,
    packet: Packet,
    bytes: Vec<u8>,
    next_sequence: u64,
    refused: u64,
}

impl UdpSender {
    /// A sender from an ephemeral local port to `to`, for poses on `skeleton`.
    pub fn connect(to: impl ToSocketAddrs, skeleton: &Skeleton) -> std::io::Result<Self> {
        let socket = crate::net::connected_socket(to)?;
        Ok(Self {
            socket,
            joints: skeleton.joint_count(),
            packet: Packet {
                skeleton_id: packet::skeleton_id(skeleton),
                rotations: Vec::with_capacity(skeleton.joint_count()),
                ..Packet::default()
            },
            bytes: Vec::with_capacity(packet::MAX_PACKET_LEN),
            next_sequence: 0,
            refused: 0,
        })
    }

    /// Sends `pose` stamped `capture_time_s` (sender clock) with the next sequence number, which
    /// it returns.
    pub fn send_pose(&mut self, capture_time_s: f64, pose: &Pose) -> Result<u64, SendError> {
        let sequence = self.next_sequence;
        self.send_with_sequence(sequence, capture_time_s, pose)?;
        Ok(sequence)
    }

    /// Sends `pose` with an explicit sequence number; later [`UdpSender::send_pose`] calls
    /// continue after it.
    pub fn send_with_sequence(
        &mut self,
        sequence: u64,
        capture_time_s: f64,
        pose: &Pose,
    ) -> Result<(), SendError> {
        if pose.rotations.len() != self.joints {
            return Err(SendError::JointCount {
                pose: pose.rotations.len(),
                skeleton: self.joints,
            });
        }
        self.packet.sequence = sequence;
        self.packet.capture_time_s = capture_time_s;
        self.packet.root_translation = pose.root_translation();
        self.packet.rotations.clear();
        self.packet.rotations.extend_from_slice(&pose.rotations);
        self.packet.encode_into(&mut self.bytes)?;
        if !crate::net::send_datagram(&self.socket, &self.bytes)? {
            self.refused += 1;
        }
        self.next_sequence = sequence.wrapping_add(1);
        Ok(())
    }

    /// Sends the system refused because nobody was listening (the stream goes on regardless).
    pub fn refused_sends(&self) -> u64 {
        self.refused
    }

    /// The encoded bytes of the last pose sent (for tests that replay or corrupt datagrams).
    pub fn last_datagram(&self) -> &[u8] {
        &self.bytes
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::Joint;

    #[test]
    fn nobody_listening_is_not_an_error() {
        let skeleton = Skeleton {
            joints: vec![Joint {
                name: "Hips".into(),
                parent: None,
                offset: Vec3::ZERO,
                channels: vec![],
                end_site: None,
            }],
        };
        // A port that was free a moment ago and has no listener now.
        let port = UdpSocket::bind("127.0.0.1:0")
            .unwrap()
            .local_addr()
            .unwrap()
            .port();
        let mut sender = UdpSender::connect(("127.0.0.1", port), &skeleton).unwrap();
        let pose = Pose::rest(&skeleton);
        for k in 0..5_u32 {
            assert_eq!(sender.send_pose(f64::from(k), &pose).unwrap(), u64::from(k));
        }
        // Linux reports the first datagram's ICMP "port unreachable" on the next send.
        if cfg!(target_os = "linux") {
            assert!(sender.refused_sends() >= 1, "{}", sender.refused_sends());
        }
        let wrong = Pose::rest(&Skeleton { joints: vec![] });
        assert!(matches!(
            sender.send_pose(0.0, &wrong),
            Err(SendError::JointCount {
                pose: 0,
                skeleton: 1
            })
        ));
    }
}
