//! `kdcap serve SCENE --listen ADDR [--seconds S] [--report R]`: host a networked session — the
//! one simulation of the scene, remote actors driving its characters (see
//! `crates/net/PROTOCOL.md`).

use std::net::{SocketAddr, ToSocketAddrs};
use std::path::PathBuf;

use clap::Args;
use kdcap_net::{ClientLinkReport, Server, ServerConfig};

/// The options of `kdcap serve`.
#[derive(Args, Debug)]
pub struct ServeArgs {
    /// The scene file (RON); each of its characters can be taken by one remote actor.
    pub scene: PathBuf,
    /// Address to listen on (UDP, QUIC), e.g. 0.0.0.0:4433; port 0 picks a free one.
    #[arg(long, value_name = "ADDR", value_parser = parse_address)]
    pub listen: SocketAddr,
    /// Accepted for symmetry with `kdcap run`: the server has no window and always runs headless.
    #[arg(long)]
    pub headless: bool,
    /// Simulated seconds, in real time (default one hour).
    #[arg(long, value_name = "S", default_value_t = 3600.0, value_parser = super::number_args::parse_positive, allow_negative_numbers = true)]
    pub seconds: f64,
    /// Write the report (JSON: the scene report plus per-client link figures) to this file.
    #[arg(long, value_name = "PATH")]
    pub report: Option<PathBuf>,
    /// Folder of the server certificate, made there on first run (default
    /// `$XDG_DATA_HOME/kdcap`).
    #[arg(long, value_name = "DIR")]
    pub cert_dir: Option<PathBuf>,
    /// The session token (default: a fresh random one, printed).
    #[arg(long, value_name = "TOKEN")]
    pub token: Option<String>,
    /// Connections at once at most.
    #[arg(long, value_name = "N", default_value_t = 16)]
    pub max_clients: usize,
    /// Samples per second accepted from one client at most.
    #[arg(long, value_name = "HZ", default_value_t = 480.0, value_parser = super::number_args::parse_positive, allow_negative_numbers = true)]
    pub max_sample_rate: f64,
    /// Seconds between status lines on stderr (per client: round trip, latency, loss, counts).
    #[arg(long, value_name = "S", default_value_t = 5.0, value_parser = super::number_args::parse_positive, allow_negative_numbers = true)]
    pub status_every: f64,
    /// Send the state every this many physics steps (default: once per 120 Hz frame).
    #[arg(long, value_name = "STEPS")]
    pub state_every: Option<u16>,
    /// Let a join take over a character that is already played (the first client is told
    /// why and exits with an error); without it such a join is refused.
    #[arg(long)]
    pub allow_takeover: bool,
}

pub(super) fn parse_address(text: &str) -> Result<SocketAddr, String> {
    text.to_socket_addrs()
        .map_err(|e| format!("expected HOST:PORT, got `{text}`: {e}"))?
        .next()
        .ok_or_else(|| format!("`{text}` resolves to no address"))
}

/// One character's part of the status line.
fn status_of(link: &ClientLinkReport) -> String {
    if link.joins == 0 {
        return format!("{}: nobody", link.character);
    }
    format!(
        "{}: {} rtt {:.1}/{:.1} ms, latency {:.1}/{:.1} ms, loss {:.1} %, accepted {}, rejected {}, malformed {}, reconnects {}",
        link.character,
        if link.connected_at_end { "on" } else { "away" },
        link.rtt_ms_p50,
        link.rtt_ms_p99,
        link.sample_to_step_ms_p50,
        link.sample_to_step_ms_p99,
        100.0 * link.uplink_loss_fraction,
        link.samples_accepted,
        link.samples_rejected,
        link.datagrams_malformed,
        link.reconnects,
    )
}

/// Runs `kdcap serve`.
pub fn run(args: &ServeArgs) -> anyhow::Result<()> {
    let mut config = ServerConfig::new(args.scene.clone(), args.listen);
    if let Some(dir) = &args.cert_dir {
        config.cert_dir.clone_from(dir);
    }
    config.token.clone_from(&args.token);
    config.max_connections = args.max_clients;
    config.allow_takeover = args.allow_takeover;
    config.max_sample_rate_hz = args.max_sample_rate;
    config.state_every_steps = args.state_every;
    let server = Server::bind(&config).map_err(super::net_failure::classified)?;
    super::report_out::print(&format!(
        "listening: {}\ntoken: {}\nfingerprint: {}\n",
        server.local_addr(),
        server.token(),
        server.fingerprint()
    ))?;
    let every = std::time::Duration::from_secs_f64(args.status_every.max(0.1));
    let report = server
        .run_with_status(args.seconds, every, |links| {
            let line: Vec<String> = links.iter().map(status_of).collect();
            #[expect(clippy::print_stderr, reason = "the server's status line")]
            {
                eprintln!("status: {}", line.join(" | "));
            }
        })
        .map_err(super::net_failure::classified)?;
    super::report_out::write_json(&report.to_json(), args.report.as_deref())?;
    Ok(())
}
