//! Fuzzes the kdcap UDP packet decoder: any bytes either fail with an error, or decode into a
//! packet that encodes back to exactly the same bytes.
#![no_main]

use kdcap_mocap::udp::packet::decode;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(packet) = decode(data) {
        let bytes = packet.encode().expect("a decoded packet encodes");
        assert_eq!(bytes, data);
    }
});
