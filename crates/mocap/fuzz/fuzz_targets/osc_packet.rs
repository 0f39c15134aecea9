//! Fuzzes the OSC 1.0 decoder: any bytes either fail with an error, or give a packet whose
//! elements and arguments all iterate without error (it was validated), at any depth.
#![no_main]

use kdcap_mocap::osc::{OscPacket, parse_packet};

fn walk(packet: &OscPacket<'_>) {
    match packet {
        OscPacket::Message(message) => {
            assert!(message.address().starts_with('/'));
            assert!(message.args().all(|arg| arg.is_ok()));
        }
        OscPacket::Bundle(bundle) => {
            for element in bundle.elements() {
                walk(&element.expect("a validated bundle iterates"));
            }
        }
    }
}

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(packet) = parse_packet(data) {
        walk(&packet);
    }
});
