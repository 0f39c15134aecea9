//! `kdcap run SCENE --headless --seconds S --screenshot OUT.png`: the final frame of a
//! deterministic run, rendered offscreen. The character must be on screen where the camera
//! puts it: the test re-runs the same scene in-process (same inputs, same state) and checks
//! the pixels at the projected pelvis and chest are the character's, and the sky is sky.

use std::path::{Path, PathBuf};
use std::process::Command;

use kdcap::sim::{Snapshot, fill_world_view};
use kdcap::ui::screenshot::{ShotCamera, camera_for};
use kdcap_scene::{CommandList, Run, RunOptions, Scene, prepare_headless};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Whether an sRGB pixel has the first character's orange (r well above g and b).
fn is_character(p: image::Rgba<u8>) -> bool {
    let [r, g, b, _] = p.0.map(i32::from);
    r > g + 20 && r > b + 50
}

#[test]
fn the_default_scene_after_two_seconds_shows_the_character_standing_on_the_grid() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("shot.png");
    let (width, height) = (320_u32, 240_u32);
    let out = Command::new(env!("CARGO_BIN_EXE_kdcap"))
        .args(["run", "scenes/default.ron", "--headless", "--seconds", "2"])
        .args(["--size", &format!("{width}x{height}"), "--screenshot"])
        .arg(&png)
        .current_dir(workspace())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() && stderr.contains("adapter") && std::env::var_os("CI").is_none() {
        println!("skipped: no graphics adapter ({stderr}); install mesa-vulkan-drivers");
        return;
    }
    assert!(out.status.success(), "kdcap run failed: {stderr}");
    let image = image::open(&png).unwrap().to_rgba8();
    assert_eq!(image.dimensions(), (width, height));

    let distinct: std::collections::BTreeSet<[u8; 4]> = image.pixels().map(|p| p.0).collect();
    assert!(distinct.len() > 50, "only {} colours", distinct.len());

    // The same run in-process gives the same final state, so the same camera.
    let scene = Scene::load(&workspace().join("scenes/default.ron")).unwrap();
    let options = RunOptions {
        seconds: Some(2.0),
        ..RunOptions::default()
    };
    let (mut world, seconds) = prepare_headless(&scene, &options, &CommandList::default()).unwrap();
    let report = Run::for_seconds(seconds).on(&mut world);
    assert!(!report.characters[0].fell);
    let mut snap = Snapshot::default();
    fill_world_view(&world, &mut snap);
    let camera = camera_for(&snap, ShotCamera::Orbit);
    let bodies = &snap.characters[0].bodies;
    for name in ["pelvis", "chest"] {
        let body = bodies.iter().find(|b| b.name == name).unwrap();
        let at = camera.world_to_pixel(body.position, width, height).unwrap();
        assert!(
            (0.0..width as f32).contains(&at.x) && (0.0..height as f32).contains(&at.y),
            "{name} projects off screen at {at}"
        );
        // Overlays (ghost bones, force arrows) run through the body's centre, so look at the
        // 9 × 9 pixels around it: most of them must be the body itself.
        let (cx, cy) = (at.x as i64, at.y as i64);
        let around: Vec<_> = (-4..=4_i64)
            .flat_map(|dy| (-4..=4_i64).map(move |dx| (cx + dx, cy + dy)))
            .filter_map(|(x, y)| {
                Some(*image.get_pixel_checked(x.try_into().ok()?, y.try_into().ok()?)?)
            })
            .collect();
        let body_pixels = around.iter().filter(|p| is_character(**p)).count();
        assert!(
            body_pixels * 2 > around.len(),
            "{name} at {at}: {body_pixels} of {} pixels around it are the character's",
            around.len()
        );
    }
    // Standing on the grid: the feet are near the floor, below the pelvis on screen.
    let foot = bodies.iter().find(|b| b.name == "left_foot").unwrap();
    assert!(foot.position.y < 0.2, "left foot at {}", foot.position);
    // The top corners are sky, not character.
    for x in [2, width - 3] {
        let sky = *image.get_pixel(x, 2);
        assert!(!is_character(sky) && sky.0[2] > sky.0[0], "sky is {sky:?}");
    }
}
