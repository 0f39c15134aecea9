//! The session-control messages on the one reliable bidirectional QUIC stream (byte layout in
//! `crates/net/PROTOCOL.md`). Each message is a frame: a u32 length, then that many bytes of
//! body (a kind byte and the kind's fields). [`decode_control`] is pure and total.

use kdcap_mocap::Skeleton;

use crate::datagram::{MAGIC, VERSION};
use crate::skeleton_codec::{read_skeleton, write_skeleton};
use crate::wire::{Reader, WireError, Writer};

/// The largest control frame body, bytes (the scene description is the big one).
pub const MAX_CONTROL_LEN: usize = 1 << 20;
/// The longest token, character name or reason, bytes.
pub const MAX_SHORT_STRING: usize = 256;

/// One session-control message.
#[derive(Debug, Clone, PartialEq)]
pub enum ControlMessage {
    /// Client → server, first message: the credentials, the character wanted (its name, or
    /// its index in the scene as decimal text) and the skeleton the client's samples will be
    /// on. Carries the magic and protocol version.
    Join {
        /// The session token.
        token: String,
        /// Name or index of the character.
        character: String,
        /// The client's own skeleton (a clip's, a script's): the server builds the character
        /// on it. `None` (a receiver that takes the character's): the character stays as it is.
        skeleton: Option<Skeleton>,
    },
    /// Server → client: the join is accepted.
    Welcome(Welcome),
    /// Server → client: the join is refused (the server closes the connection after it).
    Refused {
        /// Why, in words.
        reason: String,
    },
    /// Either way: a clock probe, answered by a [`ControlMessage::Pong`].
    Ping {
        /// Echoed in the pong.
        id: u32,
        /// The sender's clock when sent, seconds.
        sent_s: f64,
    },
    /// The answer to a ping: the three times NTP needs.
    Pong {
        /// The ping's id.
        id: u32,
        /// The ping's `sent_s` (pinger's clock).
        ping_sent_s: f64,
        /// When the ping arrived (answerer's clock).
        received_s: f64,
        /// When the pong left (answerer's clock).
        replied_s: f64,
    },
    /// Client → server: leaving; the character keeps its last pose.
    Leave {
        /// Why, in words.
        reason: String,
    },
    /// Server → client: another join took this client's character over (the server allows
    /// take-over: `kdcap serve --allow-takeover`); the server closes the connection after it.
    Replaced {
        /// Why, in words.
        reason: String,
    },
    /// Server → client: the session is over.
    End {
        /// The last step simulated.
        step: u64,
        /// The state hash after it.
        state_hash: u64,
    },
}

/// What a client learns when its join is accepted.
#[derive(Debug, Clone, PartialEq)]
pub struct Welcome {
    /// The id its sample datagrams must carry.
    pub client_id: u32,
    /// The character's index in the scene.
    pub character: u16,
    /// The character's name.
    pub character_name: String,
    /// The scene file's text, as the server loaded it.
    pub scene_text: String,
    /// The character's skeleton (what its samples must be on).
    pub skeleton: Skeleton,
    /// `kdcap_mocap::udp::packet::skeleton_id` of that skeleton.
    pub skeleton_id: u32,
    /// Physics step, seconds.
    pub physics_dt_s: f64,
    /// The server sends the state every this many steps.
    pub state_every_steps: u16,
}

const KIND_JOIN: u8 = 1;
const KIND_WELCOME: u8 = 2;
const KIND_REFUSED: u8 = 3;
const KIND_PING: u8 = 4;
const KIND_PONG: u8 = 5;
const KIND_LEAVE: u8 = 6;
const KIND_END: u8 = 7;
const KIND_REPLACED: u8 = 8;

/// Truncates `s` to at most `limit` bytes on a character boundary.
pub(crate) fn clipped(s: &str, limit: usize) -> &str {
    let mut end = s.len().min(limit);
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    &s[..end]
}

impl ControlMessage {
    /// The message as a frame (length prefix included). Short strings longer than
    /// [`MAX_SHORT_STRING`] are clipped; a body over [`MAX_CONTROL_LEN`] is an error.
    pub fn encode(&self) -> Result<Vec<u8>, WireError> {
        let mut body = Vec::new();
        let short = |s: &str| clipped(s, MAX_SHORT_STRING).to_owned();
        match self {
            Self::Join {
                token,
                character,
                skeleton,
            } => {
                body.u8(KIND_JOIN);
                body.put(&MAGIC);
                body.u16(VERSION);
                body.string(&short(token));
                body.string(&short(character));
                match skeleton {
                    Some(skeleton) => {
                        body.u8(1);
                        write_skeleton(&mut body, skeleton)?;
                    }
                    None => body.u8(0),
                }
            }
            Self::Welcome(w) => {
                body.u8(KIND_WELCOME);
                body.u16(VERSION);
                body.u32(w.client_id);
                body.u16(w.character);
                body.string(&short(&w.character_name));
                body.string(&w.scene_text);
                write_skeleton(&mut body, &w.skeleton)?;
                body.u32(w.skeleton_id);
                body.f64(w.physics_dt_s);
                body.u16(w.state_every_steps);
            }
            Self::Refused { reason } => {
                body.u8(KIND_REFUSED);
                body.string(&short(reason));
            }
            Self::Ping { id, sent_s } => {
                body.u8(KIND_PING);
                body.u32(*id);
                body.f64(*sent_s);
            }
            Self::Pong {
                id,
                ping_sent_s,
                received_s,
                replied_s,
            } => {
                body.u8(KIND_PONG);
                body.u32(*id);
                body.f64(*ping_sent_s);
                body.f64(*received_s);
                body.f64(*replied_s);
            }
            Self::Leave { reason } => {
                body.u8(KIND_LEAVE);
                body.string(&short(reason));
            }
            Self::Replaced { reason } => {
                body.u8(KIND_REPLACED);
                body.string(&short(reason));
            }
            Self::End { step, state_hash } => {
                body.u8(KIND_END);
                body.u64(*step);
                body.u64(*state_hash);
            }
        }
        if body.len() > MAX_CONTROL_LEN {
            return Err(WireError::TooLong {
                len: body.len(),
                limit: MAX_CONTROL_LEN,
            });
        }
        let mut frame = Vec::with_capacity(4 + body.len());
        frame.u32(body.len() as u32);
        frame.extend_from_slice(&body);
        Ok(frame)
    }
}

/// The body length a frame's 4-byte prefix announces, checked against [`MAX_CONTROL_LEN`].
pub fn frame_body_len(prefix: [u8; 4]) -> Result<usize, WireError> {
    let len = u32::from_le_bytes(prefix) as usize;
    if len == 0 {
        return Err(WireError::Truncated { at: 4, needed: 1 });
    }
    if len > MAX_CONTROL_LEN {
        return Err(WireError::TooLong {
            len,
            limit: MAX_CONTROL_LEN,
        });
    }
    Ok(len)
}

/// Decodes one frame body (without its length prefix).
pub fn decode_control(body: &[u8]) -> Result<ControlMessage, WireError> {
    if body.len() > MAX_CONTROL_LEN {
        return Err(WireError::TooLong {
            len: body.len(),
            limit: MAX_CONTROL_LEN,
        });
    }
    let mut r = Reader::new(body);
    let kind = r.u8()?;
    let message = match kind {
        KIND_JOIN => {
            r.header(MAGIC, VERSION)?;
            let token = r.string("token", MAX_SHORT_STRING)?;
            let character = r.string("character", MAX_SHORT_STRING)?;
            let at = r.position();
            let skeleton = match r.u8()? {
                0 => None,
                1 => Some(read_skeleton(&mut r)?),
                flag => {
                    return Err(WireError::Field {
                        at,
                        field: "skeleton flag",
                        value: flag.into(),
                        reason: "must be 0 or 1",
                    });
                }
            };
            ControlMessage::Join {
                token,
                character,
                skeleton,
            }
        }
        KIND_WELCOME => {
            let at = r.position();
            let version = r.u16()?;
            if version != VERSION {
                return Err(WireError::UnsupportedVersion {
                    at,
                    version,
                    expected: VERSION,
                });
            }
            ControlMessage::Welcome(Welcome {
                client_id: r.u32()?,
                character: r.u16()?,
                character_name: r.string("character name", MAX_SHORT_STRING)?,
                scene_text: r.string("scene text", MAX_CONTROL_LEN)?,
                skeleton: read_skeleton(&mut r)?,
                skeleton_id: r.u32()?,
                physics_dt_s: r.f64()?,
                state_every_steps: r.u16()?,
            })
        }
        KIND_REFUSED => ControlMessage::Refused {
            reason: r.string("reason", MAX_SHORT_STRING)?,
        },
        KIND_PING => ControlMessage::Ping {
            id: r.u32()?,
            sent_s: r.f64()?,
        },
        KIND_PONG => ControlMessage::Pong {
            id: r.u32()?,
            ping_sent_s: r.f64()?,
            received_s: r.f64()?,
            replied_s: r.f64()?,
        },
        KIND_LEAVE => ControlMessage::Leave {
            reason: r.string("reason", MAX_SHORT_STRING)?,
        },
        KIND_REPLACED => ControlMessage::Replaced {
            reason: r.string("reason", MAX_SHORT_STRING)?,
        },
        KIND_END => ControlMessage::End {
            step: r.u64()?,
            state_hash: r.u64()?,
        },
        kind => return Err(WireError::UnknownKind { at: 0, kind }),
    };
    r.finish()?;
    Ok(message)
}

/// Reads one control message from a QUIC receive stream; `Ok(None)` when the peer finished
/// the stream cleanly between messages.
pub(crate) async fn read_message(
    stream: &mut quinn::RecvStream,
) -> Result<Option<ControlMessage>, crate::NetError> {
    let mut prefix = [0; 4];
    match stream.read_exact(&mut prefix).await {
        Ok(()) => {}
        Err(quinn::ReadExactError::FinishedEarly(0)) => return Ok(None),
        Err(e) => return Err(crate::NetError::Stream(e.to_string())),
    }
    let len = frame_body_len(prefix)?;
    let mut body = vec![0; len];
    stream
        .read_exact(&mut body)
        .await
        .map_err(|e| crate::NetError::Stream(e.to_string()))?;
    Ok(Some(decode_control(&body)?))
}

/// Writes one control message to a QUIC send stream.
pub(crate) async fn write_message(
    stream: &mut quinn::SendStream,
    message: &ControlMessage,
) -> Result<(), crate::NetError> {
    let frame = message.encode()?;
    stream
        .write_all(&frame)
        .await
        .map_err(|e| crate::NetError::Stream(e.to_string()))
}

#[cfg(test)]
mod tests {
    use glam::Vec3;
    use kdcap_mocap::{Channel, Joint};

    use super::*;

    fn two_joints() -> Skeleton {
        Skeleton {
            joints: vec![
                Joint {
                    name: "Hips".into(),
                    parent: None,
                    offset: Vec3::ZERO,
                    channels: vec![Channel::Xposition, Channel::Zrotation],
                    end_site: None,
                },
                Joint {
                    name: "Head".into(),
                    parent: Some(0),
                    offset: Vec3::Y,
                    channels: vec![],
                    end_site: Some(Vec3::new(0.0, 0.1, 0.0)),
                },
            ],
        }
    }

    fn all() -> Vec<ControlMessage> {
        vec![
            ControlMessage::Join {
                token: "abc123".into(),
                character: "left".into(),
                skeleton: Some(two_joints()),
            },
            ControlMessage::Join {
                token: "abc123".into(),
                character: "0".into(),
                skeleton: None,
            },
            ControlMessage::Welcome(Welcome {
                client_id: 2,
                character: 1,
                character_name: "right".into(),
                scene_text: "(characters: [])".into(),
                skeleton: two_joints(),
                skeleton_id: 0xfeed,
                physics_dt_s: 1.0 / 480.0,
                state_every_steps: 4,
            }),
            ControlMessage::Refused {
                reason: "wrong token".into(),
            },
            ControlMessage::Ping {
                id: 9,
                sent_s: 1.25,
            },
            ControlMessage::Pong {
                id: 9,
                ping_sent_s: 1.25,
                received_s: 100.0,
                replied_s: 100.001,
            },
            ControlMessage::Leave {
                reason: "bye".into(),
            },
            ControlMessage::Replaced {
                reason: "taken over".into(),
            },
            ControlMessage::End {
                step: 14_400,
                state_hash: 77,
            },
        ]
    }

    #[test]
    fn every_message_round_trips_and_every_truncation_fails() {
        for message in all() {
            let frame = message.encode().unwrap();
            let len = frame_body_len(frame[..4].try_into().unwrap()).unwrap();
            assert_eq!(len, frame.len() - 4);
            let body = &frame[4..];
            assert_eq!(decode_control(body).unwrap(), message);
            for cut in 0..body.len() {
                assert!(
                    decode_control(&body[..cut]).is_err(),
                    "{message:?} cut at {cut}"
                );
            }
            let mut longer = body.to_vec();
            longer.push(1);
            assert!(matches!(
                decode_control(&longer),
                Err(WireError::TrailingBytes { .. })
            ));
        }
    }

    #[test]
    fn limits_and_versions_are_enforced() {
        assert!(matches!(
            frame_body_len((MAX_CONTROL_LEN as u32 + 1).to_le_bytes()),
            Err(WireError::TooLong { .. })
        ));
        assert!(frame_body_len([0; 4]).is_err());
        let long = ControlMessage::Refused {
            reason: "é".repeat(MAX_SHORT_STRING),
        };
        let frame = long.encode().unwrap();
        let ControlMessage::Refused { reason } = decode_control(&frame[4..]).unwrap() else {
            panic!("not a refusal");
        };
        assert!(reason.len() <= MAX_SHORT_STRING && reason.starts_with('é'));
        let mut join = all()[0].encode().unwrap();
        join[4 + 5] = 2; // version 2: before the join carried the client's skeleton
        let err = decode_control(&join[4..]).unwrap_err();
        assert!(
            matches!(err, WireError::UnsupportedVersion { version: 2, .. }),
            "{err}"
        );
        assert!(matches!(
            decode_control(&[99]),
            Err(WireError::UnknownKind { kind: 99, .. })
        ));
    }
}
