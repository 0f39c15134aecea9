//! Renderer benchmarks (criterion).
//!
//! - `encode_submit/*`: CPU time to turn a draw list into submitted command buffers (batching,
//!   uploads, pass recording, submit), GPU work excluded: each iteration waits for the device
//!   outside the timed region. Target: ≤ 0.5 ms median for 2 characters + 100 objects +
//!   overlays. `empty` is the baseline.
//! - `offscreen_frame/1280x720`: a whole `render_to_image` on the adapter in use, read-back
//!   included (informational: on lavapipe it measures a CPU rasteriser, not a GPU).
//!
//! Run: `cargo bench -p kdcap-render --bench render`.

use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{Mat4, Quat, Vec3};
use kdcap_render::{
    AdapterPreference, Color, DepthMode, DrawList, OFFSCREEN_FORMAT, OffscreenOptions,
    OffscreenRenderer,
};

#[path = "../tests/support/scenes.rs"]
#[expect(dead_code, reason = "the benches use a subset of the test scenes")]
mod scenes;

/// 2 characters (17 primitives each, one with a ghost) + 100 objects + ground, grid and the
/// usual overlays.
fn busy_scene() -> DrawList {
    let mut list = DrawList::default();
    scenes::ground(&mut list);
    for (i, x) in [-0.6_f32, 0.6].into_iter().enumerate() {
        let at = Mat4::from_translation(Vec3::new(x, 0.0, 0.0));
        scenes::character(&mut list, at, scenes::skin());
        if i == 0 {
            let lean = at * Mat4::from_quat(Quat::from_rotation_x(0.2));
            scenes::character(&mut list, lean, scenes::ghost());
        }
        let mut polygon = scenes::support_polygon();
        for p in &mut polygon.points {
            p.x += x;
        }
        list.push_polygon(polygon);
        let com = scenes::COM + Vec3::X * x;
        list.push_marker(com, scenes::COM_COLOR, 14.0, DepthMode::OnTop);
        list.push_line(
            com,
            com * Vec3::new(1.0, 0.0, 1.0),
            scenes::COM_COLOR,
            1.5,
            DepthMode::OnTop,
        );
        for hand in [-0.29, 0.29] {
            let p = Vec3::new(x + hand, 0.8, 0.08);
            list.push_arrow(
                p,
                p + Vec3::new(0.0, 0.2, 0.4),
                Color::linear(0.9, 0.1, 0.6),
                3.0,
                DepthMode::Tested,
            );
        }
        for foot in [-0.11, 0.11] {
            let contact = Vec3::new(x + foot, 0.0, 0.05);
            list.push_marker(contact, Color::BLACK, 7.0, DepthMode::Tested);
            list.push_arrow(
                contact,
                contact + Vec3::Y * 0.3,
                Color::linear(0.1, 0.3, 1.0),
                2.0,
                DepthMode::Tested,
            );
        }
    }
    scenes::objects(&mut list, 100);
    list
}

fn encode_submit(c: &mut Criterion) {
    let Ok(mut offscreen) = OffscreenRenderer::new(OffscreenOptions {
        sample_count: 4,
        adapter: AdapterPreference::HighPerformance,
        ..OffscreenOptions::default()
    }) else {
        eprintln!("skipped: no graphics adapter");
        return;
    };
    let (width, height) = (1280, 720);
    let device = offscreen.device().clone();
    let queue = offscreen.queue().clone();
    let target = device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some("bench target"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: OFFSCREEN_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        })
        .create_view(&wgpu::TextureViewDescriptor::default());
    let camera = scenes::character_camera();
    let mut group = c.benchmark_group("encode_submit");
    for (name, list) in [
        ("empty", DrawList::default()),
        ("2_characters_100_objects_overlays", busy_scene()),
    ] {
        group.bench_function(name, |b| {
            b.iter_custom(|iterations| {
                let mut busy = Duration::ZERO;
                for _ in 0..iterations {
                    let start = Instant::now();
                    let mut encoder =
                        device.create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
                    offscreen
                        .renderer_mut()
                        .render(&mut encoder, &target, [width, height], &list, &camera)
                        .expect("render");
                    queue.submit([encoder.finish()]);
                    busy += start.elapsed();
                    device
                        .poll(wgpu::PollType::wait_indefinitely())
                        .expect("poll");
                }
                busy
            });
        });
    }
    group.finish();
}

fn offscreen_frame(c: &mut Criterion) {
    let Ok(mut offscreen) = OffscreenRenderer::new(OffscreenOptions {
        sample_count: 4,
        adapter: AdapterPreference::HighPerformance,
        ..OffscreenOptions::default()
    }) else {
        eprintln!("skipped: no graphics adapter");
        return;
    };
    eprintln!(
        "adapter: {} ({:?}), MSAA {}",
        offscreen.adapter_info().name,
        offscreen.adapter_info().device_type,
        offscreen.renderer().sample_count()
    );
    let list = busy_scene();
    let camera = scenes::character_camera();
    let mut group = c.benchmark_group("offscreen_frame");
    group.sample_size(10);
    group.bench_function("1280x720", |b| {
        b.iter(|| {
            offscreen
                .render_to_image(&list, &camera, 1280, 720)
                .expect("render")
        });
    });
    group.finish();
}

criterion_group!(benches, encode_submit, offscreen_frame);
criterion_main!(benches);
