//! The whole pipeline, as `kdcap bench` measures it (the fixtures are kdcap-bench's):
//! `controller_step` and `physics_step` for one character standing at rest targets,
//! `full_step` and `mocap_frame` (one 120 Hz frame: 4 substeps at 1/480 s) of the default
//! scene, and `scaling` of the whole step with 1, 2, 4, 8 and 16 performance-driven characters.
//! Criterion prints the medians; nothing asserts timings.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use kdcap_bench::{SceneFixture, StandingCharacter};
use kdcap_scene::Scene;

fn default_scene() -> Scene {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    Scene::load(&root.join("scenes/default.ron")).expect("scenes/default.ron loads")
}

fn pipeline(c: &mut Criterion) {
    let mut s = StandingCharacter::new(0.0).expect("the standing character builds");
    c.bench_function("controller_step", |b| {
        b.iter(|| {
            black_box(s.controller_step());
            s.clear_forces();
        });
    });
    let mut s = StandingCharacter::new(0.0).expect("the standing character builds");
    c.bench_function("physics_step", |b| {
        b.iter_custom(|iters| {
            let mut total = std::time::Duration::ZERO;
            for _ in 0..iters {
                s.controller_step();
                let t0 = std::time::Instant::now();
                s.physics_step();
                total += t0.elapsed();
            }
            total
        });
    });
    let scene = default_scene();
    let mut f = SceneFixture::new(&scene, 1).expect("the default scene builds");
    c.bench_function("full_step", |b| b.iter(|| f.step()));
    c.bench_function("mocap_frame", |b| b.iter(|| f.frame()));
    drop(f);

    let mut group = c.benchmark_group("scaling");
    group.sample_size(20);
    for n in [1, 2, 4, 8, 16] {
        let mut f = SceneFixture::new(&scene, n).expect("the scene builds");
        group.bench_function(format!("{n}_characters"), |b| b.iter(|| f.step()));
    }
    group.finish();
}

criterion_group!(benches, pipeline);
criterion_main!(benches);
