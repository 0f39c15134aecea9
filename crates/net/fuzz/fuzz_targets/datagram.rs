//! Fuzzes the kdcap-net datagram decoder: any bytes either fail with an error, or decode into a
//! sample, state or objects datagram that encodes back to exactly the same bytes.
#![no_main]

use kdcap_net::datagram::{Datagram, decode_datagram};

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(datagram) = decode_datagram(data) {
        let mut bytes = Vec::new();
        match datagram {
            Datagram::Sample(s) => s.encode_into(&mut bytes),
            Datagram::State(s) => s.encode_into(&mut bytes),
            Datagram::Objects(o) => o.encode_into(&mut bytes),
        }
        .expect("a decoded datagram encodes");
        assert_eq!(bytes, data);
    }
});
