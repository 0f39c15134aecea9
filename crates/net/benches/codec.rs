//! Per-datagram costs of the wire format on a 31-joint pose and a 2 × 15-segment state:
//! encoding and decoding a kdcap-net sample against kdcap-mocap's UDP packet (the baseline:
//! the same pose, the layout it extends), and a state datagram.
//!
//! `cargo bench -p kdcap-net --bench codec`. At 120 Hz a sample has 8.3 ms; each of these
//! should be well under a microsecond or two.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{Quat, Vec3};
use kdcap_mocap::udp::packet::{Packet, decode};
use kdcap_net::datagram::{SampleDatagram, SegmentPose, StateDatagram, decode_datagram};

fn codec(c: &mut Criterion) {
    let rotations: Vec<Quat> = (0..31)
        .map(|j| Quat::from_rotation_y(0.01 * j as f32))
        .collect();
    let sample = SampleDatagram {
        client_id: 3,
        sequence: 1000,
        capture_time_s: 12.5,
        root_translation: Vec3::new(0.1, 0.9, 0.2),
        rotations: rotations.clone(),
    };
    let packet = Packet {
        sequence: 1000,
        capture_time_s: 12.5,
        skeleton_id: 7,
        root_translation: sample.root_translation,
        rotations,
    };
    let mut bytes = Vec::new();
    let mut group = c.benchmark_group("sample_31_joints");
    group.bench_function("baseline_mocap_udp_encode_decode", |b| {
        b.iter(|| {
            black_box(&packet).encode_into(&mut bytes).expect("encodes");
            decode(black_box(&bytes)).expect("decodes")
        });
    });
    group.bench_function("net_sample_encode_decode", |b| {
        b.iter(|| {
            black_box(&sample).encode_into(&mut bytes).expect("encodes");
            decode_datagram(black_box(&bytes)).expect("decodes")
        });
    });
    group.finish();
    let state = StateDatagram {
        character: 1,
        step: 4800,
        time_s: 10.0,
        state_hash: 0xfeed,
        segments: vec![
            SegmentPose {
                origin_m: Vec3::Y,
                rotation: Quat::IDENTITY
            };
            15
        ],
    };
    c.bench_function("state_15_segments_encode_decode", |b| {
        b.iter(|| {
            black_box(&state).encode_into(&mut bytes).expect("encodes");
            decode_datagram(black_box(&bytes)).expect("decodes")
        });
    });
}

criterion_group!(benches, codec);
criterion_main!(benches);
