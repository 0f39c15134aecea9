//! What a command prints on stdout: its JSON report (or the `--report` file instead) and its
//! text, through one locked, flushed write whose closed pipe ends the command quietly.

use std::io::Write as _;
use std::path::Path;

use anyhow::Context as _;

use crate::failure::StdoutClosed;

/// Writes the report `json` (one line added) to `path`, or prints it on stdout.
pub(super) fn write_json(json: &str, path: Option<&Path>) -> anyhow::Result<()> {
    match path {
        Some(path) => std::fs::write(path, format!("{json}\n"))
            .with_context(|| format!("writing the report to {}", path.display())),
        None => print(&format!("{json}\n")),
    }
}

/// Writes `text` to stdout and flushes; a closed stdout (`EPIPE`, `kdcap … | head`) comes back
/// as [`StdoutClosed`], which `main` turns into a quiet exit 0 (Rust ignores `SIGPIPE`, so
/// `println!` would panic instead).
pub(super) fn print(text: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                anyhow::Error::new(StdoutClosed)
            } else {
                anyhow::Error::new(e).context("writing to stdout")
            }
        })
}
