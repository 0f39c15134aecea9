//! The kdcap UDP pose packet (specified byte by byte in `crates/mocap/PROTOCOL.md`).
//!
//! Encoding and decoding are pure and total: [`decode`] returns an error for any byte string
//! that is not a packet and never panics. Decoding checks structure only; whether the numbers
//! make a plausible pose (finite, unit quaternions, …) is for conditioning to judge.

use glam::{Quat, Vec3};

use crate::Skeleton;

/// The four bytes every packet starts with: ASCII `KDCP`.
pub const MAGIC: [u8; 4] = *b"KDCP";
/// The protocol version this code writes and reads.
pub const VERSION: u16 = 1;
/// Bytes before the first rotation.
pub const HEADER_LEN: usize = 44;
/// Bytes per joint rotation (x, y, z, w as `f32`).
pub const BYTES_PER_JOINT: usize = 16;
/// The largest joint count a packet may carry.
pub const MAX_JOINTS: usize = 256;
/// The largest packet: [`HEADER_LEN`] + [`MAX_JOINTS`] × [`BYTES_PER_JOINT`] = 4140 bytes.
pub const MAX_PACKET_LEN: usize = HEADER_LEN + MAX_JOINTS * BYTES_PER_JOINT;

/// Why bytes are not a packet (or a packet cannot be encoded). Offsets are byte offsets into
/// the datagram.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum PacketError {
    /// Shorter than the fixed header.
    #[error("packet of {len} bytes is shorter than the {HEADER_LEN}-byte header")]
    TooShort {
        /// Bytes received.
        len: usize,
    },
    /// Bytes 0..4 are not `KDCP`.
    #[error("byte 0: bad magic {found:02x?}, expected \"KDCP\"")]
    BadMagic {
        /// The first four bytes.
        found: [u8; 4],
    },
    /// Bytes 4..6 hold a version this code does not speak.
    #[error("byte 4: unsupported protocol version {version}, expected {VERSION}")]
    UnsupportedVersion {
        /// The version found.
        version: u16,
    },
    /// Bytes 6..8 hold a joint count outside 1..=[`MAX_JOINTS`].
    #[error("byte 6: joint count {count} is outside 1..={MAX_JOINTS}")]
    JointCount {
        /// The joint count found (or asked to encode).
        count: usize,
    },
    /// Bytes 28..32 (reserved) are not zero.
    #[error("byte 28: reserved field is {value:#010x}, must be 0")]
    ReservedNotZero {
        /// The reserved field's value.
        value: u32,
    },
    /// The datagram length does not match the joint count.
    #[error("packet is {len} bytes, but {joints} joints need exactly {expected}")]
    Length {
        /// Bytes received.
        len: usize,
        /// Joint count from the header.
        joints: usize,
        /// `HEADER_LEN + 16 × joints`.
        expected: usize,
    },
}

/// One decoded pose packet.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Packet {
    /// Sender's sequence number, increasing by one per pose sent.
    pub sequence: u64,
    /// Capture time, seconds on the sender's clock.
    pub capture_time_s: f64,
    /// [`skeleton_id`] of the skeleton the pose is on.
    pub skeleton_id: u32,
    /// The root joint's translation in the world, skeleton units.
    pub root_translation: Vec3,
    /// Local rotation of every joint, in skeleton joint order.
    pub rotations: Vec<Quat>,
}

impl Packet {
    /// Size of this packet on the wire.
    pub fn encoded_len(&self) -> usize {
        HEADER_LEN + BYTES_PER_JOINT * self.rotations.len()
    }

    /// Appends the packet's bytes to `out` (cleared first; no allocation once `out` has grown).
    pub fn encode_into(&self, out: &mut Vec<u8>) -> Result<(), PacketError> {
        let count = self.rotations.len();
        if count == 0 || count > MAX_JOINTS {
            return Err(PacketError::JointCount { count });
        }
        out.clear();
        out.extend_from_slice(&MAGIC);
        out.extend_from_slice(&VERSION.to_le_bytes());
        out.extend_from_slice(&(count as u16).to_le_bytes());
        out.extend_from_slice(&self.sequence.to_le_bytes());
        out.extend_from_slice(&self.capture_time_s.to_le_bytes());
        out.extend_from_slice(&self.skeleton_id.to_le_bytes());
        out.extend_from_slice(&0_u32.to_le_bytes());
        for v in self.root_translation.to_array() {
            out.extend_from_slice(&v.to_le_bytes());
        }
        for q in &self.rotations {
            for v in q.to_array() {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
        Ok(())
    }

    /// The packet's bytes in a new buffer.
    pub fn encode(&self) -> Result<Vec<u8>, PacketError> {
        let mut out = Vec::with_capacity(self.encoded_len());
        self.encode_into(&mut out)?;
        Ok(out)
    }

    /// Decodes `bytes` into `self`, reusing its rotation buffer. On error `self` is unspecified
    /// (but valid).
    pub fn decode_into(&mut self, bytes: &[u8]) -> Result<(), PacketError> {
        let header = bytes
            .first_chunk::<HEADER_LEN>()
            .ok_or(PacketError::TooShort { len: bytes.len() })?;
        let found = array::<4>(header, 0);
        if found != MAGIC {
            return Err(PacketError::BadMagic { found });
        }
        let version = u16::from_le_bytes(array(header, 4));
        if version != VERSION {
            return Err(PacketError::UnsupportedVersion { version });
        }
        let joints = u16::from_le_bytes(array(header, 6)) as usize;
        if joints == 0 || joints > MAX_JOINTS {
            return Err(PacketError::JointCount { count: joints });
        }
        let reserved = u32::from_le_bytes(array(header, 28));
        if reserved != 0 {
            return Err(PacketError::ReservedNotZero { value: reserved });
        }
        let expected = HEADER_LEN + BYTES_PER_JOINT * joints;
        if bytes.len() != expected {
            return Err(PacketError::Length {
                len: bytes.len(),
                joints,
                expected,
            });
        }
        self.sequence = u64::from_le_bytes(array(header, 8));
        self.capture_time_s = f64::from_le_bytes(array(header, 16));
        self.skeleton_id = u32::from_le_bytes(array(header, 24));
        self.root_translation =
            Vec3::new(f32_at(header, 32), f32_at(header, 36), f32_at(header, 40));
        self.rotations.clear();
        for chunk in bytes[HEADER_LEN..].chunks_exact(BYTES_PER_JOINT) {
            self.rotations.push(Quat::from_xyzw(
                f32_at(chunk, 0),
                f32_at(chunk, 4),
                f32_at(chunk, 8),
                f32_at(chunk, 12),
            ));
        }
        Ok(())
    }
}

/// Decodes one datagram. Total: any byte string gives a packet or an error, never a panic.
pub fn decode(bytes: &[u8]) -> Result<Packet, PacketError> {
    let mut packet = Packet::default();
    packet.decode_into(bytes)?;
    Ok(packet)
}

/// A 32-bit identifier of a skeleton's structure: FNV-1a over, for every joint in order, its
/// name's UTF-8 bytes, a zero byte, and its parent index + 1 (0 for the root) as little-endian
/// `u32`. Sender and receiver compare it to make sure a pose is on the skeleton they expect.
pub fn skeleton_id(skeleton: &Skeleton) -> u32 {
    const OFFSET_BASIS: u32 = 0x811c_9dc5;
    const PRIME: u32 = 0x0100_0193;
    let mut hash = OFFSET_BASIS;
    let mut feed = |bytes: &[u8]| {
        for &b in bytes {
            hash = (hash ^ u32::from(b)).wrapping_mul(PRIME);
        }
    };
    for joint in &skeleton.joints {
        feed(joint.name.as_bytes());
        feed(&[0]);
        let parent = joint.parent.map_or(0, |p| p as u32 + 1);
        feed(&parent.to_le_bytes());
    }
    hash
}

/// `N` bytes of `bytes` at `at`; callers guarantee the range is inside `bytes`.
fn array<const N: usize>(bytes: &[u8], at: usize) -> [u8; N] {
    let mut out = [0; N];
    out.copy_from_slice(&bytes[at..at + N]);
    out
}

fn f32_at(bytes: &[u8], at: usize) -> f32 {
    f32::from_le_bytes(array(bytes, at))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn packet(joints: usize) -> Packet {
        Packet {
            sequence: 0x0102_0304_0506_0708,
            capture_time_s: 12.345_678_901_234,
            skeleton_id: 0xdead_beef,
            root_translation: Vec3::new(1.5, -2.25, 3.125),
            rotations: (0..joints)
                .map(|j| Quat::from_rotation_y(j as f32 * 0.1) * Quat::from_rotation_x(0.3))
                .collect(),
        }
    }

    #[test]
    fn encode_decode_round_trip_is_exact() {
        for joints in [1, 31, MAX_JOINTS] {
            let p = packet(joints);
            let bytes = p.encode().unwrap();
            assert_eq!(bytes.len(), HEADER_LEN + 16 * joints);
            assert_eq!(decode(&bytes).unwrap(), p);
        }
    }

    #[test]
    fn layout_matches_the_protocol_table() {
        let bytes = packet(2).encode().unwrap();
        assert_eq!(&bytes[0..4], b"KDCP");
        assert_eq!(bytes[4..6], [1, 0]);
        assert_eq!(bytes[6..8], [2, 0]);
        assert_eq!(bytes[8..16], [8, 7, 6, 5, 4, 3, 2, 1]);
        assert_eq!(bytes[16..24], 12.345_678_901_234_f64.to_le_bytes());
        assert_eq!(bytes[24..28], [0xef, 0xbe, 0xad, 0xde]);
        assert_eq!(bytes[28..32], [0; 4]);
        assert_eq!(bytes[32..36], 1.5_f32.to_le_bytes());
        let joint0 = Quat::from_rotation_x(0.3);
        assert_eq!(bytes[44..48], joint0.x.to_le_bytes());
        assert_eq!(bytes[56..60], joint0.w.to_le_bytes());
        assert_eq!(bytes.len(), 76);
    }

    #[test]
    fn malformed_packets_say_what_is_wrong() {
        let good = packet(3).encode().unwrap();
        assert_eq!(decode(&good[..10]), Err(PacketError::TooShort { len: 10 }));
        let mut bad = good.clone();
        bad[0] = b'X';
        assert!(matches!(decode(&bad), Err(PacketError::BadMagic { .. })));
        let mut bad = good.clone();
        bad[4] = 9;
        assert_eq!(
            decode(&bad),
            Err(PacketError::UnsupportedVersion { version: 9 })
        );
        let mut bad = good.clone();
        bad[6..8].copy_from_slice(&0_u16.to_le_bytes());
        assert_eq!(decode(&bad), Err(PacketError::JointCount { count: 0 }));
        let mut bad = good.clone();
        bad[6..8].copy_from_slice(&300_u16.to_le_bytes());
        assert_eq!(decode(&bad), Err(PacketError::JointCount { count: 300 }));
        let mut bad = good.clone();
        bad[29] = 1;
        assert_eq!(
            decode(&bad),
            Err(PacketError::ReservedNotZero { value: 0x100 })
        );
        assert_eq!(
            decode(&good[..good.len() - 1]),
            Err(PacketError::Length {
                len: 91,
                joints: 3,
                expected: 92
            })
        );
        assert_eq!(
            packet(0).encode(),
            Err(PacketError::JointCount { count: 0 })
        );
        assert_eq!(
            packet(MAX_JOINTS + 1).encode(),
            Err(PacketError::JointCount {
                count: MAX_JOINTS + 1
            })
        );
    }

    #[test]
    fn decoding_random_bytes_never_panics() {
        // Deterministic xorshift bytes of every length up to past the maximum, plus mutations of
        // a valid packet (the interesting neighbourhood for a structural decoder).
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut buf = Vec::new();
        for len in 0..MAX_PACKET_LEN + 64 {
            buf.clear();
            buf.extend((0..len).map(|_| next() as u8));
            let _ = decode(&buf);
        }
        let good = packet(5).encode().unwrap();
        let mut ok = 0;
        for _ in 0..20_000 {
            let mut mutated = good.clone();
            let flips = 1 + next() % 4;
            for _ in 0..flips {
                let at = (next() as usize) % mutated.len();
                mutated[at] = next() as u8;
            }
            let cut = (next() as usize) % (mutated.len() + 1);
            mutated.truncate(if next() % 4 == 0 { cut } else { mutated.len() });
            if decode(&mutated).is_ok() {
                ok += 1;
            }
        }
        // Mutations of payload bytes still decode; header damage does not. Both paths ran.
        assert!(ok > 0 && ok < 20_000, "{ok}");
    }

    #[test]
    fn skeleton_id_depends_on_names_and_parents() {
        use crate::Joint;
        let joint = |name: &str, parent| Joint {
            name: name.into(),
            parent,
            offset: Vec3::ZERO,
            channels: vec![],
            end_site: None,
        };
        let a = Skeleton {
            joints: vec![
                joint("Hips", None),
                joint("Spine", Some(0)),
                joint("Head", Some(1)),
            ],
        };
        let b = Skeleton {
            joints: vec![
                joint("Hips", None),
                joint("Spine", Some(0)),
                joint("Head", Some(0)),
            ],
        };
        let c = Skeleton {
            joints: vec![
                joint("Hips", None),
                joint("Spine", Some(0)),
                joint("Neck", Some(1)),
            ],
        };
        assert_eq!(skeleton_id(&a), skeleton_id(&a.clone()));
        assert_ne!(skeleton_id(&a), skeleton_id(&b));
        assert_ne!(skeleton_id(&a), skeleton_id(&c));
    }
}
