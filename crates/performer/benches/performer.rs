//! The stand-in performer's costs: one pose (what a 120 Hz live source pays per sample) and
//! planning the default script.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use kdcap_mocap::Pose;
use kdcap_performer::Performance;

fn default_script() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/performances/default.ron");
    std::fs::read_to_string(path).expect("default.ron is shipped")
}

fn bench(c: &mut Criterion) {
    let text = default_script();
    let performance = Performance::from_ron(&text, 1.75).expect("default.ron performs");
    let mut pose = Pose::rest(performance.skeleton());
    let mut t = 0.0;
    c.bench_function("performer/pose_into default.ron", |b| {
        b.iter(|| {
            t = (t + 1.0 / 120.0) % performance.duration_s();
            performance.pose_into(black_box(t), &mut pose);
        });
    });
    c.bench_function("performer/plan default.ron", |b| {
        b.iter(|| Performance::from_ron(black_box(&text), 1.75).expect("plans"));
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
