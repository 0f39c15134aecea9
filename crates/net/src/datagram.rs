//! The unreliable QUIC datagrams (byte layout in `crates/net/PROTOCOL.md`): the uplink sample
//! (one pose of a client's performer), the downlink state (one character's segment poses at
//! one simulation step) and the downlink objects (a run of the scene objects' poses at one
//! step).
//!
//! [`decode_datagram`] is pure and total: any byte string gives a datagram or a [`WireError`],
//! never a panic. It checks structure only; the values are judged by conditioning on the server.

use glam::{Quat, Vec3};

use crate::wire::{Reader, WireError, Writer};

/// The four bytes every datagram and the join message start with: ASCII `KDCN`.
pub const MAGIC: [u8; 4] = *b"KDCN";
/// The protocol version this code writes and reads.
pub const VERSION: u16 = 3;
/// The largest datagram accepted, bytes (larger ones are rejected before parsing).
pub const MAX_DATAGRAM_LEN: usize = 4096;
/// The most joints an uplink sample may carry.
pub const MAX_JOINTS: usize = 128;
/// The most segments a state datagram may carry.
pub const MAX_SEGMENTS: usize = 128;
/// Bytes of an uplink sample before its rotations.
pub const SAMPLE_HEADER_LEN: usize = 44;
/// Bytes of a state datagram before its segment poses.
pub const STATE_HEADER_LEN: usize = 40;
/// Bytes per segment pose in a state datagram (origin x y z, rotation x y z w, all `f32`);
/// an object pose in an objects datagram is the same.
pub const BYTES_PER_SEGMENT: usize = 28;

const KIND_SAMPLE: u8 = 1;
const KIND_STATE: u8 = 2;
const KIND_OBJECTS: u8 = 3;

mod objects;
pub use objects::{MAX_OBJECTS, MAX_OBJECTS_PER_DATAGRAM, OBJECTS_HEADER_LEN, ObjectsDatagram};

/// One pose of a client's performer, uplink.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SampleDatagram {
    /// The client id the server assigned at join.
    pub client_id: u32,
    /// The client's sample counter, +1 per sample (restarts at a reconnect).
    pub sequence: u64,
    /// Capture time, seconds on the server's clock (the client maps its own clock through the
    /// clock-sync offset).
    pub capture_time_s: f64,
    /// The root joint's translation, skeleton units.
    pub root_translation: Vec3,
    /// Local rotation of every joint, in skeleton order.
    pub rotations: Vec<Quat>,
}

/// The pose of one simulated segment (body frame: its joint origin and rotation, world).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SegmentPose {
    /// The body frame's origin, world, metres.
    pub origin_m: Vec3,
    /// The body frame's rotation, world.
    pub rotation: Quat,
}

/// One character's segment poses at one simulation step, downlink.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StateDatagram {
    /// The character's index in the scene.
    pub character: u16,
    /// Physics steps since the session started.
    pub step: u64,
    /// Simulated time, seconds.
    pub time_s: f64,
    /// The whole world's state hash after `step` (`kdcap_physics::PhysicsWorld::state_hash`).
    pub state_hash: u64,
    /// Every segment of the character, in body order.
    pub segments: Vec<SegmentPose>,
}

/// A decoded datagram.
#[derive(Debug, Clone, PartialEq)]
pub enum Datagram {
    /// Uplink: a pose.
    Sample(SampleDatagram),
    /// Downlink: a character's state.
    State(StateDatagram),
    /// Downlink: scene objects' poses.
    Objects(ObjectsDatagram),
}

fn header(out: &mut Vec<u8>, kind: u8) {
    out.clear();
    out.put(&MAGIC);
    out.u16(VERSION);
    out.u8(kind);
    out.u8(0);
}

impl SampleDatagram {
    /// Size on the wire.
    pub fn encoded_len(&self) -> usize {
        SAMPLE_HEADER_LEN + 16 * self.rotations.len()
    }

    /// Writes the datagram into `out` (cleared first). Fails on a joint count outside
    /// `1..=MAX_JOINTS`.
    pub fn encode_into(&self, out: &mut Vec<u8>) -> Result<(), WireError> {
        let n = self.rotations.len();
        if n == 0 || n > MAX_JOINTS {
            return Err(WireError::Field {
                at: 12,
                field: "joint count",
                value: n as u64,
                reason: "must be in 1..=128",
            });
        }
        header(out, KIND_SAMPLE);
        out.u32(self.client_id);
        out.u16(n as u16);
        out.u16(0);
        out.u64(self.sequence);
        out.f64(self.capture_time_s);
        out.vec3(self.root_translation);
        for q in &self.rotations {
            out.quat(*q);
        }
        Ok(())
    }

    fn decode_body(r: &mut Reader<'_>) -> Result<Self, WireError> {
        let client_id = r.u32()?;
        let at = r.position();
        let n = r.u16()? as usize;
        if n == 0 || n > MAX_JOINTS {
            return Err(WireError::Field {
                at,
                field: "joint count",
                value: n as u64,
                reason: "must be in 1..=128",
            });
        }
        reserved_u16(r)?;
        let sequence = r.u64()?;
        let capture_time_s = r.f64()?;
        let root_translation = r.vec3()?;
        // Check the length before allocating for the rotations.
        if r.remaining() < 16 * n {
            return Err(WireError::Truncated {
                at: r.position(),
                needed: 16 * n - r.remaining(),
            });
        }
        let rotations = (0..n).map(|_| r.quat()).collect::<Result<_, _>>()?;
        Ok(Self {
            client_id,
            sequence,
            capture_time_s,
            root_translation,
            rotations,
        })
    }
}

impl StateDatagram {
    /// Size on the wire.
    pub fn encoded_len(&self) -> usize {
        STATE_HEADER_LEN + BYTES_PER_SEGMENT * self.segments.len()
    }

    /// Writes the datagram into `out` (cleared first). Fails on a segment count outside
    /// `1..=MAX_SEGMENTS`.
    pub fn encode_into(&self, out: &mut Vec<u8>) -> Result<(), WireError> {
        let n = self.segments.len();
        if n == 0 || n > MAX_SEGMENTS {
            return Err(WireError::Field {
                at: 10,
                field: "segment count",
                value: n as u64,
                reason: "must be in 1..=128",
            });
        }
        header(out, KIND_STATE);
        out.u16(self.character);
        out.u16(n as u16);
        out.u32(0);
        out.u64(self.step);
        out.f64(self.time_s);
        out.u64(self.state_hash);
        for s in &self.segments {
            out.vec3(s.origin_m);
            out.quat(s.rotation);
        }
        Ok(())
    }

    fn decode_body(r: &mut Reader<'_>) -> Result<Self, WireError> {
        let character = r.u16()?;
        let at = r.position();
        let n = r.u16()? as usize;
        if n == 0 || n > MAX_SEGMENTS {
            return Err(WireError::Field {
                at,
                field: "segment count",
                value: n as u64,
                reason: "must be in 1..=128",
            });
        }
        let at = r.position();
        let reserved = r.u32()?;
        if reserved != 0 {
            return Err(WireError::Field {
                at,
                field: "reserved",
                value: reserved.into(),
                reason: "must be 0",
            });
        }
        let step = r.u64()?;
        let time_s = r.f64()?;
        let state_hash = r.u64()?;
        let segments = read_poses(r, n)?;
        Ok(Self {
            character,
            step,
            time_s,
            state_hash,
            segments,
        })
    }
}

/// `n` poses (origin, rotation), refused whole when the datagram is too short for them.
fn read_poses(r: &mut Reader<'_>, n: usize) -> Result<Vec<SegmentPose>, WireError> {
    if r.remaining() < BYTES_PER_SEGMENT * n {
        return Err(WireError::Truncated {
            at: r.position(),
            needed: BYTES_PER_SEGMENT * n - r.remaining(),
        });
    }
    (0..n)
        .map(|_| {
            Ok(SegmentPose {
                origin_m: r.vec3()?,
                rotation: r.quat()?,
            })
        })
        .collect()
}

fn reserved_u16(r: &mut Reader<'_>) -> Result<(), WireError> {
    let at = r.position();
    let reserved = r.u16()?;
    if reserved == 0 {
        Ok(())
    } else {
        Err(WireError::Field {
            at,
            field: "reserved",
            value: reserved.into(),
            reason: "must be 0",
        })
    }
}

/// Decodes one datagram: header (magic, version, kind, reserved byte), then the kind's body,
/// which must end exactly where the bytes do.
pub fn decode_datagram(bytes: &[u8]) -> Result<Datagram, WireError> {
    if bytes.len() > MAX_DATAGRAM_LEN {
        return Err(WireError::TooLong {
            len: bytes.len(),
            limit: MAX_DATAGRAM_LEN,
        });
    }
    let mut r = Reader::new(bytes);
    r.header(MAGIC, VERSION)?;
    let at = r.position();
    let kind = r.u8()?;
    let at_reserved = r.position();
    let reserved = r.u8()?;
    if reserved != 0 {
        return Err(WireError::Field {
            at: at_reserved,
            field: "reserved",
            value: reserved.into(),
            reason: "must be 0",
        });
    }
    let datagram = match kind {
        KIND_SAMPLE => Datagram::Sample(SampleDatagram::decode_body(&mut r)?),
        KIND_STATE => Datagram::State(StateDatagram::decode_body(&mut r)?),
        KIND_OBJECTS => Datagram::Objects(ObjectsDatagram::decode_body(&mut r)?),
        kind => return Err(WireError::UnknownKind { at, kind }),
    };
    r.finish()?;
    Ok(datagram)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> SampleDatagram {
        SampleDatagram {
            client_id: 3,
            sequence: 41,
            capture_time_s: 12.5,
            root_translation: Vec3::new(1.0, 2.0, 3.0),
            rotations: vec![Quat::IDENTITY, Quat::from_rotation_y(0.5)],
        }
    }

    fn state() -> StateDatagram {
        StateDatagram {
            character: 1,
            step: 960,
            time_s: 2.0,
            state_hash: 0xdead_beef_0123_4567,
            segments: vec![
                SegmentPose {
                    origin_m: Vec3::Y,
                    rotation: Quat::from_rotation_x(0.1),
                };
                3
            ],
        }
    }

    #[test]
    fn both_kinds_round_trip_at_their_documented_sizes() {
        let mut out = Vec::new();
        sample().encode_into(&mut out).unwrap();
        assert_eq!(out.len(), 44 + 2 * 16);
        assert_eq!(&out[..8], b"KDCN\x03\x00\x01\x00");
        assert_eq!(decode_datagram(&out).unwrap(), Datagram::Sample(sample()));
        state().encode_into(&mut out).unwrap();
        assert_eq!(out.len(), 40 + 3 * 28);
        assert_eq!(decode_datagram(&out).unwrap(), Datagram::State(state()));
    }

    #[test]
    fn every_truncation_and_extension_is_an_error() {
        let mut out = Vec::new();
        for encoded in [
            {
                sample().encode_into(&mut out).unwrap();
                out.clone()
            },
            {
                state().encode_into(&mut out).unwrap();
                out.clone()
            },
        ] {
            for len in 0..encoded.len() {
                let err = decode_datagram(&encoded[..len]).unwrap_err();
                assert!(matches!(err, WireError::Truncated { .. }), "{len}: {err}");
            }
            let mut longer = encoded.clone();
            longer.push(0);
            assert!(matches!(
                decode_datagram(&longer),
                Err(WireError::TrailingBytes { .. })
            ));
        }
    }

    #[test]
    fn bad_header_fields_are_named() {
        let mut good = Vec::new();
        sample().encode_into(&mut good).unwrap();
        let cases: [(usize, u8, &str); 5] = [
            (0, b'X', "magic"),
            (4, 9, "version"),
            (6, 7, "kind 7"),
            (7, 1, "byte 7: reserved"),
            (12, 0, "joint count is 0"),
        ];
        for (at, value, expect) in cases {
            let mut bad = good.clone();
            bad[at] = value;
            if at == 12 {
                bad[13] = 0;
            }
            let err = decode_datagram(&bad).unwrap_err().to_string();
            assert!(err.contains(expect), "byte {at}: {err}");
        }
        let mut huge = good.clone();
        huge[12] = 0xff;
        huge[13] = 0xff;
        assert!(
            decode_datagram(&huge)
                .unwrap_err()
                .to_string()
                .contains("joint count")
        );
        assert!(matches!(
            decode_datagram(&vec![0; MAX_DATAGRAM_LEN + 1]),
            Err(WireError::TooLong { .. })
        ));
    }

    #[test]
    fn pseudo_random_garbage_never_panics_and_rarely_decodes() {
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut decoded = 0;
        for len in 0..2000 {
            let bytes: Vec<u8> = (0..len % 300)
                .map(|_| {
                    x ^= x << 13;
                    x ^= x >> 7;
                    x ^= x << 17;
                    x as u8
                })
                .collect();
            if decode_datagram(&bytes).is_ok() {
                decoded += 1;
            }
        }
        assert_eq!(decoded, 0);
        // Garbage behind a valid header is still rejected.
        let mut out = Vec::new();
        state().encode_into(&mut out).unwrap();
        out.truncate(8);
        out.extend_from_slice(&[0xAB; 100]);
        assert!(decode_datagram(&out).is_err());
    }

    #[test]
    fn encoding_rejects_empty_and_oversized_bodies() {
        let mut out = Vec::new();
        let mut s = sample();
        s.rotations.clear();
        assert!(s.encode_into(&mut out).is_err());
        s.rotations = vec![Quat::IDENTITY; MAX_JOINTS + 1];
        assert!(s.encode_into(&mut out).is_err());
        let mut st = state();
        st.segments = vec![SegmentPose::default(); MAX_SEGMENTS + 1];
        assert!(st.encode_into(&mut out).is_err());
        st.segments.truncate(MAX_SEGMENTS);
        st.encode_into(&mut out).unwrap();
        assert!(out.len() <= MAX_DATAGRAM_LEN);
    }
}
