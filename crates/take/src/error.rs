//! The errors of recording and replaying takes.

use std::path::PathBuf;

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
