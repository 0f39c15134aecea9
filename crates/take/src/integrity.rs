//! What proves a take is the one recorded: the SHA-256 of every file a replay reads, listed in
//! `run.ron` ([`FileDigest`]), checked when the take is read; the rule that every file name
//! the take gives stays inside its folder; and the size limit of every file read.

use std::fmt::Write as _;
use std::io::Read as _;
use std::path::{Component, Path};

use serde::{Deserialize, Serialize};
use sha2::{Digest as _, Sha256};

use crate::TakeError;

/// The largest `run.ron` or `scene.ron` read, bytes.
pub const MAX_RON_BYTES: u64 = 1 << 20;
/// The largest `commands.ron` read, bytes (some 300 000 commands).
pub const MAX_COMMANDS_BYTES: u64 = 64 << 20;
/// The largest samples file read, bytes (about 14 hours of one 21-joint character at 120 Hz).
pub const MAX_SAMPLES_BYTES: u64 = 4 << 30;

/// One file of a take as the recorder vouches for it: its first `bytes` bytes have this
/// SHA-256 (a samples file may be longer after a kill inside a flush; the rest is not read).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileDigest {
    /// The file's path in the take folder (`scene.ron`, `inputs/actor.samples`).
    pub path: String,
    /// How many of its bytes the digest covers.
    pub bytes: u64,
    /// SHA-256 of those bytes, lower-case hex.
    pub sha256: String,
}

impl FileDigest {
    /// The digest of `bytes`, the whole of the take's file `path`.
    pub fn of(path: &str, bytes: &[u8]) -> Self {
        let mut hasher = Sha256::new();
        hasher.update(bytes);
        Self::finish(path, bytes.len() as u64, hasher)
    }

    fn finish(path: &str, bytes: u64, hasher: Sha256) -> Self {
        let digest = hasher.finalize();
        let sha256 = digest.iter().fold(String::new(), |mut hex, b| {
            // Formatting into a String cannot fail.
            let _ = write!(hex, "{b:02x}");
            hex
        });
        Self {
            path: path.to_owned(),
            bytes,
            sha256,
        }
    }
}

/// The SHA-256 of a file written by appending, kept as it grows.
#[derive(Debug, Clone, Default)]
pub(crate) struct RunningDigest {
    hasher: Sha256,
    bytes: u64,
}

impl RunningDigest {
    /// Counts `bytes` just appended.
    pub(crate) fn update(&mut self, bytes: &[u8]) {
        self.hasher.update(bytes);
        self.bytes += bytes.len() as u64;
    }

    /// The digest of what was appended so far, for the take's file `path`.
    pub(crate) fn digest(&self, path: &str) -> FileDigest {
        FileDigest::finish(path, self.bytes, self.hasher.clone())
    }
}

/// Checks that `name`, a file name a take gives, is a relative path that stays inside the
/// take folder (no `..`, no root, no drive).
pub(crate) fn check_confined(name: &str, origin: &Path) -> Result<(), TakeError> {
    let path = Path::new(name);
    let inside = !name.is_empty()
        && path
            .components()
            .all(|c| matches!(c, Component::Normal(_) | Component::CurDir));
    if inside {
        Ok(())
    } else {
        Err(TakeError::OutsideTake {
            path: origin.to_owned(),
            name: name.to_owned(),
        })
    }
}

/// Reads the file at `path`, refusing one over `limit` bytes after reading one byte past it
/// (a file that never ends, such as `/dev/zero`, included).
pub(crate) fn read_limited(path: &Path, limit: u64) -> Result<Vec<u8>, TakeError> {
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(limit + 1).read_to_end(&mut bytes))
        .map_err(|e| TakeError::io(path, e))?;
    if bytes.len() as u64 > limit {
        return Err(TakeError::TooLarge {
            path: path.to_owned(),
            limit_bytes: limit,
        });
    }
    Ok(bytes)
}

/// Whether a take's files are checked against their digests as they are read.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Integrity {
    /// Every file must match its digest in `run.ron` (the default).
    #[default]
    Verify,
    /// Read them as they are (`kdcap replay --force`).
    Trust,
}

/// How a take file may differ in length from what `run.ron` vouches for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Extent {
    /// Exactly as long (a file rewritten whole: `scene.ron`, `commands.ron`).
    Exact,
    /// Longer (an append-only samples file after a kill inside a flush): the rest is not read.
    Prefix,
}

/// The bytes of the take's file `name` (under `dir`) that `digests` vouch for, checked
/// against its digest (no more than those are read, and one byte past them for an
/// [`Extent::Exact`] file); with [`Integrity::Trust`] the whole file, up to `limit`.
pub(crate) fn read_vouched(
    dir: &Path,
    name: &str,
    (limit, extent): (u64, Extent),
    digests: &[FileDigest],
    integrity: Integrity,
) -> Result<Vec<u8>, TakeError> {
    let manifest = dir.join("run.ron");
    check_confined(name, &manifest)?;
    let path = dir.join(name);
    if integrity == Integrity::Trust {
        return read_limited(&path, limit);
    }
    let Some(expected) = digests.iter().find(|d| d.path == name) else {
        return Err(TakeError::Unverified {
            path: manifest,
            name: name.to_owned(),
        });
    };
    if expected.bytes > limit {
        return Err(TakeError::TooLarge {
            path,
            limit_bytes: limit,
        });
    }
    let extra = u64::from(extent == Extent::Exact);
    let mut bytes = Vec::new();
    std::fs::File::open(&path)
        .and_then(|f| f.take(expected.bytes + extra).read_to_end(&mut bytes))
        .map_err(|e| TakeError::io(&path, e))?;
    if FileDigest::of(name, &bytes) != *expected {
        return Err(TakeError::Mismatch { path });
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_digest_is_sha256_and_grows_with_the_file() {
        // FIPS 180-2's test vector.
        assert_eq!(
            FileDigest::of("a", b"abc").sha256,
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        let mut running = RunningDigest::default();
        running.update(b"a");
        running.update(b"bc");
        assert_eq!(running.digest("a"), FileDigest::of("a", b"abc"));
    }

    #[test]
    fn names_stay_inside_the_take() {
        let origin = Path::new("run.ron");
        for good in ["scene.ron", "inputs/actor.samples", "./a"] {
            assert!(check_confined(good, origin).is_ok(), "{good}");
        }
        for bad in ["../x", "inputs/../../x", "/etc/passwd", ""] {
            assert!(check_confined(bad, origin).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_file_that_never_ends_is_refused_at_the_limit() {
        let err = read_limited(Path::new("/dev/zero"), 1 << 16)
            .unwrap_err()
            .to_string();
        assert_eq!(
            err,
            "/dev/zero: larger than the 65536 bytes this take file may have"
        );
    }
}
