//! Per-frame constants: camera, key light and its shadow projection, output encoding.

use glam::{Mat4, Vec3};

use crate::camera::Camera;
use crate::draw_list::{Color, Lighting};
use crate::gpu_data::FrameUniforms;

/// Side of the square key-light shadow map, texels.
pub(crate) const SHADOW_MAP_SIZE: u32 = 2048;

pub(crate) fn linear_to_srgb(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// The key light's orthographic clip-from-world matrix covering the lighting's shadow sphere.
fn light_clip_from_world(lighting: &Lighting) -> Mat4 {
    let towards_light = lighting.key_direction.try_normalize().unwrap_or(Vec3::Y);
    let radius = lighting.shadow_radius_m.max(0.01);
    let eye = lighting.shadow_center + towards_light * radius * 2.0;
    let up = if towards_light.cross(Vec3::Y).length_squared() > 1e-6 {
        Vec3::Y
    } else {
        Vec3::Z
    };
    let view = glam::camera::rh::view::look_to_mat4(eye, -towards_light, up);
    glam::camera::rh::proj::directx::orthographic(
        -radius,
        radius,
        -radius,
        radius,
        0.0,
        radius * 4.0,
    ) * view
}

pub(crate) fn frame_uniforms(
    lighting: &Lighting,
    camera: &Camera,
    [width, height]: [u32; 2],
    encode_srgb: bool,
) -> FrameUniforms {
    let rgb = |c: Color| [c.r, c.g, c.b, 0.0];
    let w = width as f32;
    let h = height as f32;
    FrameUniforms {
        view_proj: camera.clip_from_world(width, height).to_cols_array_2d(),
        light_view_proj: light_clip_from_world(lighting).to_cols_array_2d(),
        camera_pos: camera.eye.extend(0.0).to_array(),
        light_dir: lighting
            .key_direction
            .try_normalize()
            .unwrap_or(Vec3::Y)
            .extend(0.0)
            .to_array(),
        light_color: rgb(lighting.key_color),
        sky_color: rgb(lighting.sky_color),
        ground_color: rgb(lighting.ground_color),
        viewport: [w, h, 1.0 / w, 1.0 / h],
        options: [
            if encode_srgb { 1.0 } else { 0.0 },
            1.0 / SHADOW_MAP_SIZE as f32,
            if lighting.shadows { 1.0 } else { 0.0 },
            // Normal offset: 1.5 shadow texels in world units, so it scales with the coverage.
            1.5 * 2.0 * lighting.shadow_radius_m.max(0.01) / SHADOW_MAP_SIZE as f32,
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shadow_sphere_fits_inside_the_light_frustum() {
        let lighting = Lighting::default();
        let clip = light_clip_from_world(&lighting);
        let r = lighting.shadow_radius_m;
        for offset in [
            Vec3::X,
            Vec3::NEG_X,
            Vec3::Y,
            Vec3::NEG_Y,
            Vec3::Z,
            Vec3::NEG_Z,
        ] {
            let p = clip.project_point3(lighting.shadow_center + offset * r * 0.99);
            assert!(
                p.x.abs() <= 1.0 && p.y.abs() <= 1.0 && (0.0..=1.0).contains(&p.z),
                "{p}"
            );
        }
        // Straight-down light must not degenerate.
        let overhead = Lighting {
            key_direction: Vec3::Y,
            ..lighting
        };
        assert!(light_clip_from_world(&overhead).is_finite());
    }

    #[test]
    fn srgb_encoding_matches_the_standard_curve() {
        assert_eq!(linear_to_srgb(0.0), 0.0);
        assert!((linear_to_srgb(1.0) - 1.0).abs() < 1e-6);
        assert!((linear_to_srgb(0.214) - 0.5).abs() < 2e-3);
    }
}
