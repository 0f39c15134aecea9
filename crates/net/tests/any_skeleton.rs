//! Remote actors on their own skeletons, on loopback: two clients join the tug of war with CMU
//! clips (31 joints, one in inches-like units, one in metres) and the server builds each
//! character on its client's skeleton; a skeleton no character can stand on is refused.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod common;

use common::{client, server_hash_at, start_server_for};
use kdcap_net::control::{ControlMessage, decode_control};
use kdcap_net::{ClientSource, NetError, run_client};
use kdcap_testkit::testdata::shared_data;

/// Joins as a version 2 client would (no skeleton flag, version 2) and returns the refusal.
fn old_peer_refusal(server: &common::RunningServer) -> String {
    let join = ControlMessage::Join {
        token: server.token.clone(),
        character: "left".into(),
        skeleton: None,
    };
    let mut frame = join.encode().unwrap();
    frame.pop();
    frame[4 + 5] = 2;
    let len = (frame.len() - 4) as u32;
    frame[..4].copy_from_slice(&len.to_le_bytes());
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    runtime.block_on(async {
        let mut endpoint = quinn::Endpoint::client("127.0.0.1:0".parse().unwrap()).unwrap();
        endpoint.set_default_client_config(
            kdcap_net::tls::quic_client_config(&server.fingerprint).unwrap(),
        );
        let connection = endpoint
            .connect(server.addr, kdcap_net::tls::SERVER_NAME)
            .unwrap()
            .await
            .unwrap();
        let (mut send, mut recv) = connection.open_bi().await.unwrap();
        send.write_all(&frame).await.unwrap();
        let mut prefix = [0; 4];
        recv.read_exact(&mut prefix).await.unwrap();
        let mut body = vec![0; u32::from_le_bytes(prefix) as usize];
        recv.read_exact(&mut body).await.unwrap();
        match decode_control(&body).unwrap() {
            ControlMessage::Refused { reason } => reason,
            other => panic!("not refused: {other:?}"),
        }
    })
}

#[test]
fn cmu_clips_drive_the_tug_of_war_on_their_own_skeletons() {
    let (Some(red_clip), Some(blue_clip)) = (
        shared_data("mocap/cmu/131_01.bvh"),
        shared_data("mocap/cmu/scaled_131_02.bvh"),
    ) else {
        return;
    };
    let scene =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/tug_of_war.ron");
    let dir = tempfile::tempdir().unwrap();
    let server = start_server_for(&scene, dir.path(), 6.0);
    let clients: Vec<_> = [("red", red_clip), ("blue", blue_clip)]
        .into_iter()
        .map(|(name, clip)| {
            let mut config = client(&server, name, "unused");
            config.source = ClientSource::Clip(clip);
            std::thread::spawn(move || run_client(&config).unwrap())
        })
        .collect();
    let clients: Vec<_> = clients.into_iter().map(|c| c.join().unwrap()).collect();
    let report = server.thread.join().unwrap();
    for c in &report.scene.characters {
        // Built on the clients' CMU skeletons, not the stand-in's 21 joints.
        assert_eq!(c.joints, 31, "{c:?}");
        assert_eq!(c.nan_events, 0, "{c:?}");
        assert!(
            c.tracking_rms_m.is_finite() && c.samples_accepted > 120,
            "{c:?}"
        );
        // The scene's grasp commands still reach the rebuilt characters.
        assert_eq!(c.grasps.len(), 2, "{c:?}");
    }
    for (c, link) in clients.iter().zip(&report.clients) {
        assert_eq!(c.character, link.character);
        assert_eq!(c.end_reason, "server ended the session", "{c:?}");
        assert!(c.states_received > 100, "{c:?}");
        // Both characters' states arrive, the rebuilt ones' with all their segments.
        assert_eq!(c.characters.len(), 2, "{c:?}");
        assert!(
            c.characters.iter().all(|r| r.all_finite && r.states > 50),
            "{c:?}"
        );
        assert_eq!(
            server_hash_at(&report, c.last_state_step),
            Some(c.last_state_hash.as_str())
        );
        // The link carried them; the conditioning throws out the samples in which a CMU
        // joint turns faster than it allows (a thumb flipping), some percent of them.
        assert!(link.samples_received + 5 >= c.samples_sent, "{link:?}");
        assert!(
            link.samples_accepted as f64 > 0.8 * link.samples_received as f64,
            "{link:?}"
        );
    }
    // Placed as the scene says: blue stands 1.6 m in front of red, facing it.
    let red = &clients[0].characters[0].last_root_m;
    let blue = &clients[0].characters[1].last_root_m;
    assert!(blue[2] - red[2] > 0.5, "red {red:?} blue {blue:?}");
}

#[test]
fn a_skeleton_no_character_can_stand_on_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let clip = dir.path().join("one_joint.bvh");
    std::fs::write(
        &clip,
        "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n End Site\n {\n  OFFSET 0 10 0\n }\n}\nMOTION\nFrames: 2\nFrame Time: 0.0083333\n0 90 0 0 0 0\n0 90 0 0 0 0\n",
    )
    .unwrap();
    let server = common::start_server(dir.path(), 3.0);
    let mut config = client(&server, "left", "unused");
    config.source = ClientSource::Clip(clip);
    let err = run_client(&config).unwrap_err();
    assert!(
        matches!(&err, NetError::Refused(reason) if reason.contains("cannot be built on the skeleton sent (1 joints)")),
        "{err}"
    );
    let version_2 = old_peer_refusal(&server);
    assert!(
        version_2.contains("unsupported protocol version 2, expected 3"),
        "{version_2}"
    );
    let report = server.thread.join().unwrap();
    assert_eq!(report.refused_joins, 2, "{:?}", report.refusals);
    // The character was left as it was.
    assert_eq!(report.scene.characters[0].joints, 21);
}
