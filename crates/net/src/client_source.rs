//! What a client streams: a clip, the stand-in performer, or a live UDP/VMC receiver.

use std::path::PathBuf;
use std::str::FromStr;

use kdcap_mocap::udp::{UdpReceiver, packet::skeleton_id};
use kdcap_mocap::vmc::{VmcConfig, VmcReceiver};
use kdcap_mocap::{ClockSync, LiveSource, ReceiverAccess, Skeleton};
use kdcap_scene::{SourceOverride, SourceSpec, open_source};

use crate::NetError;

/// A client's performance source (`--source`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ClientSource {
    /// `clip:FILE`: a BVH clip replayed in real time, looping.
    Clip(PathBuf),
    /// `standin:NAME` or `standin:FILE`: the stand-in performer playing a built-in script
    /// (`tug_of_war`, `stroll`, …) or a script file (RON), looping.
    Standin(PathBuf),
    /// `udp:PORT`: kdcap pose packets received on a local UDP port (`kdcap mocap stream`);
    /// bound and filtered by the client's [`ReceiverAccess`].
    Udp(u16),
    /// `vmc:PORT`: VMC (OSC) bone messages received on a local UDP port, positions in metres;
    /// bound and filtered by the client's [`ReceiverAccess`].
    Vmc(u16),
}

impl FromStr for ClientSource {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        let (kind, rest) = text.split_once(':').ok_or_else(|| {
            format!("`{text}`: expected clip:FILE, standin:FILE, udp:PORT or vmc:PORT")
        })?;
        let port = |p: &str| {
            p.parse::<u16>()
                .map_err(|e| format!("`{text}`: port `{p}`: {e}"))
        };
        match kind {
            "clip" if !rest.is_empty() => Ok(Self::Clip(rest.into())),
            "standin" if !rest.is_empty() => Ok(Self::Standin(rest.into())),
            "udp" => port(rest).map(Self::Udp),
            "vmc" => port(rest).map(Self::Vmc),
            _ => Err(format!(
                "`{text}`: expected clip:FILE, standin:FILE, udp:PORT or vmc:PORT"
            )),
        }
    }
}

/// Which clock an opened source is polled with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum SourceClock {
    /// Playback: seconds since the stream started at this monotonic time.
    SinceStart(f64),
    /// Receivers: the process's monotonic clock itself.
    Monotonic,
}

impl ClientSource {
    /// Whether the source is a receiver of samples from another program (whose rate the
    /// client cannot vouch for), rather than a playback it makes itself.
    pub fn is_receiver(&self) -> bool {
        matches!(self, Self::Udp(_) | Self::Vmc(_))
    }

    /// The source in place of a scene character's in a local run (`kdcap run --source`): a
    /// clip or script as the scene would name it, `vmc:PORT` on the humanoid skeleton,
    /// `udp:PORT` on the skeleton of the character's scene source.
    pub fn scene_override(&self) -> SourceOverride {
        match self {
            Self::Clip(path) => SourceOverride::Spec(SourceSpec::Clip(path.clone())),
            Self::Standin(path) => SourceOverride::Spec(Self::standin_spec(path)),
            Self::Udp(port) => SourceOverride::UdpOnSceneSkeleton(*port),
            Self::Vmc(port) => SourceOverride::Spec(SourceSpec::Vmc { port: *port }),
        }
    }

    /// `standin:NAME|FILE`: a built-in script by name unless a file of that name exists.
    fn standin_spec(path: &std::path::Path) -> SourceSpec {
        let name = path.to_string_lossy();
        let builtin = kdcap_performer::builtin_script(&name).is_some();
        if builtin && !path.exists() {
            SourceSpec::StandIn(name.into_owned())
        } else {
            SourceSpec::Performance(path.to_owned())
        }
    }

    /// Opens a clip or script (`None` for a receiver): what the client plays, on its own
    /// skeleton, which the join sends the server.
    pub(crate) fn open_playback(&self) -> Result<Option<Box<dyn LiveSource>>, NetError> {
        let spec = match self {
            Self::Clip(path) => SourceSpec::Clip(path.clone()),
            Self::Standin(path) => Self::standin_spec(path),
            Self::Udp(_) | Self::Vmc(_) => return Ok(None),
        };
        Ok(Some(open_source(&spec, None)?.source))
    }

    /// The source to stream for a character on `skeleton` (the welcome's): the `playback`
    /// opened before the join, which must be on that skeleton (the server built the character
    /// on it), or a receiver taking it as its own, bound and filtered by `access`.
    pub(crate) fn open(
        &self,
        playback: Option<Box<dyn LiveSource>>,
        skeleton: &Skeleton,
        start_s: f64,
        access: &ReceiverAccess,
    ) -> Result<(Box<dyn LiveSource>, SourceClock), NetError> {
        let receiver_error = |port: u16, e: std::io::Error| NetError::Socket {
            what: format!("binding UDP {}", access.socket_addr(port)),
            source: e,
        };
        if let Some(source) = playback {
            if source.skeleton() != skeleton {
                let (found, id) = (skeleton_id(source.skeleton()), skeleton_id(skeleton));
                return Err(NetError::Source(format!(
                    "{} is on another skeleton ({} joints, id {found:08x}) than the character ({} joints, id {id:08x})",
                    source.name(),
                    source.skeleton().joint_count(),
                    skeleton.joint_count()
                )));
            }
            return Ok((source, SourceClock::SinceStart(start_s)));
        }
        match self {
            Self::Udp(port) => {
                let receiver = UdpReceiver::bind(
                    access.socket_addr(*port),
                    skeleton.clone(),
                    ClockSync::EstimateOffset,
                )
                .map_err(|e| receiver_error(*port, e))?
                .allowing(access.senders().clone());
                Ok((Box::new(receiver), SourceClock::Monotonic))
            }
            Self::Vmc(port) => {
                let receiver = VmcReceiver::bind(
                    access.socket_addr(*port),
                    skeleton.clone(),
                    VmcConfig::default(),
                )
                .map_err(|e| receiver_error(*port, e))?
                .allowing(access.senders().clone());
                Ok((Box::new(receiver), SourceClock::Monotonic))
            }
            Self::Clip(_) | Self::Standin(_) => Err(NetError::Source(format!(
                "{self:?}: a clip or script is opened before the join"
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sources_parse_and_bad_ones_say_why() {
        assert_eq!(
            "clip:a.bvh".parse::<ClientSource>().unwrap(),
            ClientSource::Clip("a.bvh".into())
        );
        assert_eq!(
            "standin:x/y.ron".parse::<ClientSource>().unwrap(),
            ClientSource::Standin("x/y.ron".into())
        );
        assert_eq!(
            "udp:9763".parse::<ClientSource>().unwrap(),
            ClientSource::Udp(9763)
        );
        assert_eq!(
            "vmc:39539".parse::<ClientSource>().unwrap(),
            ClientSource::Vmc(39539)
        );
        for bad in ["clip:", "udp:x", "udp:70000", "tape:1", "nothing"] {
            let err = bad.parse::<ClientSource>().unwrap_err();
            assert!(err.contains(bad), "{err}");
        }
    }

    #[test]
    fn receivers_bind_loopback_unless_told() {
        let skeleton = Skeleton { joints: vec![] };
        for source in [ClientSource::Udp(0), ClientSource::Vmc(0)] {
            let (opened, _) = source
                .open(None, &skeleton, 0.0, &ReceiverAccess::default())
                .unwrap();
            let port: u16 = opened.name()[4..].parse().unwrap();
            // Bound to 127.0.0.1 only: the port is still free on another loopback address.
            std::net::UdpSocket::bind(("127.0.0.2", port))
                .unwrap_or_else(|e| panic!("{}: {e}", opened.name()));
        }
    }
}
