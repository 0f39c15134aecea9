//! OSC 1.0 decoding: hand-written messages, every type tag through the encoder and back,
//! nested bundles, 4-byte alignment and NUL padding, malformed packets as errors with byte
//! offsets, bounded nesting, and random bytes never panicking.

use kdcap_mocap::osc::{
    MAX_BUNDLE_DEPTH, OscArg, OscError, OscMessage, OscPacket, append_element, begin_bundle,
    encode_bundle_message, encode_message, parse_packet,
};

fn message(bytes: &[u8]) -> OscMessage<'_> {
    match parse_packet(bytes).expect("a valid packet") {
        OscPacket::Message(m) => m,
        OscPacket::Bundle(_) => panic!("expected a message"),
    }
}

#[test]
fn a_hand_written_message_decodes() {
    // "/a" + NUL + pad, ",ifsb" + NULs to 8, int 7, float 1.5, "xyz\0", blob [1, 2, 3] + pad.
    let mut bytes = b"/a\0\0,ifsb\0\0\0".to_vec();
    bytes.extend_from_slice(&7_i32.to_be_bytes());
    bytes.extend_from_slice(&1.5_f32.to_be_bytes());
    bytes.extend_from_slice(b"xyz\0");
    bytes.extend_from_slice(&3_i32.to_be_bytes());
    bytes.extend_from_slice(&[1, 2, 3, 0]);
    let m = message(&bytes);
    assert_eq!(m.address(), "/a");
    let args: Vec<_> = m.args().map(Result::unwrap).collect();
    assert_eq!(
        args,
        [
            OscArg::Int(7),
            OscArg::Float(1.5),
            OscArg::String("xyz"),
            OscArg::Blob(&[1, 2, 3])
        ]
    );
}

#[test]
fn encoder_and_decoder_agree_on_every_type() {
    let args = [
        OscArg::Int(-5),
        OscArg::Float(0.25),
        OscArg::String("Hips"),
        OscArg::String(""),
        OscArg::Blob(&[9; 5]),
        OscArg::Long(-1 << 40),
        OscArg::Double(1e-300),
        OscArg::TimeTag(77),
        OscArg::Char(u32::from(b'q')),
        OscArg::Rgba(0x1122_3344),
        OscArg::Midi([1, 2, 3, 4]),
        OscArg::True,
        OscArg::False,
        OscArg::Nil,
        OscArg::Infinitum,
        OscArg::ArrayBegin,
        OscArg::Int(1),
        OscArg::ArrayEnd,
    ];
    let mut bytes = Vec::new();
    encode_message(&mut bytes, "/VMC/Ext/Test", &args);
    assert_eq!(bytes.len() % 4, 0);
    let m = message(&bytes);
    assert_eq!(m.address(), "/VMC/Ext/Test");
    let decoded: Vec<_> = m.args().map(Result::unwrap).collect();
    assert_eq!(decoded, args);
}

#[test]
fn bundles_nest_and_keep_their_time_tags() {
    let mut inner = Vec::new();
    begin_bundle(&mut inner, 42);
    encode_bundle_message(&mut inner, "/inner", &[OscArg::Int(2)]);
    let mut outer = Vec::new();
    begin_bundle(&mut outer, 41);
    encode_bundle_message(&mut outer, "/first", &[OscArg::Int(1)]);
    append_element(&mut outer, &inner);
    encode_bundle_message(&mut outer, "/last", &[]);
    let OscPacket::Bundle(bundle) = parse_packet(&outer).unwrap() else {
        panic!("expected a bundle");
    };
    assert_eq!(bundle.time_tag(), 41);
    let elements: Vec<_> = bundle.elements().map(Result::unwrap).collect();
    assert_eq!(elements.len(), 3);
    let OscPacket::Bundle(nested) = elements[1] else {
        panic!("expected a nested bundle");
    };
    assert_eq!(nested.time_tag(), 42);
    let OscPacket::Message(m) = nested.elements().next().unwrap().unwrap() else {
        panic!("expected a message");
    };
    assert_eq!(m.address(), "/inner");
    assert_eq!(m.args().next().unwrap().unwrap(), OscArg::Int(2));
}

#[test]
fn alignment_and_padding_are_enforced() {
    let mut bytes = Vec::new();
    encode_message(&mut bytes, "/abc", &[OscArg::String("de")]);
    // "/abc" needs 4 NULs of padding to reach 8 bytes: exactly one full pad word.
    assert_eq!(&bytes[..8], b"/abc\0\0\0\0");
    assert_eq!(
        parse_packet(&bytes[..bytes.len() - 1]),
        Err(OscError::Misaligned { offset: 0, len: 15 })
    );
    let mut bad_pad = bytes.clone();
    bad_pad[6] = b'x';
    assert_eq!(
        parse_packet(&bad_pad),
        Err(OscError::BadPadding { offset: 0 })
    );
    // The string argument ("de\0\0" at byte 12) cut off entirely.
    assert_eq!(
        parse_packet(&bytes[..12]),
        Err(OscError::UnterminatedString { offset: 12 })
    );
}

#[test]
fn malformed_packets_are_errors_with_offsets() {
    assert_eq!(parse_packet(&[]), Err(OscError::Empty { offset: 0 }));
    assert_eq!(
        parse_packet(b"abc\0"),
        Err(OscError::BadAddress { offset: 0 })
    );
    assert_eq!(
        parse_packet(b"/abc"),
        Err(OscError::UnterminatedString { offset: 0 })
    );
    assert_eq!(
        parse_packet(b"/ab\0"),
        Err(OscError::MissingTypeTags { offset: 4 })
    );
    assert_eq!(
        parse_packet(b"/ab\0xyz\0"),
        Err(OscError::MissingTypeTags { offset: 4 })
    );
    assert_eq!(
        parse_packet(b"/ab\0,x\0\0"),
        Err(OscError::UnknownTypeTag {
            offset: 5,
            tag: 'x'
        })
    );
    assert_eq!(
        parse_packet(b"/ab\0,i\0\0"),
        Err(OscError::Truncated {
            offset: 8,
            needed: 4
        })
    );
    assert_eq!(
        parse_packet(b"/ab\0,\0\0\0\0\0\0\x01"),
        Err(OscError::TrailingBytes {
            offset: 8,
            extra: 4
        })
    );
    let mut blob = b"/ab\0,b\0\0".to_vec();
    blob.extend_from_slice(&(-4_i32).to_be_bytes());
    assert_eq!(
        parse_packet(&blob),
        Err(OscError::NegativeSize {
            offset: 8,
            size: -4
        })
    );
    let mut blob = b"/ab\0,b\0\0".to_vec();
    blob.extend_from_slice(&i32::MAX.to_be_bytes());
    assert!(matches!(
        parse_packet(&blob),
        Err(OscError::Truncated { offset: 12, .. })
    ));
    assert_eq!(
        parse_packet(b"/\xff\0\0,\0\0\0"),
        Err(OscError::NotUtf8 { offset: 0 })
    );
    // A bundle element claiming more bytes than remain.
    let mut bundle = Vec::new();
    begin_bundle(&mut bundle, 1);
    bundle.extend_from_slice(&64_i32.to_be_bytes());
    bundle.extend_from_slice(b"/ab\0,\0\0\0");
    assert_eq!(
        parse_packet(&bundle),
        Err(OscError::Truncated {
            offset: 20,
            needed: 64
        })
    );
    // An element with a size that is not a multiple of 4.
    let mut bundle = Vec::new();
    begin_bundle(&mut bundle, 1);
    bundle.extend_from_slice(&6_i32.to_be_bytes());
    bundle.extend_from_slice(b"/ab\0,\0\0\0");
    assert_eq!(
        parse_packet(&bundle),
        Err(OscError::Misaligned { offset: 20, len: 6 })
    );
}

#[test]
fn deep_nesting_is_bounded() {
    let mut packet = Vec::new();
    encode_message(&mut packet, "/x", &[]);
    for _ in 0..=MAX_BUNDLE_DEPTH {
        let mut outer = Vec::new();
        begin_bundle(&mut outer, 1);
        append_element(&mut outer, &packet);
        packet = outer;
    }
    assert!(matches!(
        parse_packet(&packet),
        Err(OscError::TooDeep { .. })
    ));
}

#[test]
fn random_bytes_never_panic() {
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let mut valid = Vec::new();
    begin_bundle(&mut valid, 1);
    encode_bundle_message(
        &mut valid,
        "/VMC/Ext/Bone/Pos",
        &[
            OscArg::String("Hips"),
            OscArg::Float(1.0),
            OscArg::Blob(&[1, 2]),
        ],
    );
    let mut ok = 0;
    for round in 0..30_000 {
        let bytes: Vec<u8> = if round % 2 == 0 {
            (0..(next() % 96) as usize).map(|_| next() as u8).collect()
        } else {
            let mut m = valid.clone();
            let at = (next() as usize) % m.len();
            m[at] = next() as u8;
            m
        };
        if let Ok(packet) = parse_packet(&bytes) {
            ok += 1;
            // A checked packet iterates without errors.
            if let OscPacket::Bundle(b) = packet {
                assert!(b.elements().all(|e| e.is_ok()));
            }
        }
    }
    assert!(ok > 0, "some mutations keep the packet valid");
}
