//! The `kdcap` binary: command-line entry point. Each command group lives in its own module under
//! `commands/`; this file only parses arguments, installs logging (on stderr, coloured only on a
//! terminal) and maps errors to exit codes (see `failure.rs`).

mod commands;
mod failure;

use std::io::IsTerminal as _;
use std::process::ExitCode;

use clap::Parser;

/// kdcap: performance capture with physical interaction.
///
/// Without a command it opens the GUI on the default scene (the GUI options below apply to that
/// window only; `kdcap run` and `kdcap join` take them after the command).
#[derive(Parser, Debug)]
#[command(version, about, args_conflicts_with_subcommands = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<commands::Command>,
    #[command(flatten)]
    gui: kdcap::ui::gui_args::GuiArgs,
}

fn main() -> ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("warn")),
        )
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .init();
    let cli = Cli::parse();
    match commands::run(cli.command, &cli.gui) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            let (status, line) = failure::outcome(&err);
            if let Some(line) = line {
                #[expect(clippy::print_stderr, reason = "the CLI reports its error on stderr")]
                {
                    eprintln!("{line}");
                }
            }
            ExitCode::from(status)
        }
    }
}
