//! BVH (Biovision hierarchy) files: reading, writing.
//!
//! The reader accepts every rotation order, any subset of position and rotation channels on any
//! joint, End Sites, CRLF or LF, tabs or spaces, exponent notation and keywords in any case.
//! Errors say `LINE:COL: what was expected`. It never panics, bounds nesting at
//! [`MAX_NESTING_DEPTH`], joints at [`MAX_JOINTS`], frames at [`MAX_FRAMES`] and files at
//! [`MAX_BVH_BYTES`], and never allocates from a header's claims.
//!
//! ```
//! use kdcap_mocap::bvh::{parse_bvh, to_bvh_string};
//! let text = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 4 Xposition Yposition Zposition Yrotation\n \
//!     JOINT Head\n {\n  OFFSET 0 10 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.0083333\n1 90 0 90\n";
//! let clip = parse_bvh(text)?;
//! let world = clip.pose(0).forward_kinematics(clip.skeleton());
//! assert!((world.positions[1] - glam::Vec3::new(1.0, 100.0, 0.0)).length() < 1e-5);
//! assert_eq!(parse_bvh(&to_bvh_string(&clip))?, clip);
//! let err = parse_bvh("HIERARCHY\nROOT Hips\n{\n OFFSET 0 zero 0").unwrap_err();
//! assert_eq!(err.to_string(), "4:11: expected the Y offset (a finite number), found `zero`");
//! # Ok::<(), kdcap_mocap::BvhError>(())
//! ```

mod error;
mod lexer;
mod read;
mod write;

use std::io::Read as _;
use std::path::Path;

pub use error::{BvhError, BvhFileError};
pub use read::{MAX_FRAMES, MAX_JOINTS, MAX_NESTING_DEPTH, parse_bvh, parse_bvh_bytes};
pub use write::{to_bvh_string, write_bvh};

use crate::Clip;

/// The largest BVH file read, bytes (a long capture is tens of megabytes).
pub const MAX_BVH_BYTES: u64 = 128 << 20;

/// Reads and parses a BVH file of at most [`MAX_BVH_BYTES`] (a larger one, or one that never
/// ends such as `/dev/zero`, is refused after reading one byte past the limit); errors name
/// the path (`PATH:LINE:COL: message`).
pub fn read_bvh_file(path: impl AsRef<Path>) -> Result<Clip, BvhFileError> {
    let path = path.as_ref();
    let io = |error| BvhFileError::Io {
        path: path.to_owned(),
        error,
    };
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(io)?
        .take(MAX_BVH_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_BVH_BYTES {
        return Err(BvhFileError::TooLarge {
            path: path.to_owned(),
            limit_bytes: MAX_BVH_BYTES,
        });
    }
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
