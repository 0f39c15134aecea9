//! A python-osc performer for `Vmc(port: …)` sources (`vmc_performer.py` beside this folder):
//! the humanoid skeleton's start pose, walked forward.

use std::io::Write as _;
use std::path::Path;
use std::process::{Child, Command, Stdio};

use kdcap_mocap::vmc::VmcAxes;

/// Whether python3 with python-osc is here; without it, a test may skip (never under CI).
pub fn python_osc_available() -> bool {
    let here = Command::new("python3")
        .args(["-c", "import pythonosc"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    assert!(
        here || std::env::var_os("CI").is_none(),
        "python3 with python-osc is required in CI (pip install python-osc)"
    );
    if !here {
        eprintln!("skipped: python3 with python-osc not available (pip install python-osc)");
    }
    here
}

/// Starts python-osc sending the humanoid start pose to 127.0.0.1:`port` at 60 Hz for
/// `seconds`, its root walking along +Z at `speed_m_per_s`.
pub fn perform(port: u16, seconds: f64, speed_m_per_s: f64) -> Child {
    let clip = kdcap_scene::vmc_humanoid_clip().unwrap();
    let pose = clip.pose(0);
    let axes = VmcAxes::MirrorX;
    let bones: Vec<serde_json::Value> = clip
        .skeleton()
        .joints
        .iter()
        .zip(&pose.rotations)
        .map(|(joint, q)| {
            let q = axes.rotation(*q);
            serde_json::json!([joint.name, [q.x, q.y, q.z, q.w]])
        })
        .collect();
    let hips = axes.position(pose.translations[0]);
    let spec = serde_json::json!({
        "host": "127.0.0.1",
        "port": port,
        "seconds": seconds,
        "rate_hz": 60.0,
        "speed_m_per_s": speed_m_per_s,
        "hips": [hips.x, hips.y, hips.z],
        "bones": bones,
    });
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scene/tests/vmc_performer.py");
    let mut child = Command::new("python3")
        .arg(script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(spec.to_string().as_bytes())
        .unwrap();
    child
}
