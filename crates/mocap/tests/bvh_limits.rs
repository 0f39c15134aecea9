//! The BVH reader's size limits: bytes of a file (one that never ends, `/dev/zero` or a link to
//! it, included), joints of a hierarchy and frames of a clip, each refused with the limit in
//! the message.

#![expect(clippy::unwrap_used, reason = "tests panic on broken fixtures")]

use std::fmt::Write as _;

use kdcap_mocap::bvh::{BvhError, MAX_FRAMES, MAX_JOINTS, parse_bvh};
use kdcap_mocap::{BvhFileError, read_bvh_file};

/// A root with `children` joints under it and `frames` frames declared (none given).
fn hierarchy(children: usize, frames: usize) -> String {
    let mut text = String::from("HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n");
    for i in 0..children {
        write!(text, "JOINT J{i}\n{{\nOFFSET 0 1 0\n}}\n").unwrap();
    }
    write!(text, "}}\nMOTION\nFrames: {frames}\nFrame Time: 0.01\n").unwrap();
    text
}

#[test]
fn more_joints_than_the_limit_are_refused_at_the_first_one_too_many() {
    let ok = parse_bvh(&hierarchy(MAX_JOINTS - 1, 0)).unwrap();
    assert_eq!(ok.skeleton().joint_count(), MAX_JOINTS);
    let e = parse_bvh(&hierarchy(MAX_JOINTS, 0)).unwrap_err();
    // The root is on line 2, each child takes four lines from line 6.
    assert_eq!(
        e,
        BvhError::TooManyJoints {
            line: 6 + 4 * (MAX_JOINTS - 1),
            col: 1,
            max_joints: MAX_JOINTS
        }
    );
    assert_eq!(
        e.to_string(),
        format!(
            "{}:1: more than 1024 joints (the most a hierarchy may have)",
            6 + 4 * 1023
        )
    );
}

#[test]
fn more_frames_than_the_limit_are_refused_at_the_count() {
    let e = parse_bvh(&hierarchy(0, MAX_FRAMES + 1)).unwrap_err();
    assert_eq!(
        e.to_string(),
        "8:9: 1000001 frames declared, more than the 1000000 a clip may have"
    );
}

#[cfg(unix)]
#[test]
fn a_file_that_never_ends_is_refused_at_the_byte_limit() {
    let link = std::env::temp_dir().join(format!("kdcap-zero-{}.bvh", std::process::id()));
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
    for path in [std::path::Path::new("/dev/zero"), &link] {
        let e = read_bvh_file(path).unwrap_err();
        assert!(matches!(e, BvhFileError::TooLarge { .. }), "{e}");
        assert_eq!(
            e.to_string(),
            format!(
                "{}: larger than the 134217728 bytes a BVH file may have",
                path.display()
            )
        );
    }
    std::fs::remove_file(&link).unwrap();
}
