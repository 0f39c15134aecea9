//! Per-sample costs of the live path on a 31-joint skeleton (CMU `131_02`): decoding and
//! encoding a kdcap UDP packet, parsing a VMC frame (one OSC bundle of 33 messages), and
//! conditioning one sample with and without the One Euro filter.
//!
//! `cargo bench -p kdcap-mocap --bench live`. No targets are set; at 120 Hz a sample has
//! 8.3 ms, and each of these should be a few microseconds at most.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use kdcap_mocap::osc::{OscArg, OscPacket, begin_bundle, encode_bundle_message, parse_packet};
use kdcap_mocap::udp::packet::{self, Packet};
use kdcap_mocap::vmc::BoneMap;
use kdcap_mocap::{Conditioner, ConditioningConfig, Sample, read_bvh_file};
use kdcap_testkit::testdata::shared_data;

fn live(c: &mut Criterion) {
    let Some(path) = shared_data("mocap/cmu/131_02.bvh") else {
        return;
    };
    let clip = read_bvh_file(path).expect("parses");
    let skeleton = clip.skeleton();
    let pose = clip.pose(600);

    let packet = Packet {
        sequence: 1,
        capture_time_s: 2.0,
        skeleton_id: packet::skeleton_id(skeleton),
        root_translation: pose.translations[0],
        rotations: pose.rotations.clone(),
    };
    let mut bytes = Vec::new();
    c.bench_function("udp_encode_31_joints", |b| {
        b.iter(|| black_box(&packet).encode_into(&mut bytes).expect("encodes"));
    });
    let mut decoded = Packet::default();
    c.bench_function("udp_decode_31_joints", |b| {
        b.iter(|| decoded.decode_into(black_box(&bytes)).expect("decodes"));
    });

    let map = BoneMap::for_skeleton(skeleton);
    let mut frame = Vec::new();
    begin_bundle(&mut frame, 1);
    for (j, q) in pose.rotations.iter().enumerate() {
        let name = map
            .bone_for_joint(j)
            .expect("every CMU joint has a bone name");
        let args = [
            OscArg::String(name),
            OscArg::Float(0.0),
            OscArg::Float(0.1),
            OscArg::Float(0.0),
            OscArg::Float(q.x),
            OscArg::Float(q.y),
            OscArg::Float(q.z),
            OscArg::Float(q.w),
        ];
        encode_bundle_message(&mut frame, "/VMC/Ext/Bone/Pos", &args);
    }
    encode_bundle_message(&mut frame, "/VMC/Ext/OK", &[OscArg::Int(1)]);
    c.bench_function("vmc_parse_frame_31_bones", |b| {
        b.iter(|| {
            let OscPacket::Bundle(bundle) = parse_packet(black_box(&frame)).expect("parses") else {
                unreachable!("a bundle was written");
            };
            bundle.elements().count()
        });
    });

    for (name, config) in [
        (
            "condition_31_joints_filtered",
            ConditioningConfig::default(),
        ),
        (
            "condition_31_joints_unfiltered",
            ConditioningConfig {
                filter: None,
                ..ConditioningConfig::default()
            },
        ),
    ] {
        let mut conditioner = Conditioner::new(skeleton.joint_count(), config);
        let mut sample = Sample {
            sequence: 0,
            capture_time_s: 0.0,
            pose: pose.clone(),
        };
        c.bench_function(name, |b| {
            b.iter(|| {
                sample.sequence += 1;
                sample.capture_time_s += 1.0 / 120.0;
                let now = sample.capture_time_s;
                conditioner.offer(black_box(&sample), now).is_ok()
            });
        });
    }
}

criterion_group!(benches, live);
criterion_main!(benches);
