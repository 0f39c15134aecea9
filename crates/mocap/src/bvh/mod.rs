//! BVH (Biovision hierarchy) files: reading, writing.
//!
//! The reader accepts every rotation order, any subset of position and rotation channels on any
//! joint, End Sites, CRLF or LF, tabs or spaces, exponent notation and keywords in any case.
//! Errors say `LINE:COL: what was expected`. It never panics, bounds nesting at
//! [`MAX_NESTING_DEPTH`] and never allocates from a header's claims.

mod error;
mod lexer;
mod read;
mod write;

use std::path::Path;

pub use error::{BvhError, BvhFileError};
pub use read::{MAX_NESTING_DEPTH, parse_bvh, parse_bvh_bytes};
pub use write::{to_bvh_string, write_bvh};

use crate::Clip;

/// Reads and parses a BVH file; errors name the path (`PATH:LINE:COL: message`).
pub fn read_bvh_file(path: impl AsRef<Path>) -> Result<Clip, BvhFileError> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|error| BvhFileError::Io {
        path: path.to_owned(),
        error,
    })?;
    parse_bvh_bytes(&bytes).map_err(|error| BvhFileError::Parse {
        path: path.to_owned(),
        error,
    })
}

/// Writes `clip` to a BVH file.
pub fn write_bvh_file(clip: &Clip, path: impl AsRef<Path>) -> Result<(), BvhFileError> {
    let path = path.as_ref();
    std::fs::write(path, to_bvh_string(clip)).map_err(|error| BvhFileError::Io {
        path: path.to_owned(),
        error,
    })
}
