//! OSC 1.0 (Open Sound Control), the transport of the VMC protocol: a total, allocation-free
//! [`parse_packet`] for messages and (nested) bundles, and the small encoder the VMC sender uses.
//!
//! OSC is big-endian and 4-byte aligned: strings are NUL-terminated and padded with NULs to a
//! multiple of 4; blobs are an `int32` size and that many bytes, padded likewise; a bundle is
//! `#bundle\0`, a 64-bit NTP time tag, then elements each prefixed by an `int32` size.

mod decode;
mod encode;

pub use decode::{
    MAX_BUNDLE_DEPTH, OscArg, OscArgs, OscBundle, OscElements, OscError, OscMessage, OscPacket,
    parse_packet,
};
pub use encode::{append_element, begin_bundle, encode_bundle_message, encode_message};

/// The time tag that means "immediately" (OSC 1.0).
pub const TIME_TAG_IMMEDIATELY: u64 = 1;
