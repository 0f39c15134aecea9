//! Malformed BVH input: every defect gives its own error variant with the line and column where
//! it is, never a panic, and never an allocation driven by the header's claims.

use std::fmt::Write as _;

use kdcap_mocap::bvh::{BvhError, MAX_NESTING_DEPTH, parse_bvh, parse_bvh_bytes};

const VALID: &str = "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n\tJOINT Head\n\t{\n\t\tOFFSET 0 12 0\n\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 3 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 2\nFrame Time: 0.0083333\n0 90 0 1 2 3 4 5 6\n1 91 1 2 3 4 5 6 7\n";

fn err(text: &str) -> BvhError {
    match parse_bvh(text) {
        Ok(clip) => panic!("parsed {} frames from malformed input", clip.frame_count()),
        Err(e) => e,
    }
}

#[test]
fn the_base_text_is_valid() {
    let clip = parse_bvh(VALID).unwrap();
    assert_eq!(clip.frame_count(), 2);
    assert_eq!(
        clip.skeleton().joints[1].end_site,
        Some(glam::Vec3::new(0.0, 3.0, 0.0))
    );
}

#[test]
fn empty_file() {
    let e = err("");
    assert!(
        matches!(
            e,
            BvhError::UnexpectedEnd {
                line: 1,
                col: 1,
                expected: "`HIERARCHY`"
            }
        ),
        "{e}"
    );
    assert_eq!(
        e.to_string(),
        "1:1: expected `HIERARCHY`, found end of file"
    );
    assert!(matches!(
        err(" \r\n\t\n"),
        BvhError::UnexpectedEnd { line: 3, .. }
    ));
}

#[test]
fn truncated_file_at_every_byte_is_an_error() {
    // Cutting the text anywhere before the last row's final value fails cleanly.
    let last_row_end = VALID.trim_end().len() - 1;
    for cut in 0..last_row_end {
        assert!(parse_bvh(&VALID[..cut]).is_err(), "cut at {cut} parsed");
    }
    let e = err(&VALID[..VALID.find("1 91").unwrap()]);
    assert!(
        matches!(
            e,
            BvhError::MissingFrames {
                line: 20,
                declared: 2,
                found: 1,
                ..
            }
        ),
        "{e}"
    );
    let e = err(&VALID[..VALID.find("Head").unwrap()]);
    assert!(
        matches!(
            e,
            BvhError::UnexpectedEnd {
                line: 6,
                expected: "a joint name",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn missing_motion() {
    let e = err(&VALID[..VALID.find("MOTION").unwrap()]);
    assert!(
        matches!(
            e,
            BvhError::UnexpectedEnd {
                line: 16,
                expected: "`MOTION` after the hierarchy",
                ..
            }
        ),
        "{e}"
    );
    let e = err(&VALID.replace("MOTION", "MOTON"));
    assert!(
        matches!(
            e,
            BvhError::Unexpected {
                line: 16,
                col: 1,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn too_few_and_too_many_values_on_a_row() {
    let e = err(&VALID.replace("1 91 1 2 3 4 5 6 7", "1 91 1 2 3 4 5 6"));
    assert!(
        matches!(
            e,
            BvhError::ValueCount {
                line: 20,
                col: 17,
                frame: 1,
                expected: 9,
                found: 8
            }
        ),
        "{e}"
    );
    assert_eq!(
        e.to_string(),
        "20:17: frame 1 has 8 values, expected 9 (one per channel)"
    );
    let e = err(&VALID.replace("0 90 0 1 2 3 4 5 6", "0 90 0 1 2 3 4 5 6 7"));
    assert!(
        matches!(
            e,
            BvhError::ValueCount {
                line: 19,
                col: 20,
                frame: 0,
                expected: 9,
                found: 10
            }
        ),
        "{e}"
    );
}

#[test]
fn bad_number() {
    let e = err(&VALID.replace("0 90 0 1", "0 9x0 0 1"));
    assert!(
        matches!(&e, BvhError::BadNumber { line: 19, col: 3, found, .. } if found == "9x0"),
        "{e}"
    );
    let e = err(&VALID.replace("OFFSET 0 12 0", "OFFSET 0 1.2.3 0"));
    assert!(
        matches!(
            e,
            BvhError::BadNumber {
                line: 8,
                expected: "the Y offset",
                ..
            }
        ),
        "{e}"
    );
    let e = err(&VALID.replace("0 90 0 1", "0 nan 0 1"));
    assert!(
        matches!(
            e,
            BvhError::BadNumber {
                line: 19,
                col: 3,
                ..
            }
        ),
        "{e}"
    );
    let e = err(&VALID.replace("0 90 0 1", "0 1e39 0 1"));
    assert!(
        matches!(
            e,
            BvhError::BadNumber {
                line: 19,
                col: 3,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn unknown_channel() {
    let e = err(&VALID.replace("3 Zrotation", "3 Wrotation"));
    assert!(
        matches!(&e, BvhError::UnknownChannel { line: 9, col: 14, name } if name == "Wrotation"),
        "{e}"
    );
    let e = err(&VALID.replace("CHANNELS 3", "CHANNELS 7"));
    assert!(
        matches!(
            e,
            BvhError::Unexpected {
                line: 9,
                expected: "a channel count from 0 to 6",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn negative_and_absurd_frame_counts() {
    let e = err(&VALID.replace("Frames: 2", "Frames: -2"));
    assert!(
        matches!(
            e,
            BvhError::FrameCount {
                line: 17,
                col: 9,
                ..
            }
        ),
        "{e}"
    );
    let e = err(&VALID.replace("Frames: 2", "Frames: 2.5"));
    assert!(matches!(e, BvhError::FrameCount { .. }), "{e}");
    let e = err(&VALID.replace("Frames: 2", "Frames: 99999999999999999999999"));
    assert!(matches!(e, BvhError::FrameCount { .. }), "{e}");
    // A large claim with two rows fails where the data ends; it must not allocate for the
    // claim. Past MAX_FRAMES the claim itself is refused.
    let e = err(&VALID.replace("Frames: 2", "Frames: 999999"));
    assert!(
        matches!(
            e,
            BvhError::MissingFrames {
                declared: 999_999,
                found: 2,
                ..
            }
        ),
        "{e}"
    );
    let e = err(&VALID.replace("Frames: 2", &format!("Frames: {}", usize::MAX)));
    assert!(matches!(e, BvhError::TooManyFrames { .. }), "{e}");
    let e = err(&VALID.replace("Frames: 2", "Frames: 1"));
    assert!(
        matches!(
            e,
            BvhError::TrailingData {
                line: 20,
                col: 1,
                declared: 1,
                ..
            }
        ),
        "{e}"
    );
    let e = err(&VALID.replace("Frame Time: 0.0083333", "Frame Time: 0"));
    assert!(
        matches!(
            e,
            BvhError::FrameTime {
                line: 18,
                col: 13,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn ten_thousand_nested_joints_are_rejected_without_overflow() {
    let mut text = String::from("HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\n");
    for i in 1..=10_000 {
        write!(text, "JOINT J{i}\n{{\nOFFSET 0 1 0\nCHANNELS 1 Xrotation\n").unwrap();
    }
    text.push_str(&"}\n".repeat(10_001));
    text.push_str("MOTION\nFrames: 0\nFrame Time: 0.01\n");
    let e = err(&text);
    assert!(
        matches!(
            e,
            BvhError::TooDeep {
                max_depth: MAX_NESTING_DEPTH,
                ..
            }
        ),
        "{e}"
    );
    // The deepest accepted nesting still parses.
    let mut ok = String::from("HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\n");
    for i in 1..MAX_NESTING_DEPTH {
        write!(ok, "JOINT J{i}\n{{\nOFFSET 0 1 0\n").unwrap();
    }
    ok.push_str(&"}\n".repeat(MAX_NESTING_DEPTH));
    ok.push_str("MOTION\nFrames: 0\nFrame Time: 0.01\n");
    assert_eq!(
        parse_bvh(&ok).unwrap().skeleton().joint_count(),
        MAX_NESTING_DEPTH
    );
}

#[test]
fn binary_garbage() {
    let mut bytes: Vec<u8> = (0..4096_u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    let e = parse_bvh_bytes(&bytes).unwrap_err();
    assert!(
        matches!(
            e,
            BvhError::Unexpected {
                line: 1,
                expected: "`HIERARCHY`",
                ..
            }
        ),
        "{e}"
    );
    // The message stays one short line whatever the garbage.
    assert!(
        !e.to_string().contains('\n') && e.to_string().len() < 200,
        "{e}"
    );
    // Garbage after a valid header start, and a name that is not UTF-8.
    bytes.splice(0..0, b"HIERARCHY\nROOT ".iter().copied());
    assert!(parse_bvh_bytes(&bytes).is_err());
    let e = parse_bvh_bytes(b"HIERARCHY\nROOT \xff\xfe\n{").unwrap_err();
    assert!(
        matches!(e, BvhError::InvalidUtf8 { line: 2, col: 6 }),
        "{e}"
    );
}

#[test]
fn accepted_variations() {
    // CRLF, tabs and spaces mixed, exponents, keywords in other case, a 6-channel non-root joint.
    let text = VALID
        .replace('\n', "\r\n")
        .replace("0 90 0 1", "0e0 9.0E1 -0.0 1e+0")
        .replace(
            "CHANNELS 3 Zrotation Yrotation Xrotation",
            "channels 6 Xposition Yposition Zposition XROTATION Yrotation Zrotation",
        )
        .replace("4 5 6\r\n", "4 5 6 7 8 9\r\n")
        .replace("5 6 7\r\n", "5 6 7 8 9 10\r\n");
    let clip = parse_bvh(&text).unwrap();
    assert_eq!(clip.channel_count(), 12);
    assert_eq!(clip.frame_values(0).unwrap()[..4], [0.0, 90.0, 0.0, 1.0]);
    // The non-root joint's position channels replace its OFFSET.
    assert_eq!(clip.pose(1).translations[1], glam::Vec3::new(5.0, 6.0, 7.0));
}

#[test]
fn comment_lines_are_skipped_and_their_line_numbers_kept() {
    let commented = VALID.replacen(
        "HIERARCHY\n",
        "HIERARCHY\n# start timecode 10:00:00:00 at 120 fps\n",
        1,
    );
    let clip = parse_bvh(&commented).unwrap();
    assert_eq!(clip, parse_bvh(VALID).unwrap());
    // An error after the comment still names its line.
    let broken = commented.replacen("OFFSET 0 12 0", "OFFSET 0 x 0", 1);
    let message = parse_bvh(&broken).unwrap_err().to_string();
    assert!(message.starts_with("9:"), "{message}");
}
