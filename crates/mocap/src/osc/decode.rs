//! Decoding OSC 1.0 packets without allocating: a packet is validated once, then read through
//! borrowed views.

/// Bundles nested deeper than this are rejected (a crafted packet cannot exhaust the stack).
pub const MAX_BUNDLE_DEPTH: usize = 16;

const BUNDLE_TAG: &[u8; 8] = b"#bundle\0";

/// Why bytes are not an OSC packet. `offset` is the byte offset into the datagram.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum OscError {
    /// A packet or bundle element of zero bytes.
    #[error("byte {offset}: empty OSC packet")]
    Empty {
        /// Where the empty packet starts.
        offset: usize,
    },
    /// A packet or element whose size is not a multiple of 4.
    #[error("byte {offset}: size {len} is not a multiple of 4")]
    Misaligned {
        /// Where it starts.
        offset: usize,
        /// Its size in bytes.
        len: usize,
    },
    /// Data ends before a value is complete.
    #[error("byte {offset}: truncated, {needed} more bytes expected")]
    Truncated {
        /// Where the value starts.
        offset: usize,
        /// Bytes the value needs.
        needed: usize,
    },
    /// A string has no NUL terminator before the data ends.
    #[error("byte {offset}: string is not NUL-terminated")]
    UnterminatedString {
        /// Where the string starts.
        offset: usize,
    },
    /// A string's padding is missing or not NUL bytes.
    #[error("byte {offset}: string padding is not NUL bytes up to a 4-byte boundary")]
    BadPadding {
        /// Where the string starts.
        offset: usize,
    },
    /// A string is not UTF-8.
    #[error("byte {offset}: string is not valid UTF-8")]
    NotUtf8 {
        /// Where the string starts.
        offset: usize,
    },
    /// A message address does not start with `/`.
    #[error("byte {offset}: address pattern must start with '/'")]
    BadAddress {
        /// Where the address starts.
        offset: usize,
    },
    /// A message has no type tag string (`,…`).
    #[error("byte {offset}: missing type tag string (must start with ',')")]
    MissingTypeTags {
        /// Where the type tags were expected.
        offset: usize,
    },
    /// A type tag this decoder does not know.
    #[error("byte {offset}: unknown type tag {tag:?}")]
    UnknownTypeTag {
        /// Where the tag is (inside the type tag string).
        offset: usize,
        /// The tag character.
        tag: char,
    },
    /// A blob or bundle element size is negative.
    #[error("byte {offset}: negative size {size}")]
    NegativeSize {
        /// Where the size is.
        offset: usize,
        /// The size read.
        size: i32,
    },
    /// Message arguments continue after the last type tag.
    #[error("byte {offset}: {extra} bytes after the last argument")]
    TrailingBytes {
        /// Where the extra bytes start.
        offset: usize,
        /// How many.
        extra: usize,
    },
    /// Bundles nest deeper than [`MAX_BUNDLE_DEPTH`].
    #[error("byte {offset}: bundles nested deeper than {MAX_BUNDLE_DEPTH}")]
    TooDeep {
        /// Where the too-deep bundle starts.
        offset: usize,
    },
}

/// One OSC argument, borrowed from the packet.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum OscArg<'a> {
    /// `i`: 32-bit integer.
    Int(i32),
    /// `f`: 32-bit float.
    Float(f32),
    /// `s` (or `S`, symbol): string.
    String(&'a str),
    /// `b`: blob.
    Blob(&'a [u8]),
    /// `h`: 64-bit integer.
    Long(i64),
    /// `d`: 64-bit float.
    Double(f64),
    /// `t`: NTP time tag.
    TimeTag(u64),
    /// `c`: an ASCII character sent as 32 bits.
    Char(u32),
    /// `r`: 32-bit RGBA colour.
    Rgba(u32),
    /// `m`: 4-byte MIDI message.
    Midi([u8; 4]),
    /// `T`.
    True,
    /// `F`.
    False,
    /// `N`.
    Nil,
    /// `I`.
    Infinitum,
    /// `[`: start of an array.
    ArrayBegin,
    /// `]`: end of an array.
    ArrayEnd,
}

impl OscArg<'_> {
    /// The value as `f32` if it is a number (`f`, `d`, `i`, `h`), for senders that are loose
    /// about float widths.
    pub fn as_f32(&self) -> Option<f32> {
        match *self {
            Self::Float(v) => Some(v),
            Self::Double(v) => Some(v as f32),
            Self::Int(v) => Some(v as f32),
            Self::Long(v) => Some(v as f32),
            _ => None,
        }
    }
}

/// A decoded packet: one message or a bundle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OscPacket<'a> {
    /// A message.
    Message(OscMessage<'a>),
    /// A bundle of elements.
    Bundle(OscBundle<'a>),
}

/// A message: address and arguments, borrowed from the packet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OscMessage<'a> {
    address: &'a str,
    /// Type tags after the leading ','.
    tags: &'a [u8],
    /// Offset of `tags` in the datagram, for error offsets.
    tags_offset: usize,
    args: &'a [u8],
    args_offset: usize,
}

impl<'a> OscMessage<'a> {
    /// The address pattern (`/VMC/Ext/Bone/Pos`).
    pub fn address(&self) -> &'a str {
        self.address
    }

    /// The type tags without the leading `,` (`"sfffffff"`).
    pub fn type_tags(&self) -> &'a [u8] {
        self.tags
    }

    /// The arguments in order. A message from [`parse_packet`] has been checked, so the
    /// iterator yields no errors for it.
    pub fn args(&self) -> OscArgs<'a> {
        OscArgs {
            tags: self.tags,
            tags_offset: self.tags_offset,
            reader: Reader::new(self.args, self.args_offset),
            failed: false,
        }
    }

    /// Parses one message from an element (after the caller checked it is not a bundle).
    fn parse(bytes: &'a [u8], offset: usize) -> Result<Self, OscError> {
        let mut reader = Reader::new(bytes, offset);
        let address_at = reader.offset();
        let address = reader.string()?;
        if !address.starts_with('/') {
            return Err(OscError::BadAddress { offset: address_at });
        }
        let tags_at = reader.offset();
        if reader.is_empty() {
            return Err(OscError::MissingTypeTags { offset: tags_at });
        }
        let tags = reader.string()?;
        let Some(tags) = tags.strip_prefix(',') else {
            return Err(OscError::MissingTypeTags { offset: tags_at });
        };
        Ok(Self {
            address,
            tags: tags.as_bytes(),
            tags_offset: tags_at + 1,
            args: reader.rest(),
            args_offset: reader.offset(),
        })
    }

    /// Reads every argument and checks nothing is left over.
    fn validate(&self) -> Result<(), OscError> {
        let mut args = self.args();
        for arg in &mut args {
            arg?;
        }
        if !args.reader.is_empty() {
            return Err(OscError::TrailingBytes {
                offset: args.reader.offset(),
                extra: args.reader.rest().len(),
            });
        }
        Ok(())
    }
}

/// The arguments of an [`OscMessage`].
#[derive(Debug, Clone)]
pub struct OscArgs<'a> {
    tags: &'a [u8],
    tags_offset: usize,
    reader: Reader<'a>,
    failed: bool,
}

impl<'a> Iterator for OscArgs<'a> {
    type Item = Result<OscArg<'a>, OscError>;

    fn next(&mut self) -> Option<Self::Item> {
        let (&tag, rest) = self.tags.split_first()?;
        if self.failed {
            return None;
        }
        let tag_at = self.tags_offset;
        self.tags = rest;
        self.tags_offset += 1;
        let r = &mut self.reader;
        let arg = match tag {
            b'i' => r.array::<4>().map(|b| OscArg::Int(i32::from_be_bytes(b))),
            b'f' => r.array::<4>().map(|b| OscArg::Float(f32::from_be_bytes(b))),
            b's' | b'S' => r.string().map(OscArg::String),
            b'b' => r.blob().map(OscArg::Blob),
            b'h' => r.array::<8>().map(|b| OscArg::Long(i64::from_be_bytes(b))),
            b'd' => r
                .array::<8>()
                .map(|b| OscArg::Double(f64::from_be_bytes(b))),
            b't' => r
                .array::<8>()
                .map(|b| OscArg::TimeTag(u64::from_be_bytes(b))),
            b'c' => r.array::<4>().map(|b| OscArg::Char(u32::from_be_bytes(b))),
            b'r' => r.array::<4>().map(|b| OscArg::Rgba(u32::from_be_bytes(b))),
            b'm' => r.array::<4>().map(OscArg::Midi),
            b'T' => Ok(OscArg::True),
            b'F' => Ok(OscArg::False),
            b'N' => Ok(OscArg::Nil),
            b'I' => Ok(OscArg::Infinitum),
            b'[' => Ok(OscArg::ArrayBegin),
            b']' => Ok(OscArg::ArrayEnd),
            other => Err(OscError::UnknownTypeTag {
                offset: tag_at,
                tag: char::from(other),
            }),
        };
        self.failed = arg.is_err();
        Some(arg)
    }
}

/// A bundle: a time tag and elements, borrowed from the packet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OscBundle<'a> {
    time_tag: u64,
    content: &'a [u8],
    content_offset: usize,
    depth: usize,
}

impl<'a> OscBundle<'a> {
    /// The NTP time tag (seconds since 1900 in the high 32 bits, fraction in the low 32;
    /// [`TIME_TAG_IMMEDIATELY`](super::TIME_TAG_IMMEDIATELY) means "now").
    pub fn time_tag(&self) -> u64 {
        self.time_tag
    }

    /// The elements in order (messages and nested bundles). A bundle from [`parse_packet`] has
    /// been checked, so the iterator yields no errors for it.
    pub fn elements(&self) -> OscElements<'a> {
        OscElements {
            reader: Reader::new(self.content, self.content_offset),
            depth: self.depth + 1,
            failed: false,
        }
    }
}

/// The elements of an [`OscBundle`].
#[derive(Debug, Clone)]
pub struct OscElements<'a> {
    reader: Reader<'a>,
    depth: usize,
    failed: bool,
}

impl<'a> Iterator for OscElements<'a> {
    type Item = Result<OscPacket<'a>, OscError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.failed || self.reader.is_empty() {
            return None;
        }
        let item = self.next_element();
        self.failed = item.is_err();
        Some(item)
    }
}

impl<'a> OscElements<'a> {
    fn next_element(&mut self) -> Result<OscPacket<'a>, OscError> {
        let size_at = self.reader.offset();
        let size = i32::from_be_bytes(self.reader.array::<4>()?);
        let len = usize::try_from(size).map_err(|_| OscError::NegativeSize {
            offset: size_at,
            size,
        })?;
        let offset = self.reader.offset();
        let bytes = self.reader.take(len)?;
        packet_at(bytes, offset, self.depth)
    }
}

/// Decodes and fully checks one OSC packet (a UDP datagram's payload). Total: any byte string
/// gives a packet or an error, never a panic, and no allocation.
pub fn parse_packet(bytes: &[u8]) -> Result<OscPacket<'_>, OscError> {
    let packet = packet_at(bytes, 0, 0)?;
    validate(&packet)?;
    Ok(packet)
}

fn validate(packet: &OscPacket<'_>) -> Result<(), OscError> {
    match packet {
        OscPacket::Message(message) => message.validate(),
        OscPacket::Bundle(bundle) => {
            for element in bundle.elements() {
                validate(&element?)?;
            }
            Ok(())
        }
    }
}

fn packet_at(bytes: &[u8], offset: usize, depth: usize) -> Result<OscPacket<'_>, OscError> {
    if bytes.is_empty() {
        return Err(OscError::Empty { offset });
    }
    if !bytes.len().is_multiple_of(4) {
        return Err(OscError::Misaligned {
            offset,
            len: bytes.len(),
        });
    }
    if !bytes.starts_with(BUNDLE_TAG) {
        return OscMessage::parse(bytes, offset).map(OscPacket::Message);
    }
    if depth >= MAX_BUNDLE_DEPTH {
        return Err(OscError::TooDeep { offset });
    }
    let mut reader = Reader::new(bytes, offset);
    reader.take(BUNDLE_TAG.len())?;
    let time_tag = u64::from_be_bytes(reader.array::<8>()?);
    Ok(OscPacket::Bundle(OscBundle {
        time_tag,
        content: reader.rest(),
        content_offset: reader.offset(),
        depth,
    }))
}

/// A cursor over part of a datagram that knows its absolute offset.
#[derive(Debug, Clone)]
struct Reader<'a> {
    bytes: &'a [u8],
    offset: usize,
}

impl<'a> Reader<'a> {
    fn new(bytes: &'a [u8], offset: usize) -> Self {
        Self { bytes, offset }
    }

    fn offset(&self) -> usize {
        self.offset
    }

    fn is_empty(&self) -> bool {
        self.bytes.is_empty()
    }

    fn rest(&self) -> &'a [u8] {
        self.bytes
    }

    fn take(&mut self, len: usize) -> Result<&'a [u8], OscError> {
        if len > self.bytes.len() {
            return Err(OscError::Truncated {
                offset: self.offset,
                needed: len,
            });
        }
        let (head, tail) = self.bytes.split_at(len);
        self.bytes = tail;
        self.offset += len;
        Ok(head)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], OscError> {
        let mut out = [0; N];
        out.copy_from_slice(self.take(N)?);
        Ok(out)
    }

    /// A NUL-terminated string padded with NULs to a multiple of 4 bytes.
    fn string(&mut self) -> Result<&'a str, OscError> {
        let start = self.offset;
        let nul = self
            .bytes
            .iter()
            .position(|&b| b == 0)
            .ok_or(OscError::UnterminatedString { offset: start })?;
        let padded = (nul + 4) & !3;
        if padded > self.bytes.len() || self.bytes[nul..padded].iter().any(|&b| b != 0) {
            return Err(OscError::BadPadding { offset: start });
        }
        let text = std::str::from_utf8(&self.bytes[..nul])
            .map_err(|_| OscError::NotUtf8 { offset: start })?;
        self.take(padded)?;
        Ok(text)
    }

    /// An `int32` size, that many bytes, NUL padding to a multiple of 4.
    fn blob(&mut self) -> Result<&'a [u8], OscError> {
        let size_at = self.offset;
        let size = i32::from_be_bytes(self.array::<4>()?);
        let len = usize::try_from(size).map_err(|_| OscError::NegativeSize {
            offset: size_at,
            size,
        })?;
        let data_at = self.offset;
        let padded = len.checked_add(3).map_or(usize::MAX, |n| n & !3);
        if padded > self.bytes.len() {
            return Err(OscError::Truncated {
                offset: data_at,
                needed: padded,
            });
        }
        let data = self.take(padded)?;
        if data[len..].iter().any(|&b| b != 0) {
            return Err(OscError::BadPadding { offset: data_at });
        }
        Ok(&data[..len])
    }
}
