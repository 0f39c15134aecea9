//! The errors of the networked session.

use std::path::PathBuf;

use crate::wire::WireError;

/// Why a server or client could not start or carry on.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum NetError {
    /// A file (certificate, key) could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A socket could not be bound or used.
    #[error("{what}: {source}")]
    Socket {
        /// What was being done (`binding 127.0.0.1:4433`).
        what: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// TLS setup or the certificate failed.
    #[error("TLS: {0}")]
    Tls(String),
    /// A fingerprint is not 64 hex digits.
    #[error("fingerprint `{0}` is not 64 hex digits (SHA-256 of the server certificate)")]
    BadFingerprint(String),
    /// The connection could not be made or was lost.
    #[error("connection: {0}")]
    Connection(String),
    /// The control stream failed.
    #[error("control stream: {0}")]
    Stream(String),
    /// The peer sent something that is not the protocol.
    #[error("protocol: {0}")]
    Wire(#[from] WireError),
    /// The peer broke the message order (`expected a welcome, got a ping`).
    #[error("protocol: {0}")]
    Protocol(String),
    /// The server refused the join.
    #[error("the server refused the join: {0}")]
    Refused(String),
    /// Another join took the character over (the server allows take-over).
    #[error("replaced: {0}")]
    Replaced(String),
    /// The scene could not be loaded or built.
    #[error(transparent)]
    Scene(#[from] kdcap_scene::SceneError),
    /// The client's source could not be opened or does not fit the character.
    #[error("source: {0}")]
    Source(String),
    /// A setting is out of range.
    #[error("{field}: {reason}")]
    BadOption {
        /// The option.
        field: String,
        /// Why.
        reason: String,
    },
}
