//! BVH parse throughput on the CMU clip `131_02` (1247 frames × 96 channels), against the
//! `bvh_anim` crate parsing the same bytes in the same run; and forward kinematics of one
//! 31-joint pose.
//!
//! `cargo bench -p kdcap-mocap --bench bvh`. Targets: parse ≥ 3× `bvh_anim`, FK ≤ 1 µs.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use kdcap_mocap::bvh::parse_bvh_bytes;
use kdcap_mocap::{Pose, WorldPose};
use kdcap_testkit::testdata::shared_data;

fn parse(c: &mut Criterion) {
    let Some(path) = shared_data("mocap/cmu/131_02.bvh") else {
        return;
    };
    let bytes = std::fs::read(path).expect("the benchmark clip is readable");
    let mut group = c.benchmark_group("parse_131_02");
    group.throughput(Throughput::Bytes(bytes.len() as u64));
    group.bench_function("kdcap_mocap", |b| {
        b.iter(|| parse_bvh_bytes(black_box(&bytes)).expect("parses"));
    });
    group.bench_function("bvh_anim", |b| {
        b.iter(|| bvh_anim::from_bytes(black_box(&bytes)).expect("parses"));
    });
    group.finish();
}

fn forward_kinematics(c: &mut Criterion) {
    let Some(path) = shared_data("mocap/cmu/131_02.bvh") else {
        return;
    };
    let clip = kdcap_mocap::read_bvh_file(path).expect("parses");
    let skeleton = clip.skeleton();
    assert_eq!(skeleton.joint_count(), 31);
    let pose: Pose = clip.pose(600);
    let mut world = WorldPose::default();
    c.bench_function("fk_31_joints", |b| {
        b.iter(|| black_box(&pose).forward_kinematics_into(skeleton, &mut world));
    });
    let mut scratch = Pose::rest(skeleton);
    c.bench_function("clip_pose_31_joints", |b| {
        b.iter(|| clip.pose_into(black_box(600), &mut scratch));
    });
}

criterion_group!(benches, parse, forward_kinematics);
criterion_main!(benches);
