//! Errors of the BVH reader and writer.

use std::path::PathBuf;

/// What is wrong with a BVH text, and where (1-based line and byte column).
///
/// Displays as `LINE:COL: message`; [`BvhFileError`] puts the path in front.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BvhError {
    /// A token other than the one the grammar needs here.
    #[error("{line}:{col}: expected {expected}, found `{found}`")]
    Unexpected {
        /// Line of the token.
        line: usize,
        /// Column of the token.
        col: usize,
        /// What the grammar needs here.
        expected: &'static str,
        /// The token found (escaped, shortened).
        found: String,
    },
    /// The input ends where the grammar needs more.
    #[error("{line}:{col}: expected {expected}, found end of file")]
    UnexpectedEnd {
        /// Line where the input ends.
        line: usize,
        /// Column where the input ends.
        col: usize,
        /// What the grammar needs here.
        expected: &'static str,
    },
    /// A `CHANNELS` entry that is not one of the six BVH channel names.
    #[error(
        "{line}:{col}: unknown channel `{name}` (expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation)"
    )]
    UnknownChannel {
        /// Line of the channel name.
        line: usize,
        /// Column of the channel name.
        col: usize,
        /// The name found (escaped, shortened).
        name: String,
    },
    /// A token that should be a finite number (within `f32` range) and is not.
    #[error("{line}:{col}: expected {expected} (a finite number), found `{found}`")]
    BadNumber {
        /// Line of the token.
        line: usize,
        /// Column of the token.
        col: usize,
        /// Which number the grammar needs here.
        expected: &'static str,
        /// The token found (escaped, shortened).
        found: String,
    },
    /// The `Frames:` value is not a non-negative whole number.
    #[error("{line}:{col}: expected a non-negative whole frame count, found `{found}`")]
    FrameCount {
        /// Line of the value.
        line: usize,
        /// Column of the value.
        col: usize,
        /// The token found (escaped, shortened).
        found: String,
    },
    /// `Frame Time:` is not positive.
    #[error("{line}:{col}: expected a positive frame time in seconds, found `{found}`")]
    FrameTime {
        /// Line of the value.
        line: usize,
        /// Column of the value.
        col: usize,
        /// The token found (escaped, shortened).
        found: String,
    },
    /// A motion row with more or fewer values than the hierarchy has channels.
    #[error(
        "{line}:{col}: frame {frame} has {found} values, expected {expected} (one per channel)"
    )]
    ValueCount {
        /// Line of the row.
        line: usize,
        /// Column where the row ends short, or of the first extra value.
        col: usize,
        /// 0-based frame index.
        frame: usize,
        /// Channels in the hierarchy.
        expected: usize,
        /// Values found on the row.
        found: usize,
    },
    /// The file ends before the number of frames `Frames:` declared.
    #[error(
        "{line}:{col}: expected {declared} frames as declared by `Frames:`, the file ends after {found}"
    )]
    MissingFrames {
        /// Line where the input ends.
        line: usize,
        /// Column where the input ends.
        col: usize,
        /// Frames declared.
        declared: usize,
        /// Frames present.
        found: usize,
    },
    /// Data after the declared number of frames.
    #[error(
        "{line}:{col}: expected end of file after the {declared} frames declared by `Frames:`, found `{found}`"
    )]
    TrailingData {
        /// Line of the extra data.
        line: usize,
        /// Column of the extra data.
        col: usize,
        /// Frames declared.
        declared: usize,
        /// The token found (escaped, shortened).
        found: String,
    },
    /// Joints nested deeper than the reader accepts.
    #[error("{line}:{col}: joints nested more than {max_depth} levels deep")]
    TooDeep {
        /// Line of the joint that is too deep.
        line: usize,
        /// Column of that joint.
        col: usize,
        /// The deepest nesting accepted.
        max_depth: usize,
    },
    /// A hierarchy with more joints than the reader accepts.
    #[error("{line}:{col}: more than {max_joints} joints (the most a hierarchy may have)")]
    TooManyJoints {
        /// Line of the first joint too many.
        line: usize,
        /// Column of that joint.
        col: usize,
        /// The most joints accepted.
        max_joints: usize,
    },
    /// `Frames:` declares more frames than the reader accepts.
    #[error("{line}:{col}: {declared} frames declared, more than the {max_frames} a clip may have")]
    TooManyFrames {
        /// Line of the frame count.
        line: usize,
        /// Column of the frame count.
        col: usize,
        /// Frames declared.
        declared: usize,
        /// The most frames accepted.
        max_frames: usize,
    },
    /// A hierarchy without any channel declares frames of motion.
    #[error("{line}:{col}: {declared} frames declared but the hierarchy has no channels")]
    FramesWithoutChannels {
        /// Line of the frame count.
        line: usize,
        /// Column of the frame count.
        col: usize,
        /// Frames declared.
        declared: usize,
    },
    /// A joint name that is not valid UTF-8.
    #[error("{line}:{col}: joint name is not valid UTF-8")]
    InvalidUtf8 {
        /// Line of the name.
        line: usize,
        /// Column of the name.
        col: usize,
    },
}

/// A BVH file that could not be read, written or parsed; displays as `PATH:LINE:COL: message`
/// for parse errors.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BvhFileError {
    /// The file could not be read or written.
    #[error("{path}: {error}", path = path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        error: std::io::Error,
    },
    /// The file is larger than a BVH file may be (or never ends: `/dev/zero`).
    #[error("{path}: larger than the {limit_bytes} bytes a BVH file may have", path = path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The limit, bytes.
        limit_bytes: u64,
    },
    /// The file's text is not valid BVH.
    #[error("{path}:{error}", path = path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// Where and why.
        error: BvhError,
    },
}

/// A token for an error message: lossy UTF-8, control characters escaped, at most 40 characters.
pub(super) fn describe(text: &[u8]) -> String {
    const MAX_CHARS: usize = 40;
    let lossy = String::from_utf8_lossy(text);
    let mut out: String = lossy
        .chars()
        .take(MAX_CHARS)
        .flat_map(char::escape_debug)
        .collect();
    if lossy.chars().nth(MAX_CHARS).is_some() {
        out.push('…');
    }
    out
}
