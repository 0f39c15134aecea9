//! Little-endian byte reading and writing with bounds checks: the primitives of the datagram
//! and control-message codecs. Reading never panics; it reports where the bytes ran out.

use glam::{Quat, Vec3};

/// Why bytes could not be decoded. Offsets are byte offsets into the datagram or message.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum WireError {
    /// The bytes ended before a field did.
    #[error("byte {at}: truncated, {needed} more bytes needed")]
    Truncated {
        /// Where the field starts.
        at: usize,
        /// Bytes missing.
        needed: usize,
    },
    /// The first bytes are not the kdcap-net magic `KDCN`.
    #[error("byte 0: bad magic {found:02x?}, expected \"KDCN\"")]
    BadMagic {
        /// The first four bytes.
        found: [u8; 4],
    },
    /// A protocol version this code does not speak.
    #[error("byte {at}: unsupported protocol version {version}, expected {expected}")]
    UnsupportedVersion {
        /// Where the version is.
        at: usize,
        /// The version found.
        version: u16,
        /// The version this code speaks.
        expected: u16,
    },
    /// An unknown datagram or message kind.
    #[error("byte {at}: unknown kind {kind}")]
    UnknownKind {
        /// Where the kind byte is.
        at: usize,
        /// The kind found.
        kind: u8,
    },
    /// A field holds a value outside its range.
    #[error("byte {at}: {field} is {value}, {reason}")]
    Field {
        /// Where the field is.
        at: usize,
        /// The field's name.
        field: &'static str,
        /// The value found.
        value: u64,
        /// What it must be.
        reason: &'static str,
    },
    /// The whole datagram or message is larger than allowed (or its length field says so).
    #[error("{len} bytes exceed the limit of {limit}")]
    TooLong {
        /// Its length.
        len: usize,
        /// The limit.
        limit: usize,
    },
    /// The bytes go on after the last field.
    #[error("byte {at}: {extra} unexpected bytes after the last field")]
    TrailingBytes {
        /// Where the extra bytes start.
        at: usize,
        /// How many.
        extra: usize,
    },
    /// A string field is not UTF-8.
    #[error("byte {at}: {field} is not UTF-8")]
    NotUtf8 {
        /// Where the string starts.
        at: usize,
        /// The field's name.
        field: &'static str,
    },
}

/// A cursor over received bytes.
#[derive(Debug)]
pub(crate) struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    pub(crate) fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, at: 0 }
    }

    pub(crate) fn position(&self) -> usize {
        self.at
    }

    pub(crate) fn remaining(&self) -> usize {
        self.bytes.len() - self.at
    }

    pub(crate) fn take(&mut self, n: usize) -> Result<&'a [u8], WireError> {
        let rest = &self.bytes[self.at..];
        if rest.len() < n {
            return Err(WireError::Truncated {
                at: self.at,
                needed: n - rest.len(),
            });
        }
        self.at += n;
        Ok(&rest[..n])
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], WireError> {
        let mut out = [0; N];
        out.copy_from_slice(self.take(N)?);
        Ok(out)
    }

    pub(crate) fn u8(&mut self) -> Result<u8, WireError> {
        Ok(self.array::<1>()?[0])
    }

    pub(crate) fn u16(&mut self) -> Result<u16, WireError> {
        self.array().map(u16::from_le_bytes)
    }

    pub(crate) fn u32(&mut self) -> Result<u32, WireError> {
        self.array().map(u32::from_le_bytes)
    }

    pub(crate) fn u64(&mut self) -> Result<u64, WireError> {
        self.array().map(u64::from_le_bytes)
    }

    pub(crate) fn f32(&mut self) -> Result<f32, WireError> {
        self.array().map(f32::from_le_bytes)
    }

    pub(crate) fn f64(&mut self) -> Result<f64, WireError> {
        self.array().map(f64::from_le_bytes)
    }

    pub(crate) fn vec3(&mut self) -> Result<Vec3, WireError> {
        Ok(Vec3::new(self.f32()?, self.f32()?, self.f32()?))
    }

    pub(crate) fn quat(&mut self) -> Result<Quat, WireError> {
        Ok(Quat::from_xyzw(
            self.f32()?,
            self.f32()?,
            self.f32()?,
            self.f32()?,
        ))
    }

    /// A string: u32 byte length (at most `limit`), then UTF-8.
    pub(crate) fn string(
        &mut self,
        field: &'static str,
        limit: usize,
    ) -> Result<String, WireError> {
        let at = self.at;
        let len = self.u32()? as usize;
        if len > limit {
            return Err(WireError::Field {
                at,
                field,
                value: len as u64,
                reason: "longer than allowed",
            });
        }
        let bytes = self.take(len)?;
        String::from_utf8(bytes.to_vec()).map_err(|_| WireError::NotUtf8 { at, field })
    }

    /// Checks the magic and the version at the start.
    pub(crate) fn header(&mut self, magic: [u8; 4], version: u16) -> Result<(), WireError> {
        let found = self.array::<4>()?;
        if found != magic {
            return Err(WireError::BadMagic { found });
        }
        let at = self.at;
        let found = self.u16()?;
        if found != version {
            return Err(WireError::UnsupportedVersion {
                at,
                version: found,
                expected: version,
            });
        }
        Ok(())
    }

    /// Fails if bytes are left over.
    pub(crate) fn finish(&self) -> Result<(), WireError> {
        match self.remaining() {
            0 => Ok(()),
            extra => Err(WireError::TrailingBytes { at: self.at, extra }),
        }
    }
}

/// Appends little-endian fields to a byte buffer.
pub(crate) trait Writer {
    fn put(&mut self, bytes: &[u8]);

    fn u8(&mut self, v: u8) {
        self.put(&[v]);
    }
    fn u16(&mut self, v: u16) {
        self.put(&v.to_le_bytes());
    }
    fn u32(&mut self, v: u32) {
        self.put(&v.to_le_bytes());
    }
    fn u64(&mut self, v: u64) {
        self.put(&v.to_le_bytes());
    }
    fn f32(&mut self, v: f32) {
        self.put(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.put(&v.to_le_bytes());
    }
    fn vec3(&mut self, v: Vec3) {
        for c in v.to_array() {
            self.f32(c);
        }
    }
    fn quat(&mut self, q: Quat) {
        for c in q.to_array() {
            self.f32(c);
        }
    }
    fn string(&mut self, s: &str) {
        self.u32(s.len() as u32);
        self.put(s.as_bytes());
    }
}

impl Writer for Vec<u8> {
    fn put(&mut self, bytes: &[u8]) {
        self.extend_from_slice(bytes);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_what_was_written_and_reports_truncation() {
        let mut out = Vec::new();
        out.u16(7);
        out.f64(1.5);
        out.string("héllo");
        let mut r = Reader::new(&out);
        assert_eq!(r.u16().unwrap(), 7);
        assert_eq!(r.f64().unwrap(), 1.5);
        assert_eq!(r.string("name", 64).unwrap(), "héllo");
        r.finish().unwrap();
        let mut r = Reader::new(&out[..5]);
        r.u16().unwrap();
        assert_eq!(r.f64(), Err(WireError::Truncated { at: 2, needed: 5 }));
    }

    #[test]
    fn strings_are_limited_and_checked() {
        let mut out = Vec::new();
        out.string("abcdef");
        let err = Reader::new(&out).string("name", 3).unwrap_err();
        assert!(
            matches!(err, WireError::Field { field: "name", .. }),
            "{err}"
        );
        let mut bad = Vec::new();
        bad.u32(2);
        bad.put(&[0xff, 0xfe]);
        assert_eq!(
            Reader::new(&bad).string("name", 8),
            Err(WireError::NotUtf8 {
                at: 0,
                field: "name"
            })
        );
    }
}
