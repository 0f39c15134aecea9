//! Writing OSC 1.0 messages and bundles into a reusable byte buffer.

use super::OscArg;

/// Appends one message (address, type tags, arguments) to `out`.
///
/// Strings are written up to their first NUL byte (OSC strings cannot hold one).
pub fn encode_message(out: &mut Vec<u8>, address: &str, args: &[OscArg<'_>]) {
    put_string(out, address);
    let tags_at = out.len();
    out.push(b',');
    for arg in args {
        out.push(tag_of(arg));
    }
    out.push(0);
    pad(out, tags_at);
    for arg in args {
        match *arg {
            OscArg::Int(v) => out.extend_from_slice(&v.to_be_bytes()),
            OscArg::Float(v) => out.extend_from_slice(&v.to_be_bytes()),
            OscArg::String(s) => put_string(out, s),
            OscArg::Blob(b) => {
                let len = i32::try_from(b.len()).unwrap_or(i32::MAX);
                out.extend_from_slice(&len.to_be_bytes());
                let at = out.len();
                out.extend_from_slice(&b[..len as usize]);
                pad(out, at);
            }
            OscArg::Long(v) => out.extend_from_slice(&v.to_be_bytes()),
            OscArg::Double(v) => out.extend_from_slice(&v.to_be_bytes()),
            OscArg::TimeTag(v) => out.extend_from_slice(&v.to_be_bytes()),
            OscArg::Char(v) | OscArg::Rgba(v) => out.extend_from_slice(&v.to_be_bytes()),
            OscArg::Midi(v) => out.extend_from_slice(&v),
            OscArg::True
            | OscArg::False
            | OscArg::Nil
            | OscArg::Infinitum
            | OscArg::ArrayBegin
            | OscArg::ArrayEnd => {}
        }
    }
}

/// Appends a bundle header (`#bundle\0` and the time tag) to `out`; follow it with elements.
pub fn begin_bundle(out: &mut Vec<u8>, time_tag: u64) {
    out.extend_from_slice(b"#bundle\0");
    out.extend_from_slice(&time_tag.to_be_bytes());
}

/// Appends one message as a size-prefixed bundle element to `out`.
pub fn encode_bundle_message(out: &mut Vec<u8>, address: &str, args: &[OscArg<'_>]) {
    let size_at = out.len();
    out.extend_from_slice(&[0; 4]);
    encode_message(out, address, args);
    let size = (out.len() - size_at - 4) as i32;
    out[size_at..size_at + 4].copy_from_slice(&size.to_be_bytes());
}

/// Appends already-encoded `element` bytes (a message or a bundle) as a size-prefixed element.
pub fn append_element(out: &mut Vec<u8>, element: &[u8]) {
    out.extend_from_slice(&(element.len() as i32).to_be_bytes());
    out.extend_from_slice(element);
}

fn tag_of(arg: &OscArg<'_>) -> u8 {
    match arg {
        OscArg::Int(_) => b'i',
        OscArg::Float(_) => b'f',
        OscArg::String(_) => b's',
        OscArg::Blob(_) => b'b',
        OscArg::Long(_) => b'h',
        OscArg::Double(_) => b'd',
        OscArg::TimeTag(_) => b't',
        OscArg::Char(_) => b'c',
        OscArg::Rgba(_) => b'r',
        OscArg::Midi(_) => b'm',
        OscArg::True => b'T',
        OscArg::False => b'F',
        OscArg::Nil => b'N',
        OscArg::Infinitum => b'I',
        OscArg::ArrayBegin => b'[',
        OscArg::ArrayEnd => b']',
    }
}

fn put_string(out: &mut Vec<u8>, s: &str) {
    let at = out.len();
    let text = s.split('\0').next().unwrap_or_default();
    out.extend_from_slice(text.as_bytes());
    out.push(0);
    pad(out, at);
}

/// NUL bytes until the data written since `start` is a multiple of 4 long.
fn pad(out: &mut Vec<u8>, start: usize) {
    while !(out.len() - start).is_multiple_of(4) {
        out.push(0);
    }
}
