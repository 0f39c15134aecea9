//! The cost of drawing characters skinned against drawing their capsules, same run: two
//! stand-in characters at their reference pose on the ground, as 17 capsules each or as the
//! `kdcap-mannequin` mesh skinned on the GPU.
//!
//! - `skinned_frame/encode_submit/{capsules,skinned}`: CPU time to batch, upload, record and
//!   submit the frame (the device is waited for outside the timed region).
//! - `skinned_frame/offscreen_640x360/{capsules,skinned}`: a whole `render_to_image` (render +
//!   read-back) on the adapter in use, no MSAA.
//!
//! Run: `cargo bench -p kdcap-benches --bench skinned_frame`.

use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{Mat4, Vec2, Vec3};
use kdcap_mannequin::{Mannequin, segments_of};
use kdcap_physics::{BuildOptions, CharacterSpec};
use kdcap_render::{
    AdapterPreference, Camera, Color, DrawList, Grid, Material, OFFSCREEN_FORMAT, OffscreenOptions,
    OffscreenRenderer, Shape, SkinnedMesh, SkinnedVertex,
};

const WIDTH: u32 = 640;
const HEIGHT: u32 = 360;
const SPACING_M: f32 = 0.8;

fn standin() -> CharacterSpec {
    let skeleton = kdcap_performer::humanoid_skeleton(1.75);
    CharacterSpec::from_skeleton(&skeleton, 1.0, &BuildOptions::default())
        .expect("the stand-in builds")
}

fn mannequin(spec: &CharacterSpec) -> (SkinnedMesh, Vec<Mat4>) {
    let m = Mannequin::build(&segments_of(spec)).expect("the stand-in's mannequin builds");
    let vertices = (0..m.positions.len())
        .map(|i| SkinnedVertex {
            position: m.positions[i],
            normal: m.normals[i],
            uv: [0.0; 2],
            joints: m.joints[i],
            weights: m.weights[i],
        })
        .collect();
    let mesh = SkinnedMesh::new(vertices, m.indices, m.inverse_bind.len()).expect("a valid mesh");
    (mesh, m.inverse_bind)
}

fn ground(list: &mut DrawList) {
    list.push_primitive(
        Shape::Plane {
            half_size_m: Vec2::splat(6.0),
        },
        Mat4::IDENTITY,
        Material::from_color(Color::from_srgb8(150, 150, 145)),
    );
    list.grid = Some(Grid::default());
}

fn capsule_frame(spec: &CharacterSpec) -> DrawList {
    let mut list = DrawList::default();
    ground(&mut list);
    let layout = &spec.reference_layout;
    for k in 0..2 {
        let shift = Vec3::X * SPACING_M * (k as f32 - 0.5);
        for (i, s) in spec.segments.iter().enumerate() {
            let at = |p: Vec3| layout.origins_m[i] + layout.rotations[i] * p + shift;
            let [a, b] = s.bone_in_body_m.map(at);
            list.push_capsule_between(a, b, s.radius_m, Material::default());
        }
    }
    list
}

fn skinned_frame(spec: &CharacterSpec, offscreen: &mut OffscreenRenderer) -> DrawList {
    let (mesh, inverse_bind) = mannequin(spec);
    let id = offscreen.renderer_mut().upload_skinned_mesh(&mesh);
    let layout = &spec.reference_layout;
    let mut list = DrawList::default();
    ground(&mut list);
    for k in 0..2 {
        let shift = Mat4::from_translation(Vec3::X * SPACING_M * (k as f32 - 0.5));
        let joints = inverse_bind.iter().enumerate().map(|(i, ib)| {
            shift * Mat4::from_rotation_translation(layout.rotations[i], layout.origins_m[i]) * *ib
        });
        list.push_skinned(id, joints, Material::default());
    }
    list
}

fn camera() -> Camera {
    Camera::look_at(Vec3::new(1.5, 1.4, 3.5), Vec3::new(0.0, 0.9, 0.0))
}

fn bench(c: &mut Criterion) {
    let Ok(mut offscreen) = OffscreenRenderer::new(OffscreenOptions {
        sample_count: 1,
        adapter: AdapterPreference::HighPerformance,
        ..OffscreenOptions::default()
    }) else {
        eprintln!("skipped: no graphics adapter");
        return;
    };
    eprintln!(
        "adapter: {} ({:?})",
        offscreen.adapter_info().name,
        offscreen.adapter_info().device_type
    );
    let spec = standin();
    let frames = [
        ("capsules", capsule_frame(&spec)),
        ("skinned", skinned_frame(&spec, &mut offscreen)),
    ];
    let device = offscreen.device().clone();
    let queue = offscreen.queue().clone();
    let target = device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some("bench target"),
            size: wgpu::Extent3d {
                width: WIDTH,
                height: HEIGHT,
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
    let mut group = c.benchmark_group("skinned_frame/encode_submit");
    for (name, list) in &frames {
        group.bench_function(*name, |b| {
            b.iter_custom(|iterations| {
                let mut busy = Duration::ZERO;
                for _ in 0..iterations {
                    let start = Instant::now();
                    let mut encoder =
                        device.create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
                    offscreen
                        .renderer_mut()
                        .render(&mut encoder, &target, [WIDTH, HEIGHT], list, &camera())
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
    let mut group = c.benchmark_group("skinned_frame/offscreen_640x360");
    group.sample_size(10);
    for (name, list) in &frames {
        group.bench_function(*name, |b| {
            b.iter(|| {
                offscreen
                    .render_to_image(list, &camera(), WIDTH, HEIGHT)
                    .expect("render")
            });
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
