//! The `kdcap` binary: command-line entry point. Each command group lives in its own module under
//! `commands/`; this file only parses arguments, installs logging and maps errors to exit codes.

mod commands;

use std::process::ExitCode;

use clap::Parser;

/// kdcap: performance capture with physical interaction.
#[derive(Parser, Debug)]
#[command(version, about)]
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
        .init();
    let cli = Cli::parse();
    match commands::run(cli.command, &cli.gui) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            // One line: input errors already say `FILE:LINE:COL: message` or name the field.
            #[expect(clippy::print_stderr, reason = "the CLI reports its error on stderr")]
            {
                eprintln!("{err:#}");
            }
            ExitCode::from(2)
        }
    }
}
