//! `kdcap join ADDR --as CHARACTER --token T [--trust-fingerprint HEX] --source SRC --headless
//! [--seconds S] [--report R]`: play a character of a `kdcap serve` session from here.

use std::net::SocketAddr;
use std::path::{Path, PathBuf};

use anyhow::Context as _;
use clap::Args;
use kdcap::sim::{RemoteView, SimHandle, SimOptions};
use kdcap::ui::app::run_gui;
use kdcap::ui::gui_args::GuiArgs;
use kdcap_net::{ClientConfig, ClientReport, ClientSource, NetError, ViewFeed, run_client, tls};

use super::net_serve::parse_address;
use crate::failure::{InputResult as _, bad_input};

/// The options of `kdcap join`.
#[derive(Args, Debug)]
pub struct JoinArgs {
    /// The server's address (HOST:PORT, as `kdcap serve` printed it).
    #[arg(value_parser = parse_address)]
    pub server: SocketAddr,
    /// The character to play: its name in the scene, or its index.
    #[arg(long = "as", value_name = "CHARACTER")]
    pub character: String,
    /// The session token the server printed.
    #[arg(long, value_name = "TOKEN", default_value = "")]
    pub token: String,
    /// Trust the server certificate with this SHA-256 (the server prints it); remembered for
    /// the address, so later joins may leave it out.
    #[arg(long, value_name = "HEX")]
    pub trust_fingerprint: Option<String>,
    /// What to stream: clip:FILE (BVH), standin:NAME|FILE (stand-in performer), udp:PORT
    /// (kdcap pose packets), vmc:PORT (VMC/OSC).
    #[arg(long, value_name = "SOURCE", value_parser = parse_source)]
    pub source: ClientSource,
    /// No window: record what arrives and write a report. Without it the shared scene opens in
    /// the GUI (characters posed from the received states) until the window closes.
    #[arg(long)]
    pub headless: bool,
    /// Wall-clock seconds to stay (default: until the server ends the session).
    #[arg(long, value_name = "S", value_parser = super::number_args::parse_positive, allow_negative_numbers = true)]
    pub seconds: Option<f64>,
    /// Write the report (JSON) to this file.
    #[arg(long, value_name = "PATH")]
    pub report: Option<PathBuf>,
    /// Folder of the remembered server fingerprints (default `$XDG_DATA_HOME/kdcap`).
    #[arg(long, value_name = "DIR")]
    pub trust_dir: Option<PathBuf>,
    /// Where a `udp:`/`vmc:` source listens and whom it hears.
    #[command(flatten)]
    pub receivers: super::receiver_args::ReceiverArgs,
    /// A `udp:`/`vmc:` source's samples are forwarded at this rate at most, Hz (the newest go;
    /// default 120). A burst or flood at the local port cannot crowd out the real samples.
    #[arg(long, value_name = "HZ")]
    pub source_rate: Option<f64>,
    /// The window's options (without `--headless` only).
    #[command(flatten)]
    pub gui: GuiArgs,
}

fn parse_source(text: &str) -> Result<ClientSource, String> {
    text.parse()
}

const KNOWN_SERVERS: &str = "known_servers";

/// Runs the client on a thread and shows what it receives in the GUI until the window closes
/// (then the client leaves) or the session ends.
fn run_with_view(config: &mut ClientConfig, gui: &GuiArgs) -> Result<ClientReport, NetError> {
    let unattended = gui.unattended().map_err(|reason| NetError::BadOption {
        field: "--screenshot".into(),
        reason,
    })?;
    let (welcome_tx, welcome_rx) = std::sync::mpsc::channel();
    let (states_tx, states_rx) = std::sync::mpsc::channel();
    config.view = Some(ViewFeed {
        welcome: welcome_tx,
        states: states_tx,
    });
    let client_config = config.clone();
    let client = std::thread::spawn(move || run_client(&client_config));
    let client_result = |client: std::thread::JoinHandle<Result<ClientReport, NetError>>| {
        client
            .join()
            .unwrap_or_else(|_| Err(NetError::Protocol("the client thread panicked".into())))
    };
    // No welcome: the join failed; its error says why.
    let Ok(welcome) = welcome_rx.recv() else {
        return client_result(client);
    };
    let gui_error = |e: String| NetError::Source(format!("the view: {e}"));
    let view = RemoteView::new(&welcome, states_rx).map_err(|e| gui_error(e.to_string()))?;
    let handle =
        SimHandle::spawn(view, SimOptions::default()).map_err(|e| gui_error(e.to_string()))?;
    let title = format!("kdcap — {} (remote)", welcome.character_name);
    run_gui(handle, &title, unattended, None).map_err(|e| gui_error(e.to_string()))?;
    client_result(client)
}

/// The fingerprint to trust for `server`: the one given, or the one remembered for the
/// address in `dir`.
fn trusted_fingerprint(
    server: SocketAddr,
    given: Option<&str>,
    dir: &Path,
) -> anyhow::Result<String> {
    if let Some(given) = given {
        return Ok(tls::parse_fingerprint(given)?);
    }
    let known = std::fs::read_to_string(dir.join(KNOWN_SERVERS)).unwrap_or_default();
    known
        .lines()
        .find_map(|line| {
            let (addr, fingerprint) = line.split_once(' ')?;
            (addr == server.to_string()).then(|| fingerprint.trim().to_owned())
        })
        .ok_or_else(|| {
            anyhow::anyhow!(
                "the certificate of {server} is not known here: pass --trust-fingerprint HEX (kdcap serve prints it)"
            )
        })
}

/// Remembers `fingerprint` for `server` in `dir` (once the server proved it holds it).
fn remember_fingerprint(server: SocketAddr, fingerprint: &str, dir: &Path) -> anyhow::Result<()> {
    let path = dir.join(KNOWN_SERVERS);
    let known = std::fs::read_to_string(&path).unwrap_or_default();
    let address = server.to_string();
    let mut lines: Vec<String> = known
        .lines()
        .filter(|l| l.split_once(' ').is_none_or(|(a, _)| a != address))
        .map(str::to_owned)
        .collect();
    lines.push(format!("{address} {fingerprint}"));
    std::fs::create_dir_all(dir)
        .and_then(|()| std::fs::write(&path, lines.join("\n") + "\n"))
        .with_context(|| format!("remembering the fingerprint in {}", path.display()))
}

/// Runs `kdcap join`: headless, or with the shared scene in the GUI.
pub fn run(args: &JoinArgs) -> anyhow::Result<()> {
    if args.headless
        && let Some(flag) = args.gui.given().first()
    {
        return Err(bad_input(format!(
            "{flag} acts on the window: leave out --headless, or the flag"
        )));
    }
    if !args.headless
        && let Some(missing) = kdcap::ui::display::missing_display()
    {
        return Err(bad_input(missing));
    }
    let dir = args.trust_dir.clone().unwrap_or_else(tls::default_cert_dir);
    let fingerprint =
        trusted_fingerprint(args.server, args.trust_fingerprint.as_deref(), &dir).bad_input()?;
    let mut config = ClientConfig {
        server: args.server,
        character: args.character.clone(),
        token: args.token.clone(),
        fingerprint,
        source: args.source.clone(),
        receiver_access: args.receivers.access()?,
        source_rate_hz: args.source_rate,
        seconds: args.seconds,
        view: None,
    };
    let result = if args.headless {
        run_client(&config)
    } else {
        run_with_view(&mut config, &args.gui)
    };
    // A refusal comes after the handshake: the certificate was the trusted one.
    if matches!(result, Ok(_) | Err(NetError::Refused(_))) && args.trust_fingerprint.is_some() {
        remember_fingerprint(args.server, &config.fingerprint, &dir)?;
    }
    let report = result.map_err(super::net_failure::classified)?;
    super::report_out::write_json(&report.to_json(), args.report.as_deref())?;
    Ok(())
}
