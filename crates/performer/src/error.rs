//! Errors of the stand-in performer.

use std::path::PathBuf;

/// A script that cannot be performed: unreadable, malformed RON, or values out of range.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScriptError {
    /// The file could not be read.
    #[error("{}: {error}", path.display())]
    Io {
        /// The script's path.
        path: PathBuf,
        /// The I/O error (shown in the message, not chained).
        error: std::io::Error,
    },
    /// The text is not a valid script (ron's position, 1-based).
    #[error("{line}:{column}: {message}")]
    Syntax {
        /// Line, 1-based.
        line: usize,
        /// Column, 1-based.
        column: usize,
        /// What ron expected or found.
        message: String,
    },
    /// The performer's height is out of range.
    #[error("performer height {height_m} m is out of range (0.5 to 5 m)")]
    Height {
        /// The rejected height, metres.
        height_m: f32,
    },
    /// The script has no entries.
    #[error("the script has no entries (it needs at least `(at: T, action: End)`)")]
    Empty,
    /// A value is out of range or the entries do not fit together.
    #[error("entry {entry} (at {at_s} s, {action}): field `{field}` {reason}")]
    Invalid {
        /// The entry, 1-based.
        entry: usize,
        /// The entry's start time, seconds.
        at_s: f32,
        /// The entry's action name.
        action: &'static str,
        /// The offending field.
        field: &'static str,
        /// Why it is rejected.
        reason: String,
    },
    /// No built-in script has this name.
    #[error("no built-in stand-in script `{name}` (known: {known})")]
    UnknownBuiltin {
        /// The name asked for.
        name: String,
        /// The known names, comma-separated.
        known: String,
    },
    /// A script error in a named file: `FILE:LINE:COL: message` or `FILE: entry …`.
    #[error("{}", in_file(path, error))]
    InFile {
        /// The script's path.
        path: PathBuf,
        /// The error inside it (shown in the message, not chained).
        error: Box<ScriptError>,
    },
}

fn in_file(path: &std::path::Path, error: &ScriptError) -> String {
    match error {
        ScriptError::Syntax { .. } => format!("{}:{error}", path.display()),
        _ => format!("{}: {error}", path.display()),
    }
}
