//! A networked session on loopback, measured: one server, N clients streaming the stand-in
//! performer at 120 Hz, each driving its own character. Prints, per run, the capture → step
//! latency (the step whose state first contains the sample), arrival age, round trips, drops
//! for lack of capacity, the server's step time against its budget and the time it lost.
//!
//! `cargo bench -p kdcap-net --bench session [-- --quick]` (15 s or 4 s per session; under
//! `cargo test` 1.5 s).

use std::path::Path;

use kdcap_net::{ClientConfig, ClientSource, Server, ServerConfig, ServerReport, run_client};

fn scene(dir: &Path, characters: usize) -> std::path::PathBuf {
    let list: Vec<String> = (0..characters)
        .map(|i| {
            format!(
                r#"(name: "c{i}", source: StandIn("default"), root: (offset_m: ({}, 0.0, 0.0)))"#,
                2.0 * i as f64
            )
        })
        .collect();
    let path = dir.join(format!("bench_{characters}.ron"));
    std::fs::write(&path, format!("(characters: [{}])", list.join(", "))).expect("scene");
    path
}

fn session(clients: usize, seconds: f64) -> (ServerReport, Vec<kdcap_net::ClientReport>) {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut config = ServerConfig::new(
        scene(dir.path(), clients),
        "127.0.0.1:0".parse().expect("addr"),
    );
    config.cert_dir = dir.path().join("certs");
    let server = Server::bind(&config).expect("bind");
    let client = |i: usize| ClientConfig {
        server: server.local_addr(),
        character: format!("c{i}"),
        token: server.token().to_owned(),
        fingerprint: server.fingerprint().to_owned(),
        source: ClientSource::Standin("default".into()),
        seconds: None,
        receiver_access: kdcap_mocap::ReceiverAccess::default(),
        source_rate_hz: None,
        view: None,
    };
    let threads: Vec<_> = (0..clients)
        .map(|i| {
            let config = client(i);
            std::thread::spawn(move || run_client(&config).expect("client"))
        })
        .collect();
    let report = server.run(seconds).expect("server");
    let clients = threads
        .into_iter()
        .map(|t| t.join().expect("client thread"))
        .collect();
    (report, clients)
}

fn print(label: &str, report: &ServerReport, clients: &[kdcap_net::ClientReport]) {
    let max = |f: &dyn Fn(&kdcap_net::ClientLinkReport) -> f64| {
        report.clients.iter().map(f).fold(0.0, f64::max)
    };
    let sent: u64 = clients.iter().map(|c| c.samples_sent).sum();
    let received: u64 = report.clients.iter().map(|c| c.samples_received).sum();
    let accepted: u64 = report.clients.iter().map(|c| c.samples_accepted).sum();
    let capacity: u64 = report
        .clients
        .iter()
        .map(|c| c.samples_dropped_queue_full + c.samples_rate_limited)
        .sum();
    let states: u64 = clients.iter().map(|c| c.states_received).sum();
    let scene = &report.scene;
    let step_us = scene.controller_us_median + scene.physics_us_median;
    println!("{label}");
    println!(
        "  capture → step ms, worst client: p50 {:.2}  p99 {:.2}",
        max(&|c| c.sample_to_step_ms_p50),
        max(&|c| c.sample_to_step_ms_p99)
    );
    println!(
        "  capture → arrival ms, worst client: p50 {:.2}  p99 {:.2}",
        max(&|c| c.sample_age_ms_p50),
        max(&|c| c.sample_age_ms_p99)
    );
    println!(
        "  server ping rtt ms, worst client: p50 {:.2}  p99 {:.2}",
        max(&|c| c.rtt_ms_p50),
        max(&|c| c.rtt_ms_p99)
    );
    println!(
        "  samples: sent {sent}, received {received}, accepted {accepted}, dropped for capacity {capacity}"
    );
    println!(
        "  states received by all clients: {states} ({:.0} Hz per client)",
        clients.iter().map(|c| c.state_rate_hz).sum::<f64>() / clients.len().max(1) as f64
    );
    println!(
        "  server step median {step_us:.0} µs of {:.0} µs budget; realtime factor {:.3}; lag let go {:.3} s",
        scene.physics_dt * 1e6,
        scene.realtime_factor,
        report.lag_seconds
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    // `cargo bench` passes `--bench`; without it (`cargo test --all-targets`) this is a smoke run.
    let seconds = if !args.iter().any(|a| a == "--bench") {
        1.5
    } else if args.iter().any(|a| a == "--quick") {
        4.0
    } else {
        15.0
    };
    let (report, clients) = session(1, seconds);
    print(&format!("1 client, {seconds} s"), &report, &clients);
    let (report, clients) = session(8, seconds);
    print(
        &format!("8 clients at 120 Hz, {seconds} s"),
        &report,
        &clients,
    );
}
