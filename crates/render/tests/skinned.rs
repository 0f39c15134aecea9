//! Skinned meshes on the GPU: joint matrices move the vertices bound to them, a draw with the
//! wrong joint count or an unknown mesh is an error, and a skinned glTF made here loads with
//! its joints and renders like the mesh it was written from.

use glam::{Mat4, Vec3};
use image::RgbaImage;
use kdcap_render::{Camera, Color, DrawList, Material, RenderError, SkinnedModel};

use crate::support::skinned_gltf::{JointSpec, write_skinned_gltf};
use crate::support::{offscreen, scenes};

fn red() -> Material {
    Material::from_color(Color::linear(0.9, 0.02, 0.02))
}

fn camera() -> Camera {
    Camera::look_at(Vec3::new(0.0, 0.5, 3.0), Vec3::new(0.0, 0.5, 0.0))
}

/// Red pixels in the image's columns `x0..x1` (fractions of the width).
fn red_pixels(image: &RgbaImage, x0: f32, x1: f32) -> usize {
    let w = image.width() as f32;
    image
        .enumerate_pixels()
        .filter(|(x, _, p)| {
            let fx = *x as f32 / w;
            fx >= x0 && fx < x1 && p[0] > 100 && u32::from(p[1]) * 2 < u32::from(p[0])
        })
        .count()
}

#[test]
fn joint_matrices_bend_the_vertices_bound_to_them() {
    let Some(mut offscreen) = offscreen(1) else {
        return;
    };
    let bar = offscreen
        .renderer_mut()
        .upload_skinned_mesh(&scenes::skinned_bar());
    let mut images = Vec::new();
    for angle in [0.0, -std::f32::consts::FRAC_PI_2] {
        let mut list = DrawList::default();
        list.push_skinned(bar, scenes::bar_pose(angle), red());
        images.push(
            offscreen
                .render_to_image(&list, &camera(), 160, 160)
                .unwrap(),
        );
        assert_eq!(offscreen.renderer().last_frame_stats().skinned_draws, 1);
    }
    // Straight: the bar stands in the middle columns, nothing right of it. Bent to +X: the
    // upper half lies to the right.
    let (straight, bent) = (&images[0], &images[1]);
    assert!(red_pixels(straight, 0.45, 0.55) > 400, "the bar is drawn");
    assert_eq!(red_pixels(straight, 0.6, 1.0), 0);
    assert!(
        red_pixels(bent, 0.6, 1.0) > 80,
        "{} red pixels right of the pivot",
        red_pixels(bent, 0.6, 1.0)
    );
    // The lower half stays where joint 0 holds it.
    let at = camera()
        .world_to_pixel(Vec3::new(0.0, 0.2, 0.08), 160, 160)
        .unwrap();
    assert_eq!(
        straight.get_pixel(at.x as u32, at.y as u32),
        bent.get_pixel(at.x as u32, at.y as u32)
    );
}

#[test]
fn a_draw_with_the_wrong_joints_or_mesh_is_refused() {
    let Some(mut offscreen) = offscreen(1) else {
        return;
    };
    let bar = offscreen
        .renderer_mut()
        .upload_skinned_mesh(&scenes::skinned_bar());
    let mut list = DrawList::default();
    list.push_skinned(bar, [Mat4::IDENTITY], red());
    let err = offscreen
        .render_to_image(&list, &camera(), 32, 32)
        .unwrap_err();
    assert!(
        matches!(
            err,
            RenderError::JointCount {
                expected: 2,
                given: 1,
                ..
            }
        ),
        "{err}"
    );
    offscreen.renderer_mut().remove_skinned_mesh(bar);
    let mut list = DrawList::default();
    list.push_skinned(bar, scenes::bar_pose(0.0), red());
    let err = offscreen
        .render_to_image(&list, &camera(), 32, 32)
        .unwrap_err();
    assert!(
        matches!(err, RenderError::UnknownSkinnedMesh { .. }),
        "{err}"
    );
    // Non-finite joints are skipped, not drawn and not an error.
    let mut list = DrawList::default();
    let bar = offscreen
        .renderer_mut()
        .upload_skinned_mesh(&scenes::skinned_bar());
    list.push_skinned(
        bar,
        [Mat4::IDENTITY, Mat4::from_translation(Vec3::NAN)],
        red(),
    );
    let image = offscreen.render_to_image(&list, &camera(), 64, 64).unwrap();
    assert_eq!(red_pixels(&image, 0.0, 1.0), 0);
}

#[test]
fn a_skinned_gltf_loads_its_joints_and_renders_like_its_source_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bar.gltf");
    let source = scenes::skinned_bar().with_base_color([0.9, 0.02, 0.02, 1.0], None);
    let joints = [
        JointSpec {
            name: "mixamorig:Hips",
            parent: None,
            translation: Vec3::ZERO,
        },
        JointSpec {
            name: "mixamorig:Spine",
            parent: Some(0),
            translation: Vec3::Y * 0.5,
        },
    ];
    write_skinned_gltf(&path, &source, &joints).unwrap();
    let model = SkinnedModel::load_gltf(&path).unwrap();
    assert_eq!(model.joints.len(), 2);
    assert_eq!(model.joints[0].name, "mixamorig:Hips");
    assert_eq!(model.joints[1].parent, Some(0));
    let pivot = model.joints[1].bind_from_joint.w_axis.truncate();
    assert!((pivot - Vec3::Y * 0.5).length() < 1e-6, "{pivot}");
    assert_eq!(model.mesh.vertices().len(), source.vertices().len());
    for (got, want) in model.mesh.vertices().iter().zip(source.vertices()) {
        assert_eq!((got.position, got.joints), (want.position, want.joints));
        assert!(got.normal.abs_diff_eq(want.normal, 1e-6));
        for (g, w) in got.weights.iter().zip(&want.weights) {
            assert!(
                (g - w).abs() < 1e-6,
                "{:?} vs {:?}",
                got.weights,
                want.weights
            );
        }
    }
    assert_eq!(model.mesh.indices(), source.indices());
    assert_eq!(model.mesh.base_color(), [0.9, 0.02, 0.02, 1.0]);

    let Some(mut offscreen) = offscreen(1) else {
        return;
    };
    let mut images = Vec::new();
    for mesh in [&source, &model.mesh] {
        let id = offscreen.renderer_mut().upload_skinned_mesh(mesh);
        let mut list = DrawList::default();
        list.push_skinned(id, scenes::bar_pose(-1.0), Material::default());
        images.push(offscreen.render_to_image(&list, &camera(), 96, 96).unwrap());
    }
    assert_eq!(images[0], images[1]);
    let right = red_pixels(&images[0], 0.55, 1.0);
    assert!(right > 20, "{right} red pixels right of the pivot");
}

#[test]
fn a_gltf_without_a_skin_says_so() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/stapler.gltf");
    let err = SkinnedModel::load_gltf(path).unwrap_err();
    assert!(err.to_string().contains("without a skinned mesh"), "{err}");
}
