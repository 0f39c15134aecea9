//! Networked actors for kdcap: remote performers stream their samples to one server, which
//! owns the single simulation and sends the consistent state back (the paper's tug of war
//! across a continent).
//!
//! Layer 4: above `kdcap-scene` (the [`World`](kdcap_scene::World) the server steps) and
//! `kdcap-mocap` (live sources, conditioning); it must not depend on rendering or UI. Tokio
//! and QUIC (`quinn`) stay inside this crate: the simulation runs synchronously on its own
//! thread and meets the network through channels.
//!
//! - Wire format ([`datagram`], [`control`], `crates/net/PROTOCOL.md`): unreliable datagrams
//!   for samples (uplink) and states (downlink), one reliable stream for session control.
//! - [`Server`]: binds, prints its token and certificate fingerprint, assigns each joining
//!   actor a character, feeds it through a [`NetSource`], and broadcasts the state.
//! - [`run_client`]: joins with the token and a pinned fingerprint, syncs clocks, streams a
//!   [`ClientSource`], records what it receives ([`ClientReport`]).
//!
//! ```
//! use kdcap_net::datagram::{decode_datagram, SampleDatagram};
//! let sample = SampleDatagram { client_id: 1, rotations: vec![glam::Quat::IDENTITY], ..Default::default() };
//! let mut bytes = Vec::new();
//! sample.encode_into(&mut bytes)?;
//! assert_eq!(decode_datagram(&bytes)?, kdcap_net::datagram::Datagram::Sample(sample));
//! assert!(decode_datagram(b"garbage").is_err());
//! # Ok::<(), kdcap_net::WireError>(())
//! ```

mod client;
mod client_source;
pub mod clock;
pub mod control;
pub mod datagram;
mod error;
mod net_source;
mod pacing;
mod report;
mod server;
mod skeleton_codec;
pub mod tls;
mod wire;

pub use client::{ClientConfig, DEFAULT_RECEIVER_RATE_HZ, ViewFeed, run_client};
pub use client_source::ClientSource;
pub use error::NetError;
pub use net_source::NetSource;
pub use report::{ClientLinkReport, ClientReport, ReceivedCharacter, ServerReport, StepHash};
pub use server::{Server, ServerConfig};
pub use wire::WireError;
