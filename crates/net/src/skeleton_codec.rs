//! The skeleton in the welcome message (layout in `crates/net/PROTOCOL.md`).

use glam::Vec3;
use kdcap_mocap::{Channel, Joint, Skeleton};

use crate::control::{MAX_SHORT_STRING, clipped};
use crate::datagram::MAX_JOINTS;
use crate::wire::{Reader, WireError, Writer};

const CHANNELS: [Channel; 6] = [
    Channel::Xposition,
    Channel::Yposition,
    Channel::Zposition,
    Channel::Xrotation,
    Channel::Yrotation,
    Channel::Zrotation,
];
const NO_PARENT: u16 = u16::MAX;

/// Joint count (u16); per joint: name, parent index (u16, `0xFFFF` for the root), offset,
/// channel count (u8) and codes (u8: 0–2 X/Y/Z position, 3–5 X/Y/Z rotation), end site flag
/// (u8) and offset.
pub(crate) fn write_skeleton(out: &mut Vec<u8>, skeleton: &Skeleton) -> Result<(), WireError> {
    let n = skeleton.joints.len();
    if n == 0 || n > MAX_JOINTS {
        return Err(WireError::Field {
            at: 0,
            field: "skeleton joint count",
            value: n as u64,
            reason: "must be in 1..=128",
        });
    }
    out.u16(n as u16);
    for joint in &skeleton.joints {
        out.string(clipped(&joint.name, MAX_SHORT_STRING));
        out.u16(joint.parent.map_or(NO_PARENT, |p| p as u16));
        out.vec3(joint.offset);
        out.u8(joint.channels.len().min(CHANNELS.len()) as u8);
        for c in joint.channels.iter().take(CHANNELS.len()) {
            out.u8(CHANNELS.iter().position(|k| k == c).unwrap_or(0) as u8);
        }
        match joint.end_site {
            Some(end) => {
                out.u8(1);
                out.vec3(end);
            }
            None => out.u8(0),
        }
    }
    Ok(())
}

pub(crate) fn read_skeleton(r: &mut Reader<'_>) -> Result<Skeleton, WireError> {
    let at = r.position();
    let n = r.u16()? as usize;
    if n == 0 || n > MAX_JOINTS {
        return Err(WireError::Field {
            at,
            field: "skeleton joint count",
            value: n as u64,
            reason: "must be in 1..=128",
        });
    }
    let mut joints = Vec::with_capacity(n);
    for j in 0..n {
        let name = r.string("joint name", MAX_SHORT_STRING)?;
        let at = r.position();
        let parent = match r.u16()? {
            NO_PARENT if j == 0 => None,
            p if j > 0 && (p as usize) < j => Some(p as usize),
            p => {
                return Err(WireError::Field {
                    at,
                    field: "joint parent",
                    value: p.into(),
                    reason: "the root has none, others an earlier joint",
                });
            }
        };
        let offset: Vec3 = r.vec3()?;
        let at = r.position();
        let count = r.u8()? as usize;
        if count > CHANNELS.len() {
            return Err(WireError::Field {
                at,
                field: "channel count",
                value: count as u64,
                reason: "at most 6",
            });
        }
        let mut channels = Vec::with_capacity(count);
        for _ in 0..count {
            let at = r.position();
            let code = r.u8()?;
            let channel = CHANNELS.get(code as usize).ok_or(WireError::Field {
                at,
                field: "channel",
                value: code.into(),
                reason: "must be 0..=5",
            })?;
            channels.push(*channel);
        }
        let at = r.position();
        let end_site = match r.u8()? {
            0 => None,
            1 => Some(r.vec3()?),
            flag => {
                return Err(WireError::Field {
                    at,
                    field: "end site flag",
                    value: flag.into(),
                    reason: "must be 0 or 1",
                });
            }
        };
        joints.push(Joint {
            name,
            parent,
            offset,
            channels,
            end_site,
        });
    }
    Ok(Skeleton { joints })
}
