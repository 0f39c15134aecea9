//! `kdcap run` and the scene path rule: a scene naming a file above its folder fails with exit
//! code 2 and a message naming the file, line and field; `--allow-outside-paths` lets it run.

use std::process::Command;

#[test]
fn a_path_above_the_scene_folder_needs_allow_outside_paths() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("scenes")).unwrap();
    std::fs::write(
        dir.path().join("p.ron"),
        "[(at: 0.0, action: Idle()), (at: 2.0, action: End)]",
    )
    .unwrap();
    let scene = dir.path().join("scenes/s.ron");
    std::fs::write(
        &scene,
        "(\n    characters: [\n        (name: \"a\", source: Performance(\"../p.ron\")),\n    ],\n)\n",
    )
    .unwrap();
    let run = |extra: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_kdcap"))
            .args([
                "run",
                scene.to_str().unwrap(),
                "--headless",
                "--seconds",
                "0.5",
            ])
            .args(extra)
            .output()
            .unwrap()
    };
    let refused = run(&[]);
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains(&format!("{}:3: characters[0].source:", scene.display()))
            && stderr.contains("--allow-outside-paths"),
        "{stderr}"
    );
    let allowed = run(&["--allow-outside-paths"]);
    assert!(
        allowed.status.success(),
        "{}",
        String::from_utf8_lossy(&allowed.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&allowed.stdout).unwrap();
    assert_eq!(report["characters"][0]["name"], "a");
}
