//! `kdcap mocap synth` and `kdcap mocap preview` run as the built binary on every shipped
//! script: the BVH reads back with the performance's forward kinematics (1e-6 m), the preview
//! PNG is written with one panel per frame; bad scripts and values exit with code 2 and say
//! where.

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use kdcap_mocap::read_bvh_file;
use kdcap_performer::Performance;

use common::kdcap;

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn path_str(path: &Path) -> &str {
    path.to_str().expect("UTF-8 path")
}

fn scripts() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/performances");
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("assets/performances is readable")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    out.sort();
    out
}

#[test]
fn every_script_synthesizes_to_bvh_with_the_same_fk_and_previews_to_png() {
    let dir = tempfile::tempdir().unwrap();
    let scripts = scripts();
    assert!(scripts.len() >= 7, "{scripts:?}");
    for script in scripts {
        let stem = script.file_stem().unwrap().to_string_lossy().into_owned();
        let bvh = dir.path().join(format!("{stem}.bvh"));
        let out = kdcap(&["mocap", "synth", path_str(&script), "--out", path_str(&bvh)]);
        assert_eq!(out.status.code(), Some(0), "{stem}: {}", stderr(&out));

        let clip = read_bvh_file(&bvh).unwrap();
        let performance = Performance::from_file(&script, 1.75).unwrap();
        let poses = performance.sample(120.0);
        assert_eq!(clip.frame_count(), poses.len(), "{stem}");
        assert!((clip.frame_time_s() - 1.0 / 120.0).abs() < 1.0e-12);
        let mut worst = 0.0_f32;
        for (f, pose) in poses.iter().enumerate() {
            let ours = pose.forward_kinematics(performance.skeleton());
            let read = clip.pose(f).forward_kinematics(clip.skeleton());
            for (a, b) in ours.positions.iter().zip(&read.positions) {
                worst = worst.max(a.distance(*b));
            }
        }
        assert!(
            worst < 1.0e-6,
            "{stem}: FK differs by {worst} m after synth → BVH → read"
        );

        let png = dir.path().join(format!("{stem}.png"));
        let out = kdcap(&[
            "mocap",
            "preview",
            path_str(&bvh),
            "--out",
            path_str(&png),
            "--frames",
            "5",
            "--view",
            "side",
        ]);
        assert_eq!(out.status.code(), Some(0), "{stem}: {}", stderr(&out));
        let image = image::open(&png).unwrap().to_rgba8();
        assert_eq!(image.dimensions(), (5 * 160, 240), "{stem}");
        let inked = image
            .pixels()
            .filter(|p| p.0[..3] != [255, 255, 255])
            .count();
        assert!(inked > 5 * 300, "{stem}: only {inked} drawn pixels");
    }
}

#[test]
fn synth_honours_rate_and_height() {
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("short.ron");
    std::fs::write(
        &script,
        "[(at: 0.0, action: Idle()), (at: 2.0, action: End)]",
    )
    .unwrap();
    let bvh = dir.path().join("short.bvh");
    let out = kdcap(&[
        "mocap",
        "synth",
        path_str(&script),
        "--out",
        path_str(&bvh),
        "--rate",
        "30",
        "--height",
        "2.0",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let clip = read_bvh_file(&bvh).unwrap();
    assert_eq!(clip.frame_count(), 61);
    assert!((clip.frame_rate_hz() - 30.0).abs() < 1.0e-9);
    let head = clip.skeleton().find("Head").unwrap();
    let world = clip.pose(0).forward_kinematics(clip.skeleton());
    let top = world.positions[head]
        + world.rotations[head] * clip.skeleton().joints[head].end_site.unwrap();
    assert!(
        (top.y - 2.0).abs() < 0.05,
        "head top at {} m for a 2 m performer",
        top.y
    );
}

#[test]
fn bad_scripts_and_values_exit_2_and_say_where() {
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("bad.ron");
    std::fs::write(
        &script,
        "[\n (at: 0.0, action: Idle()),\n (at: 1.0 action: End),\n]",
    )
    .unwrap();
    let bvh = dir.path().join("out.bvh");
    let out = kdcap(&["mocap", "synth", path_str(&script), "--out", path_str(&bvh)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).starts_with(&format!("{}:3:", script.display())),
        "{}",
        stderr(&out)
    );
    assert!(!bvh.exists());

    std::fs::write(
        &script,
        "[(at: 0.0, action: Crouch(depth_m: 2.0)), (at: 3.0, action: End)]",
    )
    .unwrap();
    let out = kdcap(&["mocap", "synth", path_str(&script), "--out", path_str(&bvh)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("entry 1") && stderr(&out).contains("depth_m"),
        "{}",
        stderr(&out)
    );

    for args in [["--rate", "0"], ["--rate", "nan"], ["--height", "-1"]] {
        let mut all = vec!["mocap", "synth", path_str(&script), "--out", path_str(&bvh)];
        all.extend(args);
        assert_eq!(kdcap(&all).status.code(), Some(2), "{args:?}");
    }
    let png = dir.path().join("out.png");
    let out = kdcap(&[
        "mocap",
        "preview",
        path_str(&script),
        "--out",
        path_str(&png),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).starts_with(path_str(&script)),
        "{}",
        stderr(&out)
    );
    let out = kdcap(&[
        "mocap",
        "preview",
        path_str(&script),
        "--out",
        path_str(&png),
        "--view",
        "under",
    ]);
    assert_eq!(out.status.code(), Some(2));
}
