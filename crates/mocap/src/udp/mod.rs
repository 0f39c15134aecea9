//! kdcap's own UDP pose stream: the [`packet`] format (see `crates/mocap/PROTOCOL.md`), a
//! non-blocking [`UdpReceiver`] that is a [`LiveSource`](crate::LiveSource), and the matching
//! [`UdpSender`].

pub mod packet;
mod receiver;
mod sender;

pub use receiver::UdpReceiver;
pub use sender::{SendError, UdpSender};
