//! Admission on loopback: a played character is not taken silently (refused, or with
//! take-over allowed the first client is told why and fails); connections that never join do
//! not use up the clients' places; a forged sequence number cannot break the loss figures.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod common;

use std::time::Duration;

use common::{client, raw_join, scene_file, start_configured, start_server};
use kdcap_net::datagram::SampleDatagram;
use kdcap_net::{NetError, run_client};

#[test]
fn a_second_join_of_a_played_character_is_refused_with_why() {
    let dir = tempfile::tempdir().unwrap();
    let server = start_server(dir.path(), 4.0);
    let first = client(&server, "left", "tug_of_war");
    let first = std::thread::spawn(move || run_client(&first).unwrap());
    std::thread::sleep(Duration::from_secs(1));
    match run_client(&client(&server, "left", "stroll")) {
        Err(NetError::Refused(reason)) => {
            assert!(reason.contains("`left` is already played"), "{reason}");
            assert!(reason.contains("--allow-takeover"), "{reason}");
        }
        other => panic!("a second join of `left`: {other:?}"),
    }
    let first = first.join().unwrap();
    let report = server.thread.join().unwrap();
    assert_eq!(first.end_reason, "server ended the session", "{first:?}");
    assert_eq!((report.clients[0].joins, report.takeovers), (1, 0));
    assert_eq!(report.refused_joins, 1, "{:?}", report.refusals);
}

#[test]
fn with_take_over_allowed_the_replaced_client_is_told_why_and_fails() {
    let dir = tempfile::tempdir().unwrap();
    let server = start_configured(&scene_file(dir.path()), dir.path(), 4.0, |c| {
        c.allow_takeover = true;
    });
    let first = client(&server, "left", "tug_of_war");
    let first = std::thread::spawn(move || run_client(&first));
    std::thread::sleep(Duration::from_secs(1));
    let second = run_client(&client(&server, "left", "stroll")).unwrap();
    match first.join().unwrap() {
        Err(NetError::Replaced(reason)) => {
            assert!(
                reason.contains("`left` taken over by a new join"),
                "{reason}"
            );
        }
        other => panic!("the replaced client: {other:?}"),
    }
    let report = server.thread.join().unwrap();
    assert_eq!(second.end_reason, "server ended the session", "{second:?}");
    assert_eq!((report.clients[0].joins, report.takeovers), (2, 1));
}

#[test]
fn connections_that_never_join_do_not_take_the_clients_places() {
    let dir = tempfile::tempdir().unwrap();
    let server = start_configured(&scene_file(dir.path()), dir.path(), 4.0, |c| {
        c.max_connections = 1;
    });
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    // Three handshakes that complete (the address is validated) but never join.
    let idle = runtime.block_on(async {
        let mut endpoint = quinn::Endpoint::client("127.0.0.1:0".parse().unwrap()).unwrap();
        endpoint.set_default_client_config(
            kdcap_net::tls::quic_client_config(&server.fingerprint).unwrap(),
        );
        let mut idle = Vec::new();
        for _ in 0..3 {
            let connecting = endpoint
                .connect(server.addr, kdcap_net::tls::SERVER_NAME)
                .unwrap();
            idle.push(connecting.await.unwrap());
        }
        (endpoint, idle)
    });
    let mut joined = client(&server, "left", "tug_of_war");
    joined.seconds = Some(1.0);
    let joined = run_client(&joined).unwrap();
    drop(idle);
    let report = server.thread.join().unwrap();
    assert_eq!(joined.end_reason, "seconds elapsed", "{joined:?}");
    assert_eq!(report.clients[0].joins, 1, "{report:?}");
    // Each attempt was first sent a Retry (address validation).
    assert!(report.retries_sent >= 4, "{}", report.retries_sent);
}

#[test]
fn a_forged_top_sequence_number_leaves_the_loss_figures_in_range() {
    let dir = tempfile::tempdir().unwrap();
    let server = start_server(dir.path(), 3.0);
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let sequences: Vec<u64> = (0..100).chain([u64::MAX]).chain(100..200).collect();
    runtime.block_on(async {
        let raw = raw_join(&server, "right").await;
        let joints = raw.welcome.skeleton.joint_count();
        let mut bytes = Vec::new();
        for &sequence in &sequences {
            SampleDatagram {
                client_id: raw.welcome.client_id,
                sequence,
                rotations: vec![glam::Quat::IDENTITY; joints],
                ..Default::default()
            }
            .encode_into(&mut bytes)
            .unwrap();
            raw.connection
                .send_datagram_wait(bytes::Bytes::copy_from_slice(&bytes))
                .await
                .unwrap();
            // Under the 480/s limit.
            tokio::time::sleep(Duration::from_millis(4)).await;
        }
        tokio::time::sleep(Duration::from_millis(300)).await;
        raw.connection.close(0_u32.into(), b"done");
        raw.endpoint.wait_idle().await;
    });
    let report = server.thread.join().unwrap();
    let right = &report.clients[1];
    // Every sample was taken in (the server's task survived the forged number) ...
    assert_eq!(right.samples_received, sequences.len() as u64, "{right:?}");
    // ... and the jump to 2^64 − 1 and back counts as no loss, not 1.8e19 lost samples.
    assert_eq!(right.samples_lost, 0, "{right:?}");
    assert!(
        (0.0..=1.0).contains(&right.uplink_loss_fraction),
        "{right:?}"
    );
}
