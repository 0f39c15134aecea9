//! Pixel-level checks of what the renderer promises, independent of the goldens.

use glam::{Mat4, Vec2, Vec3};
use image::{Rgba, RgbaImage};
use kdcap_render::{Camera, Color, DepthMode, DrawList, Material, ModelId, RenderError, Shape};

use crate::support::{offscreen, scenes};

/// Pixel where `camera` sees `p` in `image`.
fn pixel_of(camera: &Camera, p: Vec3, image: &RgbaImage) -> Rgba<u8> {
    let at = camera
        .world_to_pixel(p, image.width(), image.height())
        .expect("in front of the camera");
    *image.get_pixel(at.x as u32, at.y as u32)
}

fn luminance(p: Rgba<u8>) -> f32 {
    0.2126 * f32::from(p[0]) + 0.7152 * f32::from(p[1]) + 0.0722 * f32::from(p[2])
}

#[test]
fn com_marker_on_top_shows_through_the_body_and_tested_one_does_not() {
    let Some(mut offscreen) = offscreen(1) else {
        return;
    };
    let camera = scenes::character_camera();
    let mut list = scenes::standing_character();
    list.push_marker(scenes::COM, scenes::COM_COLOR, 14.0, DepthMode::OnTop);
    let on_top = offscreen.render_to_image(&list, &camera, 160, 160).unwrap();
    let seen = pixel_of(&camera, scenes::COM, &on_top);
    assert!(
        seen[0] > 240 && seen[1] > 220 && seen[2] < 40,
        "on-top COM marker hidden: {seen:?}"
    );

    list.markers[0].depth = DepthMode::Tested;
    let tested = offscreen.render_to_image(&list, &camera, 160, 160).unwrap();
    let hidden = pixel_of(&camera, scenes::COM, &tested);
    assert!(
        hidden[2] > 40 && hidden[0] < 240,
        "depth-tested COM marker inside the body was drawn: {hidden:?}"
    );
}

#[test]
fn key_light_casts_a_shadow_on_the_ground() {
    let Some(mut offscreen) = offscreen(1) else {
        return;
    };
    let camera = scenes::character_camera();
    let mut list = scenes::standing_character();
    list.grid = None;
    // Where the light ray through the chest meets the ground.
    let to_light = list.lighting.key_direction.normalize();
    let chest = Vec3::new(0.0, 1.3, 0.0);
    let shadow_spot = chest - to_light * (chest.y / to_light.y);
    let lit = offscreen.render_to_image(&list, &camera, 200, 200).unwrap();
    let in_shadow = luminance(pixel_of(&camera, shadow_spot, &lit));
    let open_ground = luminance(pixel_of(&camera, Vec3::new(-1.0, 0.0, 1.0), &lit));
    assert!(
        in_shadow < 0.75 * open_ground,
        "shadow {in_shadow} vs open ground {open_ground}"
    );

    list.lighting.shadows = false;
    let unshadowed = offscreen.render_to_image(&list, &camera, 200, 200).unwrap();
    let without = luminance(pixel_of(&camera, shadow_spot, &unshadowed));
    assert!(
        without > 0.9 * open_ground,
        "with shadows off the spot is lit: {without} vs {open_ground}"
    );
}

#[test]
fn ghost_blends_with_what_is_behind_it() {
    let Some(mut offscreen) = offscreen(1) else {
        return;
    };
    let camera = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO);
    let mut list = DrawList {
        background: Color::BLACK,
        ..DrawList::default()
    };
    let red = Material::from_color(Color::linear(1.0, 0.0, 0.0)).with_roughness(1.0);
    let blue_ghost = Material::from_color(Color::linear(0.0, 0.0, 1.0))
        .with_roughness(1.0)
        .with_opacity(0.5);
    let slab = Shape::Box {
        half_extents_m: Vec3::new(1.0, 1.0, 0.05),
    };
    // The ghost is pushed first but is nearer: order in the list must not matter.
    list.push_primitive(
        slab,
        Mat4::from_translation(Vec3::new(0.0, 0.0, 1.0)),
        blue_ghost,
    );
    list.push_primitive(slab, Mat4::IDENTITY, red);
    let image = offscreen.render_to_image(&list, &camera, 64, 64).unwrap();
    let centre = image.get_pixel(32, 32);
    assert!(
        centre[0] > 60 && centre[2] > 60,
        "expected red and blue mixed: {centre:?}"
    );
    let stats = offscreen.renderer().last_frame_stats();
    assert_eq!((stats.mesh_draws, stats.mesh_instances), (2, 2));
    assert_eq!(stats.shadow_draws, 1, "ghosts cast no shadow");
}

#[test]
fn output_is_srgb_encoded() {
    let Some(mut offscreen) = offscreen(1) else {
        return;
    };
    // Linear 0.214 is sRGB 128: a linear write would read back as about 55.
    let list = DrawList {
        background: Color::linear(0.214, 0.214, 0.214),
        ..DrawList::default()
    };
    let image = offscreen
        .render_to_image(&list, &Camera::look_at(Vec3::Z, Vec3::ZERO), 16, 8)
        .unwrap();
    assert_eq!(image.dimensions(), (16, 8));
    for pixel in image.pixels() {
        assert!(pixel[0].abs_diff(128) <= 1 && pixel[3] == 255, "{pixel:?}");
    }
}

#[test]
fn one_instanced_draw_per_mesh_kind() {
    let Some(mut offscreen) = offscreen(1) else {
        return;
    };
    let mut list = DrawList::default();
    scenes::character(&mut list, Mat4::IDENTITY, scenes::skin());
    scenes::character(&mut list, Mat4::from_translation(Vec3::X), scenes::skin());
    scenes::objects(&mut list, 100);
    list.push_primitive(
        Shape::Plane {
            half_size_m: Vec2::ONE,
        },
        Mat4::IDENTITY,
        Material::default(),
    );
    offscreen
        .render_to_image(&list, &scenes::character_camera(), 32, 32)
        .unwrap();
    let stats = offscreen.renderer().last_frame_stats();
    // Capsule, box, sphere, plane.
    assert_eq!(stats.mesh_draws, 4);
    assert_eq!(stats.mesh_instances, list.primitives.len() as u32);
}

#[test]
fn aspect_follows_the_image_and_bad_sizes_are_errors() {
    let Some(mut offscreen) = offscreen(1) else {
        return;
    };
    let camera = Camera::look_at(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO);
    let mut list = DrawList {
        background: Color::BLACK,
        ..DrawList::default()
    };
    list.push_primitive(
        Shape::Sphere { radius_m: 1.0 },
        Mat4::IDENTITY,
        Material::from_color(Color::WHITE),
    );
    let wide = offscreen.render_to_image(&list, &camera, 200, 100).unwrap();
    let lit_columns = (0..200).filter(|&x| wide.get_pixel(x, 50)[0] > 10).count();
    let lit_rows = (0..100).filter(|&y| wide.get_pixel(100, y)[0] > 10).count();
    assert!(
        lit_columns.abs_diff(lit_rows) <= 2,
        "sphere not round: {lit_columns} × {lit_rows}"
    );

    let err = offscreen
        .render_to_image(&list, &camera, 0, 10)
        .unwrap_err();
    assert!(
        matches!(err, RenderError::InvalidSize { width: 0, .. }),
        "{err}"
    );
    list.push_primitive(
        Shape::Model(unknown_model()),
        Mat4::IDENTITY,
        Material::default(),
    );
    let err = offscreen.render_to_image(&list, &camera, 8, 8).unwrap_err();
    assert!(matches!(err, RenderError::UnknownModel { .. }), "{err}");
}

/// A model id from another renderer, unknown to a fresh one.
fn unknown_model() -> ModelId {
    let Some(mut other) = offscreen(1) else {
        unreachable!()
    };
    let model = kdcap_render::Model::load_gltf(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/stapler.gltf"
    ))
    .expect("the stapler loads");
    other.renderer_mut().upload_model(&model);
    other.renderer_mut().upload_model(&model)
}

#[test]
fn msaa_smooths_edges() {
    let Some(mut plain) = offscreen(1) else {
        return;
    };
    let Some(mut smooth) = offscreen(4) else {
        return;
    };
    if smooth.renderer().sample_count() == 1 {
        eprintln!("skipped: adapter has no 4× MSAA");
        return;
    }
    let camera = Camera::look_at(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO);
    let mut list = DrawList {
        background: Color::BLACK,
        ..DrawList::default()
    };
    list.push_primitive(
        Shape::Sphere { radius_m: 1.0 },
        Mat4::IDENTITY,
        Material::from_color(Color::WHITE),
    );
    let hard = plain.render_to_image(&list, &camera, 64, 64).unwrap();
    let soft = smooth.render_to_image(&list, &camera, 64, 64).unwrap();
    // Partly covered pixels just outside the single-sample silhouette pick up some sphere.
    let blended = hard
        .pixels()
        .zip(soft.pixels())
        .filter(|(h, s)| h[0] == 0 && s[0] > 0)
        .count();
    assert!(blended > 20, "only {blended} anti-aliased edge pixels");
}

#[test]
fn no_adapter_is_an_error_that_says_how_to_get_one() {
    // No adapter exists on an empty set of backends, whatever the machine has.
    let Err(err) = kdcap_render::OffscreenRenderer::new(kdcap_render::OffscreenOptions {
        backends: wgpu::Backends::empty(),
        ..kdcap_render::OffscreenOptions::default()
    }) else {
        panic!("an adapter without backends");
    };
    assert!(matches!(err, RenderError::NoAdapter { .. }), "{err}");
    assert!(
        err.to_string()
            .contains("apt-get install mesa-vulkan-drivers"),
        "{err}"
    );
}

/// Renders with a [`kdcap_render::Renderer`] of `format` on `offscreen`'s device, the way the
/// app does, and reads the texture back.
fn render_with_format(
    offscreen: &kdcap_render::OffscreenRenderer,
    format: wgpu::TextureFormat,
    list: &DrawList,
    camera: &Camera,
    [width, height]: [u32; 2],
) -> RgbaImage {
    let (device, queue) = (offscreen.device(), offscreen.queue());
    let mut renderer = kdcap_render::Renderer::new(device, queue, format, 1);
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: None,
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    let row = (width * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: u64::from(row * height),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
    renderer
        .render(&mut encoder, &view, [width, height], list, camera)
        .expect("render");
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(row),
                rows_per_image: None,
            },
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
    queue.submit([encoder.finish()]);
    buffer
        .slice(..)
        .map_async(wgpu::MapMode::Read, |result| result.expect("map"));
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .expect("poll");
    let mapped = buffer.slice(..).get_mapped_range().expect("mapped");
    let pixels = mapped
        .chunks_exact(row as usize)
        .flat_map(|r| r[..(width * 4) as usize].to_vec())
        .collect();
    RgbaImage::from_raw(width, height, pixels).expect("whole rows")
}

#[test]
fn non_srgb_targets_like_eframes_get_the_same_picture() {
    let Some(mut offscreen) = offscreen(1) else {
        return;
    };
    // Opaque only: blending in a non-sRGB target mixes encoded values, which differs by design.
    let mut list = scenes::standing_character();
    list.grid = None;
    let camera = scenes::character_camera();
    let reference = offscreen.render_to_image(&list, &camera, 96, 96).unwrap();
    let linear_target = render_with_format(
        &offscreen,
        wgpu::TextureFormat::Rgba8Unorm,
        &list,
        &camera,
        [96, 96],
    );
    let (mean, max, _) = crate::support::snapshot::difference(&reference, &linear_target);
    // Without the shader's encoding, mid-tones would be ~70 levels darker.
    assert!(mean < 1.0 && max <= 8, "mean {mean}, max {max}");
}
