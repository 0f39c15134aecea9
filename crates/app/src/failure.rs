//! How a command ends when it fails: one line on stderr, each cause once, and an exit status
//! that says what kind of failure it was:
//!
//! - 2: usage or bad input — clap's usage errors, and errors marked [`BadInput`] (a file the
//!   command was given that can't be read or parsed, an option value out of range, options that
//!   don't go together, no display for the GUI);
//! - 1: a runtime failure (a socket, the simulation, a check that failed, writing an output);
//! - 0, quietly, when stdout was closed under the command ([`StdoutClosed`], as in
//!   `kdcap … | head`): the reader has what it wanted.

use std::fmt;

/// Exit status of usage errors and bad input.
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit status of runtime failures.
pub const EXIT_FAILURE: u8 = 1;

/// The error wrapped is about the command's input (its files or option values): exit status 2.
/// It prints as the error it wraps, causes included.
#[derive(Debug)]
pub struct BadInput(anyhow::Error);

impl fmt::Display for BadInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.0, f)
    }
}

impl std::error::Error for BadInput {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.0.source()
    }
}

/// A [`BadInput`] error saying `message`.
pub fn bad_input(message: impl fmt::Display + fmt::Debug + Send + Sync + 'static) -> anyhow::Error {
    as_bad_input(anyhow::Error::msg(message))
}

/// `err`, marked [`BadInput`].
pub fn as_bad_input(err: impl Into<anyhow::Error>) -> anyhow::Error {
    anyhow::Error::new(BadInput(err.into()))
}

/// Marks a result's error as bad input.
pub trait InputResult<T> {
    /// The result, its error marked [`BadInput`].
    fn bad_input(self) -> anyhow::Result<T>;
}

impl<T, E: Into<anyhow::Error>> InputResult<T> for Result<T, E> {
    fn bad_input(self) -> anyhow::Result<T> {
        self.map_err(as_bad_input)
    }
}

/// Stdout was closed before the command finished writing to it.
#[derive(Debug, thiserror::Error)]
#[error("stdout was closed")]
pub struct StdoutClosed;

/// The exit status for `err` (see the module doc), and its line for stderr (`None`: print
/// nothing).
pub fn outcome(err: &anyhow::Error) -> (u8, Option<String>) {
    if holds::<StdoutClosed>(err) {
        return (0, None);
    }
    let status = if holds::<BadInput>(err) {
        EXIT_BAD_INPUT
    } else {
        EXIT_FAILURE
    };
    (status, Some(one_line(err)))
}

/// Whether `err` or one of its causes is an `E`.
fn holds<E: std::error::Error + 'static>(err: &anyhow::Error) -> bool {
    err.chain().any(<dyn std::error::Error>::is::<E>)
}

/// The error and its causes on one line, `: `-separated, leaving out a cause whose text the line
/// already holds (many errors quote their cause in their own message).
fn one_line(err: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in err.chain() {
        let text = cause.to_string();
        let text = text.trim();
        if text.is_empty() || line.contains(text) {
            continue;
        }
        if !line.is_empty() {
            line.push_str(": ");
        }
        line.push_str(text);
    }
    place_once(&line.replace('\n', " "))
}

/// `line` without a place that the next part repeats, alone or with its line and column
/// (`F: F:4:11: …` → `F:4:11: …`, `F: F: too large` → `F: too large`: an error that prefixes its
/// file to a cause that names it).
fn place_once(line: &str) -> String {
    let parts: Vec<&str> = line.split(": ").collect();
    let kept: Vec<&str> = parts
        .iter()
        .enumerate()
        .filter(|&(i, part)| {
            parts
                .get(i + 1)
                .is_none_or(|next| next != part && !next.starts_with(&format!("{part}:")))
        })
        .map(|(_, part)| *part)
        .collect();
    kept.join(": ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, thiserror::Error)]
    #[error("{path}: {source}")]
    struct Quoting {
        path: &'static str,
        #[source]
        source: std::io::Error,
    }

    #[test]
    fn a_cause_quoted_by_its_error_prints_once() {
        let quoting = Quoting {
            path: "nonexist.ron",
            source: std::io::Error::from(std::io::ErrorKind::NotFound),
        };
        let err = anyhow::Error::new(quoting).context("loading the scene");
        let (status, line) = outcome(&err);
        assert_eq!(status, EXIT_FAILURE);
        assert_eq!(
            line.as_deref(),
            Some("loading the scene: nonexist.ron: entity not found")
        );
    }

    #[test]
    fn a_place_repeated_by_its_cause_prints_once() {
        let err = anyhow::anyhow!("/tmp/bad.bvh: /tmp/bad.bvh:4:11: expected a number");
        assert_eq!(
            outcome(&err).1.as_deref(),
            Some("/tmp/bad.bvh:4:11: expected a number")
        );
        let whole = anyhow::anyhow!("zero.bvh: zero.bvh: larger than the 134217728 bytes");
        assert_eq!(
            outcome(&whole).1.as_deref(),
            Some("zero.bvh: larger than the 134217728 bytes")
        );
        let different = anyhow::anyhow!("scene.ron: clip.bvh:4:11: expected a number");
        assert_eq!(
            outcome(&different).1.as_deref(),
            Some("scene.ron: clip.bvh:4:11: expected a number")
        );
    }

    #[test]
    fn bad_input_exits_2_through_contexts_and_a_closed_stdout_quietly() {
        let err = Err::<(), _>(anyhow::anyhow!("x.ron:1:2: expected a struct"))
            .bad_input()
            .unwrap_err()
            .context("run");
        assert_eq!(
            outcome(&err),
            (
                EXIT_BAD_INPUT,
                Some("run: x.ron:1:2: expected a struct".into())
            )
        );
        assert_eq!(outcome(&bad_input("--seconds: -1").context("x")).0, 2);
        let closed = anyhow::Error::new(StdoutClosed).context("printing the report");
        assert_eq!(outcome(&closed), (0, None));
    }
}
