//! The exported BVH is the simulated motion, close to the performance it tracked: joint
//! positions relative to the root, exported frame against input sample at the same time.

#[expect(dead_code, reason = "this test uses only some of the shared helpers")]
mod common;

use kdcap_mocap::read_bvh_file;
use kdcap_take::TakeContents;

#[test]
fn exported_joints_follow_the_performance_within_tracking_error() {
    let tmp = tempfile::tempdir().unwrap();
    let take = tmp.path().join("take");
    common::record("default.ron", 3.0, &take);
    let clip = read_bvh_file(take.join("actor.bvh")).unwrap();
    let contents = TakeContents::read(&take).unwrap();
    let samples: Vec<_> = contents.samples[0]
        .polls
        .iter()
        .flat_map(|p| &p.samples)
        .collect();
    let skeleton = clip.skeleton();
    let metres = contents.samples[0].header.metres_per_unit;
    let (mut sum, mut n, mut worst) = (0.0_f64, 0_u32, 0.0_f32);
    for (k, sample) in samples.iter().enumerate().take(clip.frame_count()) {
        // Frame k and sample k are both at k / 120 s.
        assert!((sample.capture_time_s - k as f64 / 120.0).abs() < 1e-9);
        let sim = clip.pose(k).forward_kinematics(skeleton);
        let input = sample.pose.forward_kinematics(skeleton);
        for j in 1..skeleton.joint_count() {
            let a = (sim.positions[j] - sim.positions[0]) * metres;
            let b = (input.positions[j] - input.positions[0]) * metres;
            let d = a.distance(b);
            sum += f64::from(d * d);
            n += 1;
            worst = worst.max(d);
        }
    }
    let rms = (sum / f64::from(n)).sqrt();
    eprintln!("exported vs input joints (root-relative): rms {rms:.4} m, max {worst:.4} m");
    assert!(rms < 0.04, "rms {rms} m");
    assert!(worst < 0.1, "max {worst} m");
    assert!(rms > 1e-4, "the export is the input, not the simulation");
}
