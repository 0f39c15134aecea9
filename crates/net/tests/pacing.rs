//! A client streaming a `udp:` receiver forwards at the source's rate, not at the rate
//! datagrams reach its port: a flood of 2000 poses a second at the receiver (from 127.0.0.1)
//! reaches the server at 1.25 × 120 Hz at most, under its 480/s limit.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod common;

use std::net::UdpSocket;
use std::time::{Duration, Instant};

use common::{client, start_server};
use kdcap_mocap::monotonic_now_s;
use kdcap_mocap::udp::UdpSender;
use kdcap_net::{ClientSource, run_client};
use kdcap_scene::{SourceSpec, open_source};

#[test]
fn a_flood_at_the_receiver_is_forwarded_at_the_source_rate() {
    let dir = tempfile::tempdir().unwrap();
    let server = start_server(dir.path(), 5.0);
    // The character's skeleton: the scene's stand-in performer's.
    let opened = open_source(&SourceSpec::StandIn("default".into()), None).unwrap();
    let skeleton = opened.source.skeleton().clone();
    let pose = kdcap_mocap::Pose::rest(&skeleton);
    let port = UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let mut config = client(&server, "left", "default");
    config.source = ClientSource::Udp(port);
    config.seconds = Some(2.5);
    let joined = std::thread::spawn(move || run_client(&config).unwrap());
    let mut sender = UdpSender::connect(("127.0.0.1", port), &skeleton).unwrap();
    let started = Instant::now();
    let mut flooded = 0_u64;
    while started.elapsed() < Duration::from_secs(4) && !joined.is_finished() {
        for _ in 0..2 {
            sender.send_pose(monotonic_now_s(), &pose).unwrap();
            flooded += 1;
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    let report = joined.join().unwrap();
    let link = &server.thread.join().unwrap().clients[0];
    println!(
        "flooded {flooded}, forwarded {}, superseded {} in {:.2} s; server rate-limited {}",
        report.samples_sent,
        report.samples_superseded,
        report.wall_seconds,
        link.samples_rate_limited
    );
    // At most 1.25 × 120 per second plus a burst of 4, over the whole session.
    let bound = 1.25 * 120.0 * report.wall_seconds + 4.0;
    assert!(
        (report.samples_sent as f64) <= bound,
        "{} sent of {flooded} flooded in {:.2} s (bound {bound:.0})",
        report.samples_sent,
        report.wall_seconds
    );
    assert!(report.samples_superseded > flooded / 2, "{report:?}");
    assert!(report.samples_sent > 100, "{report:?}");
    assert_eq!(link.samples_rate_limited, 0, "{link:?}");
}
