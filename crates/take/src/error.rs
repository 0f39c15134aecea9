//! The errors of recording and replaying takes.

use std::path::PathBuf;

use crate::TAKE_FORMAT;

/// Why a take could not be written or read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TakeError {
    /// A take file or folder could not be created, written or read (unwritable folder, full
    /// disk, missing file).
    #[error("{}: {error}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The I/O error (in the message, not chained: printed once).
        error: std::io::Error,
    },
    /// A take file holds something it should not (bad magic, truncated header, bad RON).
    #[error("{}: {reason}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong, and where.
        reason: String,
    },
    /// `run.ron` names a take format this version does not read.
    #[error("{}: take format {found}; this kdcap reads formats 2 to {TAKE_FORMAT} (and 1 with --force)", path.display())]
    UnknownFormat {
        /// `run.ron`.
        path: PathBuf,
        /// The format number it gives.
        found: u32,
    },
    /// A file does not match the SHA-256 `run.ron` gives for it.
    #[error(
        "{}: does not match its SHA-256 in run.ron (changed since it was recorded; --force replays it anyway)",
        path.display()
    )]
    Mismatch {
        /// The file.
        path: PathBuf,
    },
    /// `run.ron` gives no SHA-256 for a file a replay reads (a format 1 take).
    #[error(
        "{}: no SHA-256 for `{name}` (a take of format 1, or an edited run.ron; --force replays it unverified)",
        path.display()
    )]
    Unverified {
        /// `run.ron`.
        path: PathBuf,
        /// The file without a digest.
        name: String,
    },
    /// A file name in the take leaves the take folder (`../`, an absolute path).
    #[error("{}: file name `{name}` leaves the take folder", path.display())]
    OutsideTake {
        /// The file that gives the name (`run.ron`).
        path: PathBuf,
        /// The name.
        name: String,
    },
    /// A take file is larger than such a file may be.
    #[error("{}: larger than the {limit_bytes} bytes this take file may have", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The limit, bytes.
        limit_bytes: u64,
    },
    /// A take with nothing recorded (killed before its first flush).
    #[error("take {} is empty: nothing was recorded", dir.display())]
    Empty {
        /// The take folder.
        dir: PathBuf,
    },
    /// The scene of the take could not be loaded or run.
    #[error(transparent)]
    Scene(#[from] kdcap_scene::SceneError),
}

impl TakeError {
    pub(crate) fn io(path: impl Into<PathBuf>, error: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            error,
        }
    }

    pub(crate) fn format(path: impl Into<PathBuf>, reason: impl Into<String>) -> Self {
        Self::Format {
            path: path.into(),
            reason: reason.into(),
        }
    }
}
