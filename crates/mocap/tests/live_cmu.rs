//! Live sources on real motion capture (CMU `131_02`, 31 joints, 120 Hz): clip playback through
//! conditioning rejects exactly the frames where a joint turns implausibly fast (the clip's
//! right thumb glitches), holding only the glitching joint keeps every frame, and the filter
//! stays close to the raw motion; a VMC sender → receiver round trip over loopback
//! carries every joint of the CMU skeleton through the humanoid bone table.

use std::time::{Duration, Instant};

use kdcap_mocap::units::UnitScale;
use kdcap_mocap::vmc::{VmcConfig, VmcReceiver, VmcSender};
use kdcap_mocap::{
    AngularSpeedPolicy, ClipPlayback, ConditionCounters, Conditioned, ConditioningConfig,
    LiveSource, Pose, Sample, SampleBuffer, read_bvh_file,
};
use kdcap_testkit::testdata::shared_data;

/// Plays CMU `131_02` through conditioning, polled at 480 Hz (4 polls per frame); returns the
/// raw poses, the frame time, the conditioned samples and the counters.
fn condition_cmu(
    config: ConditioningConfig,
) -> Option<(Vec<Pose>, f64, Vec<Sample>, ConditionCounters)> {
    let clip = read_bvh_file(&shared_data("mocap/cmu/131_02.bvh")?).expect("131_02 parses");
    let raw: Vec<_> = (0..clip.frame_count()).map(|k| clip.pose(k)).collect();
    let frame_time_s = clip.frame_time_s();
    let mut source = Conditioned::new(ClipPlayback::new("131_02", clip, 0.0, false), config);
    let mut out = SampleBuffer::new();
    for step in 0..raw.len() * 4 {
        source.poll(step as f64 / 480.0, &mut out);
    }
    let counters = source.counters();
    Some((raw, frame_time_s, out.to_vec(), counters))
}

#[test]
fn real_mocap_is_rejected_only_where_a_joint_truly_turns_too_fast() {
    let Some((raw, frame_time_s, out, n)) = condition_cmu(ConditioningConfig::default()) else {
        return;
    };
    eprintln!("{n:?}");
    // The clip's right thumb flips by about π within single frames: real glitches to reject.
    assert!(n.angular_speed > 0);
    assert_eq!(n.rejected(), n.angular_speed, "{n:?}");
    assert_eq!(n.accepted + n.angular_speed, raw.len() as u64);
    // Replay the rule on the raw frames: each frame is rejected exactly when some joint turned
    // faster than 40 rad/s since the last accepted frame.
    let accepted: Vec<usize> = out.iter().map(|s| s.sequence as usize).collect();
    let mut last = 0;
    let mut expected = vec![0];
    for k in 1..raw.len() {
        let dt = (k - last) as f64 * frame_time_s;
        let too_fast = raw[last]
            .rotations
            .iter()
            .zip(&raw[k].rotations)
            .any(|(a, b)| f64::from(a.angle_between(*b)) > 40.0 * dt);
        if !too_fast {
            expected.push(k);
            last = k;
        }
    }
    assert_eq!(accepted, expected);
}

#[test]
fn hold_joint_keeps_every_frame_of_real_mocap_close_to_raw() {
    let hold = ConditioningConfig {
        angular_speed_policy: AngularSpeedPolicy::HoldJoint,
        ..ConditioningConfig::default()
    };
    let Some((raw, _, out, n)) = condition_cmu(hold) else {
        return;
    };
    let unfiltered = ConditioningConfig {
        filter: None,
        ..hold
    };
    let (_, _, reference, _) = condition_cmu(unfiltered).expect("the data was there a moment ago");
    eprintln!("{n:?}");
    assert_eq!(n.accepted, raw.len() as u64);
    assert_eq!(n.rejected(), 0, "{n:?}");
    assert_eq!(n.sequence_gaps, 0);
    assert!(n.held_joints > 0, "the thumb flips are held");
    assert_eq!(
        n.held_polls,
        3 * raw.len() as u64,
        "3 of 4 polls bring nothing new"
    );
    let (mut sum_error, mut max_error, mut count) = (0.0_f64, 0.0_f32, 0);
    assert_eq!(out.len(), reference.len());
    for (sample, reference) in out.iter().zip(&reference) {
        assert!(sample.pose.is_finite());
        // Held joints differ from the raw frame by design; the filter is judged against the
        // same conditioning without it.
        for (filtered, raw) in sample.pose.rotations.iter().zip(&reference.pose.rotations) {
            assert!((filtered.length() - 1.0).abs() < 1e-5);
            let e = filtered.angle_between(*raw);
            sum_error += f64::from(e);
            max_error = max_error.max(e);
            count += 1;
        }
    }
    let mean_error = sum_error / f64::from(count);
    eprintln!("One Euro output vs unfiltered: mean {mean_error:.4} rad, max {max_error:.4} rad");
    assert!(mean_error < 0.02, "mean filter error {mean_error} rad");
}

#[test]
fn vmc_round_trip_carries_every_cmu_joint() {
    let Some(path) = shared_data("mocap/cmu/131_02.bvh") else {
        return;
    };
    let clip = read_bvh_file(&path).unwrap();
    let units_per_metre = (1.0 / UnitScale::detect(clip.skeleton()).metres_per_unit) as f32;
    let config = VmcConfig {
        skeleton_units_per_metre: units_per_metre,
        ..VmcConfig::default()
    };
    let mut receiver = VmcReceiver::bind("127.0.0.1:0", clip.skeleton().clone(), config).unwrap();
    let mut sender =
        VmcSender::connect(receiver.local_addr().unwrap(), clip.skeleton(), config).unwrap();
    let frames = 40;
    let mut out = SampleBuffer::new();
    for k in 0..frames {
        sender
            .send_pose(k as f64 / 120.0, &clip.pose(k * 10))
            .unwrap();
        // Drain as we go so the socket buffer never overflows.
        receiver.poll(0.0, &mut out);
    }
    let deadline = Instant::now() + Duration::from_secs(5);
    while out.len() < frames && Instant::now() < deadline {
        receiver.poll(0.0, &mut out);
        std::thread::sleep(Duration::from_millis(1));
    }
    assert_eq!(out.len(), frames);
    assert_eq!(receiver.unmapped_bones(), 0);
    assert_eq!(receiver.source_counters().malformed, 0);
    for (k, sample) in out.iter().enumerate() {
        let sent = clip.pose(k * 10);
        for (j, (got, want)) in sample
            .pose
            .rotations
            .iter()
            .zip(&sent.rotations)
            .enumerate()
        {
            assert!(got.dot(*want).abs() > 1.0 - 1e-6, "frame {k} joint {j}");
        }
        let root_error = sample.pose.translations[0].distance(sent.translations[0]);
        assert!(
            root_error < 1e-3,
            "frame {k}: root off by {root_error} units"
        );
    }
}
