//! The errors of loading and running a scene.

use std::path::PathBuf;

/// Why a scene could not be loaded or run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SceneError {
    /// The scene file could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// RON syntax, an unknown or missing field, or a value of the wrong type.
    #[error("{}:{line}:{col}: {message}", path.display())]
    Syntax {
        /// The file.
        path: PathBuf,
        /// Line, from 1.
        line: usize,
        /// Column, from 1.
        col: usize,
        /// What the parser expected.
        message: String,
    },
    /// A value out of range (`characters[0].mass_kg`, …).
    #[error("{}: {field}: {reason}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The field, as a path into the file's structure.
        field: String,
        /// Why it was rejected.
        reason: String,
    },
    /// A value rejected at a known line: an asset path outside the scene's folder, an unknown
    /// stand-in script (`FILE:LINE: characters[0].source: …`).
    #[error("{}: {field}: {reason}", at_line(path, *line))]
    Field {
        /// The file.
        path: PathBuf,
        /// The line of the value, from 1, when it could be found.
        line: Option<usize>,
        /// The field, as a path into the file's structure.
        field: String,
        /// Why it was rejected.
        reason: String,
    },
    /// The scene or command file is larger than such a file can be.
    #[error("{}: larger than the {limit_bytes} bytes a scene or command file may have", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The limit, bytes.
        limit_bytes: usize,
    },
    /// A character's source could not be opened (missing file, bad BVH, bad script).
    #[error("{}: {reason}", path.display())]
    Source {
        /// The source file.
        path: PathBuf,
        /// Why it could not be opened.
        reason: String,
    },
    /// A character could not be built from its source's skeleton, or its source gave no pose.
    #[error("character `{character}`: {reason}")]
    Character {
        /// The character's name.
        character: String,
        /// Why it could not be built.
        reason: String,
    },
    /// A run option (from the command line) is out of range.
    #[error("{field}: {reason}")]
    BadOption {
        /// The option (`--dt`, `--seconds`, `--clip`).
        field: String,
        /// Why it was rejected.
        reason: String,
    },
}

fn at_line(path: &std::path::Path, line: Option<usize>) -> String {
    match line {
        Some(line) => format!("{}:{line}", path.display()),
        None => path.display().to_string(),
    }
}

/// A value refused at a field path (`objects[2].shape.radius_m`), with why: the error of every
/// check of a scene's, a command's or an object's values.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{field}: {reason}")]
pub struct FieldError {
    /// The field, as a path into the value's structure (`shape.radius_m`).
    pub field: String,
    /// Why it was refused.
    pub reason: String,
}

impl FieldError {
    /// `field` refused for `reason`.
    pub fn new(field: impl Into<String>, reason: impl std::fmt::Display) -> Self {
        Self {
            field: field.into(),
            reason: reason.to_string(),
        }
    }

    /// The same refusal with its field below `parent` (`objects[2]` + `name`).
    #[must_use]
    pub fn under(self, parent: &str) -> Self {
        Self {
            field: format!("{parent}.{}", self.field),
            reason: self.reason,
        }
    }
}
