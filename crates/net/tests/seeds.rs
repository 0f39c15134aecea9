//! The fuzz seeds, written by hand from the byte layouts in `crates/net/PROTOCOL.md`, decode:
//! the document and the code agree.

use std::path::Path;

use kdcap_net::control::{ControlMessage, decode_control};
use kdcap_net::datagram::{Datagram, decode_datagram};

fn seeds(kind: &str) -> Vec<(String, Vec<u8>)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/seeds")
        .join(kind);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("seed folder")
        .map(|e| {
            let path = e.expect("entry").path();
            let name = path
                .file_name()
                .expect("name")
                .to_string_lossy()
                .into_owned();
            (name, std::fs::read(&path).expect("seed"))
        })
        .collect();
    files.sort();
    files
}

#[test]
fn datagram_seeds_decode_as_documented() {
    let files = seeds("datagram");
    assert_eq!(files.len(), 3);
    for (name, bytes) in files {
        match decode_datagram(&bytes).unwrap_or_else(|e| panic!("{name}: {e}")) {
            Datagram::Sample(s) => {
                assert_eq!(
                    (s.client_id, s.sequence, s.capture_time_s),
                    (7, 5, 1.5),
                    "{name}"
                );
                assert_eq!(s.rotations.len(), 2);
            }
            Datagram::State(s) => {
                assert_eq!(
                    (s.character, s.step, s.state_hash),
                    (1, 960, 0x0123_4567_89ab_cdef)
                );
                assert_eq!(s.segments.len(), 2);
            }
            Datagram::Objects(o) => {
                assert_eq!(
                    (o.first, o.total, o.step, o.state_hash),
                    (0, 2, 960, 0x0123_4567_89ab_cdef)
                );
                assert_eq!(o.poses.len(), 2);
                assert_eq!(o.poses[1].origin_m, glam::Vec3::new(3.0, 0.25, 0.0));
                assert!(o.poses[1].rotation.is_normalized());
            }
        }
    }
}

#[test]
fn control_seeds_decode_as_documented() {
    let files = seeds("control");
    assert_eq!(files.len(), 8);
    for (name, bytes) in files {
        let message = decode_control(&bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
        if let ControlMessage::Welcome(w) = &message {
            assert_eq!((w.client_id, w.state_every_steps), (7, 4));
            assert_eq!(w.skeleton.joints[1].parent, Some(0));
            assert_eq!(w.skeleton.joints[0].channels.len(), 6);
            assert!(w.skeleton.joints[1].end_site.is_some());
        }
        if let ControlMessage::Join {
            skeleton: Some(skeleton),
            ..
        } = &message
        {
            assert_eq!(skeleton.joints[1].parent, Some(0));
            assert_eq!(skeleton.joints[0].channels.len(), 6);
            assert_eq!(
                skeleton.joints[1].end_site,
                Some(glam::Vec3::new(0.0, 0.25, 0.0))
            );
        }
        assert_eq!(
            &message.encode().expect("encodes")[4..],
            &bytes[..],
            "{name}"
        );
    }
}
