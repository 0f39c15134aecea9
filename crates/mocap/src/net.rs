//! Socket helpers shared by the senders and the receivers.

use std::io::ErrorKind;
use std::net::{SocketAddr, ToSocketAddrs, UdpSocket};

use crate::{AllowedSenders, SourceCounters};

/// A UDP socket on an ephemeral local port of the right address family, connected to `to`.
pub(crate) fn connected_socket(to: impl ToSocketAddrs) -> std::io::Result<UdpSocket> {
    let to = to
        .to_socket_addrs()?
        .next()
        .ok_or_else(|| std::io::Error::new(ErrorKind::InvalidInput, "no address"))?;
    let local: SocketAddr = if to.is_ipv4() {
        (std::net::Ipv4Addr::UNSPECIFIED, 0).into()
    } else {
        (std::net::Ipv6Addr::UNSPECIFIED, 0).into()
    };
    let socket = UdpSocket::bind(local)?;
    socket.connect(to)?;
    Ok(socket)
}

/// Sends one datagram. "Connection refused" (an ICMP port-unreachable for an earlier datagram:
/// nobody is listening yet) is not an error for a live stream; it returns `Ok(false)`.
pub(crate) fn send_datagram(socket: &UdpSocket, bytes: &[u8]) -> std::io::Result<bool> {
    match socket.send(bytes) {
        Ok(_) => Ok(true),
        Err(err) if err.kind() == ErrorKind::ConnectionRefused => Ok(false),
        Err(err) => Err(err),
    }
}

/// Receives one datagram into `buffer` from a non-blocking `socket`: its length and sender, or
/// `None` when there is nothing more to read now (or the socket failed, which is logged for the
/// source called `name`). An ICMP "port unreachable" from an earlier send shows up as a reset
/// on some systems; it says nothing about the next datagram and is skipped.
pub(crate) fn receive_datagram(
    socket: &UdpSocket,
    buffer: &mut [u8],
    name: &str,
) -> Option<(usize, SocketAddr)> {
    loop {
        match socket.recv_from(buffer) {
            Ok(received) => return Some(received),
            Err(err) if err.kind() == ErrorKind::WouldBlock => return None,
            Err(err) if err.kind() == ErrorKind::ConnectionReset => {}
            Err(err) => {
                tracing::warn!(source = %name, %err, "UDP receive failed");
                return None;
            }
        }
    }
}

/// Whether a datagram from `from` may be handled by the receiver called `name`; one from a
/// sender not in `senders` is counted in `counters.foreign_sender` and dropped.
pub(crate) fn sender_allowed(
    senders: &AllowedSenders,
    from: SocketAddr,
    counters: &mut SourceCounters,
    name: &str,
) -> bool {
    let allowed = senders.permits(from.ip());
    if !allowed {
        counters.foreign_sender += 1;
        tracing::trace!(source = %name, %from, "dropped datagram from a sender not allowed");
    }
    allowed
}
