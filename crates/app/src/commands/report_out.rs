//! Where a command's JSON report goes: the `--report` file, or stdout without one.

use std::path::Path;

use anyhow::Context as _;

/// Writes the report `json` (one line added) to `path`, or prints it on stdout.
pub(super) fn write_json(json: &str, path: Option<&Path>) -> anyhow::Result<()> {
    match path {
        Some(path) => std::fs::write(path, format!("{json}\n"))
            .with_context(|| format!("writing the report to {}", path.display()))?,
        None => {
            #[expect(clippy::print_stdout, reason = "the report is the command's output")]
            {
                println!("{json}");
            }
        }
    }
    Ok(())
}
