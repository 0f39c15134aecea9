//! The performer as a live source: samples at its rate with consecutive sequence numbers and
//! capture times, the same poses however it is polled, looping past the end.

mod common;

use kdcap_mocap::{LiveSource, Sample, SampleBuffer};
use kdcap_performer::{Performance, Performer};

fn default_performer() -> Performer {
    let path = common::scripts()
        .into_iter()
        .find(|p| p.ends_with("default.ron"))
        .expect("default.ron is shipped");
    Performer::new(
        "default.ron",
        Performance::from_file(&path, 1.75).expect("default.ron performs"),
        120.0,
    )
}

#[test]
fn polling_yields_every_frame_once_whatever_the_poll_pattern() {
    let mut a = default_performer();
    let mut b = default_performer();
    let (mut sa, mut sb) = (SampleBuffer::new(), SampleBuffer::new());
    // One polls at 60 Hz, the other at irregular times; both up to 20 s.
    for k in 1..=1200 {
        a.poll(f64::from(k) / 60.0, &mut sa);
    }
    let mut t = 0.0;
    while t < 20.0 {
        t = (t + 0.003 + 0.05 * (t * 7.0_f64).sin().abs()).min(20.0);
        b.poll(t, &mut sb);
    }
    assert_eq!(sa.len(), 20 * 120 + 1);
    assert_eq!(sa, sb);
    for (k, s) in sa.iter().enumerate() {
        assert_eq!(s.sequence, k as u64);
        assert!((s.capture_time_s - k as f64 / 120.0).abs() < 1.0e-12);
        assert!(s.pose.is_finite());
    }
    // Polled into one buffer cleared before every poll (each sample written over an older
    // one's storage), the samples are the same.
    let mut c = default_performer();
    let (mut reused, mut copies) = (SampleBuffer::new(), Vec::new());
    for k in 1..=1200 {
        reused.clear();
        c.poll(f64::from(k) / 60.0, &mut reused);
        copies.extend(reused.iter().cloned());
    }
    assert_eq!(copies, sa.to_vec());
    assert_eq!(a.name(), "default.ron");
    assert_eq!(a.skeleton().joint_count(), 21);
}

#[test]
fn the_pose_is_a_function_of_time_and_loops() {
    let performer = default_performer();
    let duration = performer.performance().duration_s();
    let frames = (duration * 120.0).round() as u64;
    let at = |k: u64| -> Sample { performer.sample(k) };
    assert_eq!(at(10).pose, performer.performance().pose_at(10.0 / 120.0));
    // One loop later (the duration is a whole number of frames here) the pose repeats.
    assert!((duration * 120.0 - frames as f64).abs() < 1.0e-9);
    assert_eq!(at(frames + 10).pose, at(10).pose);
    // A late first poll skips ahead instead of flooding.
    let mut late = default_performer();
    let mut out = SampleBuffer::new();
    late.poll(100.0, &mut out);
    assert!(out.len() <= 121 && out.last().unwrap().sequence == 12_000);
}
