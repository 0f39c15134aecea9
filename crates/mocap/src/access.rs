//! Who may drive a live receiver: the address it binds and the senders it listens to.
//!
//! The UDP and VMC streams carry no authentication — whoever can reach the port can drive
//! the character. So a receiver binds loopback unless told otherwise, and drops (and counts,
//! [`SourceCounters::foreign_sender`](crate::SourceCounters)) every datagram whose source
//! address is not on its allow-list. Loopback senders (`127.0.0.1`, `::1`) are always allowed;
//! binding another interface needs the senders named ([`ReceiverAccess::new`]), or `any`
//! spelled out.

use std::net::{IpAddr, Ipv4Addr, SocketAddr};

/// Why a receiver's bind address and allow-list do not go together.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum AccessError {
    /// A non-loopback bind without any sender named.
    #[error(
        "--bind {0}: the live receivers are unauthenticated, so binding beyond loopback needs the senders named: --allow-sender IP (repeatable), or --allow-sender any to accept every sender that can reach the port"
    )]
    OpenBindWithoutSenders(IpAddr),
    /// An allow-list entry that is neither an IP address nor `any`.
    #[error("--allow-sender `{0}`: expected an IP address (e.g. 192.168.1.20) or `any`")]
    BadSender(String),
}

/// The senders a receiver accepts datagrams from.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub enum AllowedSenders {
    /// Loopback (`127.0.0.1`, `::1`) only.
    #[default]
    Loopback,
    /// Loopback and these addresses.
    Listed(Vec<IpAddr>),
    /// Every sender that can reach the port.
    Any,
}

impl AllowedSenders {
    /// The allow-list of `--allow-sender` values: IP addresses, or `any`; none: loopback only.
    pub fn parse<S: AsRef<str>>(entries: &[S]) -> Result<Self, AccessError> {
        let mut listed = Vec::with_capacity(entries.len());
        for entry in entries {
            let entry = entry.as_ref().trim();
            if entry.eq_ignore_ascii_case("any") {
                return Ok(Self::Any);
            }
            let ip = entry
                .parse::<IpAddr>()
                .map_err(|_| AccessError::BadSender(entry.to_owned()))?;
            listed.push(ip);
        }
        Ok(if listed.is_empty() {
            Self::Loopback
        } else {
            Self::Listed(listed)
        })
    }

    /// Whether a datagram from `sender` is accepted. An IPv4 sender seen on an IPv6 socket
    /// (`::ffff:a.b.c.d`) is judged by its IPv4 address.
    pub fn permits(&self, sender: IpAddr) -> bool {
        let sender = sender.to_canonical();
        let is_local = sender == IpAddr::V4(Ipv4Addr::LOCALHOST)
            || sender == IpAddr::V6(std::net::Ipv6Addr::LOCALHOST);
        match self {
            Self::Any => true,
            Self::Loopback => is_local,
            Self::Listed(ips) => is_local || ips.iter().any(|ip| ip.to_canonical() == sender),
        }
    }
}

/// The address a receiver binds and the senders it accepts.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReceiverAccess {
    bind: IpAddr,
    senders: AllowedSenders,
}

impl Default for ReceiverAccess {
    /// Bound to `127.0.0.1`, loopback senders only.
    fn default() -> Self {
        Self {
            bind: IpAddr::V4(Ipv4Addr::LOCALHOST),
            senders: AllowedSenders::Loopback,
        }
    }
}

impl ReceiverAccess {
    /// Binding `bind`, accepting `senders`. A bind beyond loopback with loopback senders only
    /// is refused: it would open the port to the network and then drop everything from it.
    pub fn new(bind: IpAddr, senders: AllowedSenders) -> Result<Self, AccessError> {
        if !bind.is_loopback() && senders == AllowedSenders::Loopback {
            return Err(AccessError::OpenBindWithoutSenders(bind));
        }
        Ok(Self { bind, senders })
    }

    /// From the command line's `--bind` (default `127.0.0.1`) and `--allow-sender` values.
    pub fn from_flags<S: AsRef<str>>(
        bind: Option<IpAddr>,
        senders: &[S],
    ) -> Result<Self, AccessError> {
        let bind = bind.unwrap_or(IpAddr::V4(Ipv4Addr::LOCALHOST));
        Self::new(bind, AllowedSenders::parse(senders)?)
    }

    /// The socket address to bind for `port`.
    pub fn socket_addr(&self, port: u16) -> SocketAddr {
        SocketAddr::new(self.bind, port)
    }

    /// The senders accepted.
    pub fn senders(&self) -> &AllowedSenders {
        &self.senders
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ip(text: &str) -> IpAddr {
        text.parse().unwrap()
    }

    #[test]
    fn loopback_is_the_default_and_an_open_bind_needs_senders() {
        let access = ReceiverAccess::default();
        assert!(access.socket_addr(9763).ip().is_loopback());
        assert!(access.senders().permits(ip("127.0.0.1")));
        assert!(access.senders().permits(ip("::1")));
        assert!(!access.senders().permits(ip("127.0.0.2")));
        assert!(!access.senders().permits(ip("192.168.1.20")));
        let none: [&str; 0] = [];
        let err = ReceiverAccess::from_flags(Some(ip("0.0.0.0")), &none).unwrap_err();
        assert!(err.to_string().contains("unauthenticated"), "{err}");
    }

    #[test]
    fn listed_and_any_senders() {
        let access = ReceiverAccess::from_flags(Some(ip("0.0.0.0")), &["192.168.1.20"]).unwrap();
        assert!(access.senders().permits(ip("192.168.1.20")));
        assert!(access.senders().permits(ip("::ffff:192.168.1.20")));
        assert!(access.senders().permits(ip("127.0.0.1")));
        assert!(!access.senders().permits(ip("192.168.1.21")));
        let any = ReceiverAccess::from_flags(Some(ip("::")), &["any"]).unwrap();
        assert!(any.senders().permits(ip("10.1.2.3")));
        let err = AllowedSenders::parse(&["192.168.1"]).unwrap_err();
        assert!(err.to_string().contains("`192.168.1`"), "{err}");
    }
}
