//! The four canonical draw lists compared with committed goldens (256 px, no MSAA).

use kdcap_render::FirstPersonCamera;

use crate::support::{offscreen, scenes, snapshot::assert_matches_golden};

#[test]
fn standing_character_with_shadow() {
    let Some(mut offscreen) = offscreen(1) else {
        return;
    };
    let image = offscreen
        .render_to_image(
            &scenes::standing_character(),
            &scenes::character_camera(),
            256,
            256,
        )
        .unwrap();
    assert_matches_golden("standing_character", &image);
}

#[test]
fn overlays_ghost_support_polygon_com_and_forces() {
    let Some(mut offscreen) = offscreen(1) else {
        return;
    };
    let image = offscreen
        .render_to_image(&scenes::overlays(), &scenes::overlay_camera(), 256, 256)
        .unwrap();
    assert_matches_golden("overlays", &image);
}

#[test]
fn gltf_model() {
    let Some(mut offscreen) = offscreen(1) else {
        return;
    };
    let model = offscreen
        .renderer_mut()
        .load_gltf(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/stapler.gltf"
        ))
        .unwrap();
    let image = offscreen
        .render_to_image(
            &scenes::model_on_table(model),
            &scenes::model_camera(),
            256,
            192,
        )
        .unwrap();
    assert_matches_golden("gltf_stapler", &image);
}

#[test]
fn first_person_camera() {
    let Some(mut offscreen) = offscreen(1) else {
        return;
    };
    let camera = FirstPersonCamera::default().camera(scenes::head_transform());
    let image = offscreen
        .render_to_image(&scenes::first_person_world(), &camera, 256, 192)
        .unwrap();
    assert_matches_golden("first_person", &image);
}
