//! The downlink objects datagram (kind 3, layout in `crates/net/PROTOCOL.md`): the body poses
//! of a run of the scene's objects at one simulation step, 40 to a datagram.

use super::{BYTES_PER_SEGMENT, KIND_OBJECTS, SegmentPose, header, reserved_u16};
use crate::wire::{Reader, WireError, Writer};

/// Bytes of an objects datagram before its object poses.
pub const OBJECTS_HEADER_LEN: usize = 40;
/// The most object poses one objects datagram carries: 40 + 28 · 40 = 1160 bytes fit QUIC's
/// smallest path datagram limit (~1200); a scene with more objects sends several.
pub const MAX_OBJECTS_PER_DATAGRAM: usize = 40;
/// The most objects a scene of a session may have (their indices are `u16` on the wire).
pub const MAX_OBJECTS: usize = 4096;

/// The poses of a run of the scene's objects (`first .. first + poses.len()` in scene order)
/// at one simulation step, downlink.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ObjectsDatagram {
    /// Physics steps since the session started.
    pub step: u64,
    /// Simulated time, seconds.
    pub time_s: f64,
    /// The whole world's state hash after `step` (the same as the states of that step).
    pub state_hash: u64,
    /// The index of the first object carried.
    pub first: u16,
    /// How many objects the scene has (`first + poses.len() <= total`).
    pub total: u16,
    /// Each object's body pose (`origin_m`: its body position, world), in scene order.
    pub poses: Vec<SegmentPose>,
}

impl ObjectsDatagram {
    /// Size on the wire.
    pub fn encoded_len(&self) -> usize {
        OBJECTS_HEADER_LEN + BYTES_PER_SEGMENT * self.poses.len()
    }

    /// Writes the datagram into `out` (cleared first). Fails on a pose count outside
    /// `1..=MAX_OBJECTS_PER_DATAGRAM`, a total over `MAX_OBJECTS`, or a run past the total.
    pub fn encode_into(&self, out: &mut Vec<u8>) -> Result<(), WireError> {
        let n = self.poses.len();
        check_objects(10, self.first, n, self.total, 12)?;
        header(out, KIND_OBJECTS);
        out.u16(self.first);
        out.u16(n as u16);
        out.u16(self.total);
        out.u16(0);
        out.u64(self.step);
        out.f64(self.time_s);
        out.u64(self.state_hash);
        for p in &self.poses {
            out.vec3(p.origin_m);
            out.quat(p.rotation);
        }
        Ok(())
    }

    pub(super) fn decode_body(r: &mut Reader<'_>) -> Result<Self, WireError> {
        let first = r.u16()?;
        let at_count = r.position();
        let n = r.u16()? as usize;
        let at_total = r.position();
        let total = r.u16()?;
        check_objects(at_count, first, n, total, at_total)?;
        reserved_u16(r)?;
        let step = r.u64()?;
        let time_s = r.f64()?;
        let state_hash = r.u64()?;
        let poses = super::read_poses(r, n)?;
        Ok(Self {
            step,
            time_s,
            state_hash,
            first,
            total,
            poses,
        })
    }
}

/// The counts of an objects datagram: `1..=MAX_OBJECTS_PER_DATAGRAM` poses, a total of at
/// most `MAX_OBJECTS`, the run inside the total (`at_*`: where the fields sit, for errors).
fn check_objects(
    at_count: usize,
    first: u16,
    n: usize,
    total: u16,
    at_total: usize,
) -> Result<(), WireError> {
    if n == 0 || n > MAX_OBJECTS_PER_DATAGRAM {
        return Err(WireError::Field {
            at: at_count,
            field: "object count",
            value: n as u64,
            reason: "must be in 1..=40",
        });
    }
    if usize::from(total) > MAX_OBJECTS {
        return Err(WireError::Field {
            at: at_total,
            field: "object total",
            value: total.into(),
            reason: "must be at most 4096",
        });
    }
    if usize::from(first) + n > usize::from(total) {
        return Err(WireError::Field {
            at: at_total,
            field: "object total",
            value: total.into(),
            reason: "must be at least the first object's index plus the count",
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use glam::{Quat, Vec3};

    use super::*;
    use crate::datagram::{Datagram, decode_datagram};

    fn objects() -> ObjectsDatagram {
        ObjectsDatagram {
            step: 960,
            time_s: 2.0,
            state_hash: 0xdead_beef_0123_4567,
            first: 40,
            total: 42,
            poses: vec![
                SegmentPose {
                    origin_m: Vec3::new(0.5, 1.0, -2.0),
                    rotation: Quat::from_rotation_z(0.3),
                },
                SegmentPose::default(),
            ],
        }
    }

    #[test]
    fn round_trips_at_its_documented_size() {
        let mut out = Vec::new();
        objects().encode_into(&mut out).unwrap();
        assert_eq!(out.len(), 40 + 2 * 28);
        assert_eq!(objects().encoded_len(), out.len());
        assert_eq!(&out[6..16], &[3, 0, 40, 0, 2, 0, 42, 0, 0, 0]);
        assert_eq!(decode_datagram(&out).unwrap(), Datagram::Objects(objects()));
    }

    #[test]
    fn every_truncation_and_extension_is_an_error() {
        let mut encoded = Vec::new();
        objects().encode_into(&mut encoded).unwrap();
        for len in 0..encoded.len() {
            let err = decode_datagram(&encoded[..len]).unwrap_err();
            assert!(matches!(err, WireError::Truncated { .. }), "{len}: {err}");
        }
        encoded.push(0);
        assert!(matches!(
            decode_datagram(&encoded),
            Err(WireError::TrailingBytes { .. })
        ));
    }

    #[test]
    fn bad_object_counts_are_named() {
        let mut good = Vec::new();
        objects().encode_into(&mut good).unwrap();
        // (byte, little-endian u16 written there, what the error names)
        let cases: [(usize, u16, &str); 5] = [
            (10, 0, "object count is 0"),
            (10, 41, "object count is 41"),
            (12, 4097, "object total is 4097"),
            (12, 41, "object total is 41, must be at least"),
            (14, 1, "reserved"),
        ];
        for (at, value, expect) in cases {
            let mut bad = good.clone();
            bad[at..at + 2].copy_from_slice(&value.to_le_bytes());
            let err = decode_datagram(&bad).unwrap_err().to_string();
            assert!(err.contains(expect), "byte {at}: {err}");
        }
        // A count that is in range but does not match the length.
        let mut short = good.clone();
        short[10] = 1;
        assert!(matches!(
            decode_datagram(&short),
            Err(WireError::TrailingBytes { .. })
        ));
    }

    #[test]
    fn garbage_behind_its_header_never_decodes() {
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut out = Vec::new();
        objects().encode_into(&mut out).unwrap();
        for len in 8..400 {
            out.truncate(8);
            out.extend((0..len).map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                x as u8
            }));
            assert!(
                decode_datagram(&out).is_err(),
                "{len} garbage bytes decoded"
            );
        }
    }

    #[test]
    fn encoding_rejects_empty_oversized_and_overrunning_runs() {
        let mut out = Vec::new();
        let mut o = objects();
        o.poses.clear();
        assert!(o.encode_into(&mut out).is_err());
        o.poses = vec![SegmentPose::default(); MAX_OBJECTS_PER_DATAGRAM + 1];
        o.total = 1000;
        assert!(o.encode_into(&mut out).is_err());
        o.poses.truncate(MAX_OBJECTS_PER_DATAGRAM);
        o.encode_into(&mut out).unwrap();
        assert!(out.len() <= 1200, "{} bytes", out.len());
        o.total = 79;
        assert!(o.encode_into(&mut out).is_err(), "the run passes the total");
    }
}
