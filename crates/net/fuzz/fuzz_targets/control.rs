//! Fuzzes the control-frame body decoder: any bytes either fail with an error, or decode into a
//! message whose frame is the same bytes behind a length prefix.
#![no_main]

use kdcap_net::control::decode_control;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(message) = decode_control(data) {
        let frame = message.encode().expect("a decoded message encodes");
        assert_eq!(&frame[4..], data);
        assert_eq!(frame[..4], (data.len() as u32).to_le_bytes());
    }
});
