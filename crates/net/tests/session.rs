//! Server and clients in one process, on loopback: two actors drive their own characters and
//! agree with the server on the state; a lossy relay; refusals and garbage; a client that
//! comes back; scene objects' poses reach the client as the server had them.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

mod common;

use std::time::Duration;

use common::{
    LossyRelay, client, scene_file, server_hash_at, start_configured, start_server,
    start_server_for,
};
use kdcap_net::{ClientReport, NetError, run_client};

fn distance(a: [f32; 3], b: [f32; 3]) -> f32 {
    glam::Vec3::from(a).distance(glam::Vec3::from(b))
}

fn check_hash_agrees(client: &ClientReport, server: &kdcap_net::ServerReport) {
    let hash = server_hash_at(server, client.last_state_step).unwrap_or_else(|| {
        panic!(
            "step {} of {} is not among the server's recent states",
            client.last_state_step, client.character
        )
    });
    assert_eq!(client.last_state_hash, hash, "{}", client.character);
}

#[test]
fn two_actors_drive_their_own_characters_and_agree_on_the_state() {
    let dir = tempfile::tempdir().unwrap();
    let server = start_server(dir.path(), 8.0);
    let left = client(&server, "left", "stroll");
    let right = client(&server, "1", "tug_of_war");
    let a = std::thread::spawn(move || run_client(&left).unwrap());
    let b = std::thread::spawn(move || run_client(&right).unwrap());
    let (a, b) = (a.join().unwrap(), b.join().unwrap());
    let report = server.thread.join().unwrap();
    for c in [&a, &b] {
        assert_eq!(c.end_reason, "server ended the session", "{c:?}");
        let end = c.session_end.as_ref().unwrap();
        assert_eq!(end.step, report.scene.steps);
        assert_eq!(end.state_hash, report.scene.state_hash);
        check_hash_agrees(c, &report);
        // About 120 states a second per character for ~8 s, on loopback nearly all arrive.
        assert!(c.states_received > 2 * 800, "{c:?}");
        assert!(c.downlink_loss_fraction < 0.02, "{c:?}");
        assert!(c.characters.iter().all(|r| r.all_finite), "{c:?}");
        assert!(c.rtt_ms_p50 > 0.0 && c.rtt_ms_p99 < 100.0, "{c:?}");
    }
    assert_eq!(
        (a.character.as_str(), b.character.as_str()),
        ("left", "right")
    );
    for (link, sent) in report.clients.iter().zip([a.samples_sent, b.samples_sent]) {
        assert_eq!(link.joins, 1, "{link:?}");
        assert_eq!(link.reconnects, 0, "{link:?}");
        assert!(
            link.samples_received + 5 >= sent && sent > 700,
            "{link:?} of {sent}"
        );
        assert!(
            link.samples_accepted as f64 > 0.95 * link.samples_received as f64,
            "{link:?}"
        );
        assert!(link.rtt_ms_p50 > 0.0, "{link:?}");
    }
    // The stroll walks out 1.2 m/s from 1.5 s on; the tug of war stays near its place; the
    // scene's own source (idle) would move neither. Each character followed its own client.
    let walked = |r: &ClientReport, i: usize| {
        distance(r.characters[i].first_root_m, r.characters[i].last_root_m)
    };
    assert!(walked(&a, 0) > 2.5, "left moved {} m", walked(&a, 0));
    assert!(walked(&a, 1) < 1.0, "right moved {} m", walked(&a, 1));
    assert!((walked(&a, 0) - walked(&b, 0)).abs() < 0.05);
    for c in &report.scene.characters {
        assert_eq!(c.nan_events, 0, "{c:?}");
    }
}

#[test]
fn a_lossy_link_holds_and_the_reports_show_the_loss() {
    let dir = tempfile::tempdir().unwrap();
    let server = start_server(dir.path(), 8.0);
    let relay = LossyRelay::start(server.addr, 0.10, Duration::from_millis(50), 7);
    let mut lossy = client(&server, "left", "stroll");
    lossy.server = relay.addr;
    let clean = client(&server, "right", "tug_of_war");
    let a = std::thread::spawn(move || run_client(&lossy).unwrap());
    let b = std::thread::spawn(move || run_client(&clean).unwrap());
    let (a, b) = (a.join().unwrap(), b.join().unwrap());
    let report = server.thread.join().unwrap();
    let dropped = relay.dropped.load(std::sync::atomic::Ordering::Relaxed);
    let forwarded = relay.forwarded.load(std::sync::atomic::Ordering::Relaxed);
    let loss = dropped as f64 / (dropped + forwarded) as f64;
    assert!((0.07..0.13).contains(&loss), "the relay dropped {loss}");
    drop(relay);
    assert!(dropped > 100, "the relay dropped {dropped}");
    for c in &report.scene.characters {
        assert_eq!(c.nan_events, 0, "{c:?}");
    }
    assert!(a.characters.iter().all(|r| r.all_finite));
    // The session held: states kept coming to the end, the end message arrived.
    assert_eq!(a.end_reason, "server ended the session", "{a:?}");
    check_hash_agrees(&a, &report);
    check_hash_agrees(&b, &report);
    assert!((0.05..0.2).contains(&a.downlink_loss_fraction), "{a:?}");
    assert!(a.states_reordered > 10, "{a:?}");
    assert!(b.downlink_loss_fraction < 0.02, "{b:?}");
    let link = &report.clients[0];
    assert!((0.05..0.2).contains(&link.uplink_loss_fraction), "{link:?}");
    // With 0–50 ms of jitter on 8 ms spacing many samples arrive behind a newer one: they are
    // rejected (the newest wins); every sample is accounted for (but those that arrived in
    // the last moments, after the final step polled the queue).
    assert!(link.samples_accepted > 250, "{link:?}");
    assert!(link.samples_out_of_order > 50, "{link:?}");
    assert!(
        link.samples_accepted + link.samples_rejected + 30 >= link.samples_received,
        "{link:?}"
    );
    assert!(link.rtt_ms_p50 > 5.0, "{link:?}");
    assert!(
        report.clients[1].uplink_loss_fraction < 0.02,
        "{:?}",
        report.clients[1]
    );
}

#[test]
fn bad_tokens_unknown_characters_and_garbage_are_refused_and_counted() {
    let dir = tempfile::tempdir().unwrap();
    let server = start_server(dir.path(), 6.0);
    let good = client(&server, "left", "tug_of_war");
    let good = std::thread::spawn(move || run_client(&good).unwrap());
    std::thread::sleep(Duration::from_millis(500));
    let mut wrong = client(&server, "right", "stroll");
    wrong.token = "not-the-token".into();
    let mut none = wrong.clone();
    none.token.clear();
    let mut unknown = client(&server, "middle", "stroll");
    unknown.seconds = Some(1.0);
    let mut untrusted = client(&server, "right", "stroll");
    untrusted.fingerprint = "00".repeat(32);
    for (config, expect) in [
        (&wrong, "wrong token"),
        (&none, "no token"),
        (&unknown, "no character `middle` (it has left, right)"),
    ] {
        match run_client(config) {
            Err(NetError::Refused(reason)) => assert!(reason.contains(expect), "{reason}"),
            other => panic!("{expect}: {other:?}"),
        }
    }
    match run_client(&untrusted) {
        Err(NetError::Connection(reason)) => assert!(reason.contains("fingerprint"), "{reason}"),
        other => panic!("untrusted certificate: {other:?}"),
    }
    let garbage_sent = garbage_client(&server);
    // Raw UDP garbage at the QUIC port is dropped by the endpoint.
    let udp = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    for k in 0..200_u32 {
        udp.send_to(&k.to_le_bytes().repeat(50), server.addr)
            .unwrap();
    }
    let good = good.join().unwrap();
    let report = server.thread.join().unwrap();
    assert_eq!(report.refused_joins, 3, "{:?}", report.refusals);
    assert!(report.refusals.iter().any(|r| r.contains("wrong token")));
    let left = &report.clients[0];
    let right = &report.clients[1];
    // The garbage client held `right`: every one of its datagrams was counted and dropped.
    assert_eq!(right.datagrams_malformed, garbage_sent, "{right:?}");
    // The flood arrived (QUIC datagrams on loopback) and was cut to the rate limit.
    assert!(right.samples_received > FLOOD * 9 / 10, "{right:?}");
    assert!(
        right.samples_rate_limited > right.samples_received - 100,
        "{right:?}"
    );
    // The good session went on untouched.
    assert_eq!(left.joins, 1);
    assert_eq!(left.datagrams_malformed, 0);
    assert!(
        left.samples_accepted as f64 > 0.95 * left.samples_received as f64,
        "{left:?}"
    );
    assert_eq!(good.end_reason, "server ended the session");
    check_hash_agrees(&good, &report);
    for c in &report.scene.characters {
        assert_eq!(c.nan_events, 0, "{c:?}");
    }
}

/// Well-formed samples the garbage client floods the server with.
const FLOOD: u64 = 400;

/// Joins `right` properly, then sends garbage datagrams (random bytes, truncated samples,
/// samples with another client's id, a state) and a flood of samples, and leaves; returns how
/// many garbage datagrams it sent.
fn garbage_client(server: &common::RunningServer) -> u64 {
    use kdcap_net::datagram::{SampleDatagram, SegmentPose, StateDatagram};
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    runtime.block_on(async {
        let common::RawClient {
            endpoint,
            connection,
            welcome,
            control: _control,
        } = common::raw_join(server, "right").await;
        let joints = welcome.skeleton.joint_count();
        let mut sent = 0;
        let mut rng = common::Rng(99);
        let mut bytes = Vec::new();
        for k in 0..300_u64 {
            let datagram = match k % 4 {
                0 => (0..=(k % 200))
                    .map(|_| (rng.next_f64() * 256.0) as u8)
                    .collect(),
                1 => {
                    SampleDatagram {
                        client_id: welcome.client_id,
                        sequence: k,
                        rotations: vec![glam::Quat::IDENTITY; joints],
                        ..Default::default()
                    }
                    .encode_into(&mut bytes)
                    .unwrap();
                    bytes[..bytes.len() - 3].to_vec()
                }
                2 => {
                    SampleDatagram {
                        client_id: welcome.client_id + 1000,
                        sequence: k,
                        rotations: vec![glam::Quat::IDENTITY; joints],
                        ..Default::default()
                    }
                    .encode_into(&mut bytes)
                    .unwrap();
                    bytes.clone()
                }
                _ => {
                    StateDatagram {
                        segments: vec![SegmentPose::default()],
                        ..Default::default()
                    }
                    .encode_into(&mut bytes)
                    .unwrap();
                    bytes.clone()
                }
            };
            connection
                .send_datagram(bytes::Bytes::from(datagram))
                .unwrap();
            sent += 1;
            tokio::time::sleep(Duration::from_millis(2)).await;
        }
        // A flood of well-formed samples, far over the 480/s limit (bursts of 32).
        for k in 0..FLOOD {
            SampleDatagram {
                client_id: welcome.client_id,
                sequence: k,
                rotations: vec![glam::Quat::IDENTITY; joints],
                ..Default::default()
            }
            .encode_into(&mut bytes)
            .unwrap();
            connection
                .send_datagram_wait(bytes::Bytes::copy_from_slice(&bytes))
                .await
                .unwrap();
        }
        // Let the last ones arrive before leaving.
        tokio::time::sleep(Duration::from_millis(300)).await;
        connection.close(0_u32.into(), b"done");
        endpoint.wait_idle().await;
        sent
    })
}

#[test]
fn a_client_that_leaves_and_comes_back_gets_its_character_again() {
    let dir = tempfile::tempdir().unwrap();
    let server = start_server(dir.path(), 9.0);
    let steady = client(&server, "right", "tug_of_war");
    let steady = std::thread::spawn(move || run_client(&steady).unwrap());
    let mut first = client(&server, "left", "stroll");
    first.seconds = Some(2.5);
    let first = run_client(&first).unwrap();
    assert_eq!(first.end_reason, "seconds elapsed");
    // Away for a second: the character holds its last pose meanwhile.
    std::thread::sleep(Duration::from_secs(1));
    let again = run_client(&client(&server, "left", "stroll")).unwrap();
    let steady = steady.join().unwrap();
    let report = server.thread.join().unwrap();
    let left = &report.clients[0];
    assert_eq!((left.joins, left.reconnects), (2, 1), "{left:?}");
    assert!(left.connected_at_end, "{left:?}");
    // The returning client's samples were accepted from its first (numbering restarted).
    assert!(
        left.samples_accepted as f64 > 0.95 * (first.samples_sent + again.samples_sent) as f64,
        "{left:?} {first:?} {again:?}"
    );
    assert!(again.states_received > 500, "{again:?}");
    check_hash_agrees(&again, &report);
    check_hash_agrees(&steady, &report);
    assert_eq!(report.clients[1].reconnects, 0);
    for c in &report.scene.characters {
        assert_eq!(c.nan_events, 0, "{c:?}");
    }
}

#[test]
fn the_paper_scenes_are_playable_by_two_remote_actors() {
    let scenes = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    for (scene, scripts) in [
        ("tug_of_war.ron", ["tug_of_war", "tug_of_war"]),
        ("giant.ron", ["giant", "default"]),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let server = start_server_for(&scenes.join(scene), dir.path(), 6.0);
        let clients: Vec<_> = scripts
            .iter()
            .enumerate()
            .map(|(i, script)| {
                let config = client(&server, &i.to_string(), script);
                std::thread::spawn(move || run_client(&config).unwrap())
            })
            .collect();
        let clients: Vec<ClientReport> = clients.into_iter().map(|c| c.join().unwrap()).collect();
        let report = server.thread.join().unwrap();
        for (c, link) in clients.iter().zip(&report.clients) {
            check_hash_agrees(c, &report);
            assert_eq!(c.character, link.character);
            assert!(
                link.samples_accepted as f64 > 0.95 * c.samples_sent as f64,
                "{scene}: {link:?}"
            );
        }
        for c in &report.scene.characters {
            assert_eq!(c.nan_events, 0, "{scene}: {c:?}");
        }
    }
}

#[test]
fn connections_beyond_the_limit_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let server = start_configured(&scene_file(dir.path()), dir.path(), 4.0, |c| {
        c.max_connections = 1;
    });
    let first = client(&server, "left", "tug_of_war");
    let first = std::thread::spawn(move || run_client(&first).unwrap());
    std::thread::sleep(Duration::from_secs(1));
    // The place is counted once the join is accepted: the second client is told why.
    match run_client(&client(&server, "right", "stroll")) {
        Err(NetError::Refused(reason)) => assert!(
            reason.contains("too many clients (1 at most; kdcap serve --max-clients)"),
            "{reason}"
        ),
        other => panic!("a second client over the limit of one: {other:?}"),
    }
    let first = first.join().unwrap();
    let report = server.thread.join().unwrap();
    assert_eq!(report.refused_joins, 1, "{:?}", report.refusals);
    assert!(report.refusals[0].contains("too many clients"));
    check_hash_agrees(&first, &report);
    assert_eq!(report.clients[1].joins, 0);
}

/// One character and 44 small boxes falling from 200 m, 2 m apart and far from it: more
/// objects than one objects datagram carries, each in free fall (no contact with anything),
/// so their motion is the same whatever the client's performer does.
fn falling_boxes_scene() -> String {
    use std::fmt::Write;
    let mut boxes = String::new();
    for i in 0..44 {
        write!(
            boxes,
            "(name: \"box{i}\", shape: Box(half_extents_m: (0.1, 0.1, 0.1)), \
             body: Dynamic(mass_kg: 1.0), position: ({}.0, 200.0, 0.0), \
             yaw_pitch_roll_deg: ({i}.0, 10.0, 0.0)),",
            10 + 2 * i
        )
        .unwrap();
    }
    format!("(characters: [(name: \"left\", source: StandIn(\"default\"))], objects: [{boxes}])")
}

#[test]
fn a_client_receives_the_object_poses_of_the_server_at_the_same_step() {
    use std::collections::BTreeMap;

    use kdcap_net::datagram::{Datagram, ObjectsDatagram};
    use kdcap_scene::{RunOptions, Scene, World};

    let dir = tempfile::tempdir().unwrap();
    let scene_path = dir.path().join("boxes.ron");
    std::fs::write(&scene_path, falling_boxes_scene()).unwrap();
    let server = start_server_for(&scene_path, dir.path(), 2.0);
    let (welcome_tx, _welcome_rx) = std::sync::mpsc::channel();
    let (states_tx, states_rx) = std::sync::mpsc::channel();
    let mut config = client(&server, "left", "stroll");
    config.view = Some(kdcap_net::ViewFeed {
        welcome: welcome_tx,
        states: states_tx,
    });
    let report = run_client(&config).unwrap();
    let server_report = server.thread.join().unwrap();
    assert_eq!(report.end_reason, "server ended the session", "{report:?}");
    let mut batches: BTreeMap<u64, Vec<ObjectsDatagram>> = BTreeMap::default();
    let mut state_hashes = BTreeMap::new();
    for datagram in states_rx.try_iter() {
        match datagram {
            Datagram::Objects(o) => batches.entry(o.step).or_default().push(o),
            Datagram::State(s) => {
                state_hashes.insert(s.step, s.state_hash);
            }
            Datagram::Sample(_) => panic!("a sample downlink"),
        }
    }
    // Two datagrams a state, objects 0..40 and 40..44 (on loopback nearly all arrive).
    let expected = 2 * report.states_received;
    assert!(
        report.objects_received <= expected + 4 && report.objects_received * 50 >= expected * 49,
        "{report:?}"
    );
    let (&step, batch) = batches
        .iter()
        .rev()
        .find(|(_, b)| b.len() == 2)
        .expect("a step with both object batches");
    let mut batch = batch.clone();
    batch.sort_by_key(|o| o.first);
    assert_eq!(
        batch
            .iter()
            .map(|o| (o.first, o.poses.len(), o.total))
            .collect::<Vec<_>>(),
        [(0, 40, 44), (40, 4, 44)]
    );
    for o in &batch {
        assert_eq!(Some(&o.state_hash), state_hashes.get(&step));
        assert_eq!(
            Some(format!("{:016x}", o.state_hash).as_str()),
            server_hash_at(&server_report, step)
        );
    }
    // The server's objects at that step: the same scene stepped as often here (free fall is
    // untouched by the character, which the client performed).
    let scene = Scene::load(&scene_path).unwrap();
    let mut world = World::from_scene(&scene, &RunOptions::default()).unwrap();
    assert_eq!(world.objects.len(), 44);
    let start: Vec<_> = world
        .objects
        .iter()
        .map(|o| o.pose(&world.physics))
        .collect();
    for _ in 0..step {
        world.step();
    }
    let received = batch.iter().flat_map(|o| &o.poses);
    for ((object, pose), (start_m, _)) in world.objects.iter().zip(received).zip(start) {
        let (origin_m, rotation) = object.pose(&world.physics);
        assert_eq!(
            (pose.origin_m, pose.rotation),
            (origin_m, rotation),
            "{}",
            object.name()
        );
        let fallen_m = start_m.y - origin_m.y;
        let t = world.time_s();
        assert!(
            (fallen_m - 0.5 * 9.81 * (t * t) as f32).abs() < 0.05 * fallen_m && t > 1.0,
            "{} fell {fallen_m} m in {t} s",
            object.name()
        );
    }
}
