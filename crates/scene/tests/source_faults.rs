//! Live-source faults: the default scene's character driven over a real loopback UDP
//! socket (`kdcap_mocap::UdpReceiver` behind `Conditioned`, a `UdpSender` in the test) through
//! a 2 s stall, bursts of garbage, sender clock jumps of ±10 s, oversized datagrams, a flood at
//! 10× the rate and a skeleton change mid-stream. The character must stay finite and upright,
//! hold the last good pose while the source is stale, say so, count every rejection by reason,
//! and track again when good samples return.
//!
//! The simulation clock drives everything: the sender stamps each pose with simulated time
//! (plus an unrelated offset its clock has), and the receiver is polled with simulated time.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod support;

use std::net::UdpSocket;
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use kdcap_mocap::udp::{UdpReceiver, UdpSender};
use kdcap_mocap::{
    ClockSync, ConditionCounters, Conditioned, ConditioningConfig, LiveSource, Pose, SampleBuffer,
    Skeleton, SourceCounters,
};
use kdcap_scene::{OpenedSource, RunOptions, Scene, World, open_scene_sources};

use support::workspace;

/// The sender's clock runs this far ahead of the simulation's.
const SENDER_CLOCK_OFFSET_S: f64 = 1000.0;
/// The normal capture rate.
const RATE_HZ: f64 = 120.0;

/// The conditioned UDP receiver; each poll first waits (briefly) until every datagram the test
/// has sent so far has been read, so loopback delivery never races the simulation.
struct Received {
    inner: Conditioned<UdpReceiver>,
    sent: Arc<AtomicU64>,
}

impl LiveSource for Received {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn skeleton(&self) -> &Skeleton {
        self.inner.skeleton()
    }
    fn poll(&mut self, now_s: f64, out: &mut SampleBuffer) {
        let deadline = Instant::now() + Duration::from_millis(500);
        loop {
            self.inner.poll(now_s, out);
            let received = self.inner.source_counters().received;
            if received >= self.sent.load(Ordering::SeqCst) || Instant::now() > deadline {
                break;
            }
            std::thread::sleep(Duration::from_micros(50));
        }
    }
    fn source_counters(&self) -> SourceCounters {
        self.inner.source_counters()
    }
    fn condition_counters(&self) -> Option<ConditionCounters> {
        self.inner.condition_counters()
    }
}

/// The default scene's character on a UDP stream of its stand-in performance.
struct Rig {
    world: World,
    sender: UdpSender,
    raw: UdpSocket,
    performance: Box<dyn LiveSource>,
    sent: Arc<AtomicU64>,
    next_frame_s: f64,
    scratch: SampleBuffer,
    standing_m: f32,
}

impl Rig {
    fn new() -> Self {
        let scene = Scene::load(&workspace().join("scenes/default.ron")).unwrap();
        let options = RunOptions::default();
        let performance = open_scene_sources(&scene, &options)
            .unwrap()
            .remove(0)
            .source;
        let skeleton = performance.skeleton().clone();
        let receiver =
            UdpReceiver::bind("127.0.0.1:0", skeleton.clone(), ClockSync::EstimateOffset).unwrap();
        let addr = receiver.local_addr().unwrap();
        let sent = Arc::new(AtomicU64::new(0));
        let source = Received {
            inner: Conditioned::new(receiver, ConditioningConfig::default()),
            sent: Arc::clone(&sent),
        };
        let raw = UdpSocket::bind("127.0.0.1:0").unwrap();
        raw.connect(addr).unwrap();
        let mut rig = Self {
            world: World::from_scene(&scene, &options).unwrap(), // replaced below
            sender: UdpSender::connect(addr, &skeleton).unwrap(),
            raw,
            performance,
            sent,
            next_frame_s: 0.0,
            scratch: SampleBuffer::new(),
            standing_m: 0.0,
        };
        // The first pose must be there when the world is built.
        let first = rig.pose_at(0.0);
        rig.send(SENDER_CLOCK_OFFSET_S, &first);
        rig.next_frame_s = 1.0 / RATE_HZ;
        let opened = OpenedSource {
            source: Box::new(source),
            metres_per_unit: 1.0,
            duration_s: 60.0,
            reference_frames_skipped: 0,
        };
        rig.world = World::from_scene_with_sources(&scene, &options, vec![opened]).unwrap();
        rig.standing_m = rig.world.characters[0].standing_pelvis_height_m();
        rig
    }

    fn pose_at(&mut self, t: f64) -> Pose {
        self.scratch.clear();
        self.performance.poll(t, &mut self.scratch);
        self.scratch.last().map(|s| s.pose.clone()).unwrap()
    }

    fn send(&mut self, stamp_s: f64, pose: &Pose) {
        self.sender.send_pose(stamp_s, pose).unwrap();
        self.sent.fetch_add(1, Ordering::SeqCst);
    }

    fn send_raw(&mut self, bytes: &[u8]) {
        self.raw.send(bytes).unwrap();
        self.sent.fetch_add(1, Ordering::SeqCst);
    }

    /// Steps for `seconds`; at every capture frame `frame(rig, t, pose)` sends what the test
    /// wants (see [`Rig::normal`]). Checks the character after every step.
    fn run(&mut self, seconds: f64, mut frame: impl FnMut(&mut Self, f64, &Pose)) {
        let dt = self.world.dt_s();
        let steps = (seconds / dt).round() as usize;
        for _ in 0..steps {
            let t_next = self.world.time_s() + dt;
            while self.next_frame_s <= t_next + 1e-9 {
                let t = self.next_frame_s;
                let pose = self.pose_at(t);
                frame(self, t, &pose);
                self.next_frame_s += 1.0 / RATE_HZ;
            }
            self.world.step();
            self.check_upright();
        }
    }

    /// A normal frame: the pose, stamped on the sender's clock.
    fn normal(&mut self, t: f64, pose: &Pose) {
        self.send(t + SENDER_CLOCK_OFFSET_S, pose);
    }

    fn check_upright(&self) {
        let c = &self.world.characters[0];
        for s in &c.state().segments {
            assert!(s.com_m.is_finite() && s.com_velocity_m_per_s.is_finite());
        }
        let pelvis = c.state().segments[0].com_m.y;
        assert!(
            pelvis > 0.6 * self.standing_m,
            "pelvis at {pelvis} m (standing {} m) at {} s",
            self.standing_m,
            self.world.time_s()
        );
    }

    fn tracking_error_m(&self) -> f32 {
        let c = &self.world.characters[0];
        c.state()
            .segments
            .iter()
            .zip(&c.targets().com_m)
            .map(|(s, t)| (s.com_m - *t).length())
            .fold(0.0, f32::max)
    }

    fn stale(&self) -> bool {
        self.world.characters[0].is_source_stale()
    }

    fn rejected(&self) -> kdcap_scene::SampleRejections {
        self.world.characters[0].samples_rejected()
    }

    /// Normal frames for `seconds`, then the character must be tracking and fresh.
    fn recover(&mut self, seconds: f64) {
        self.run(seconds, Self::normal);
        assert!(!self.stale(), "still stale at {} s", self.world.time_s());
        let error = self.tracking_error_m();
        assert!(
            error < 0.1,
            "not tracking at {} s: {error} m",
            self.world.time_s()
        );
        assert_eq!(self.world.characters[0].watchdog.resets(), 0);
    }
}

#[test]
fn a_two_second_stall_holds_the_pose_reports_stale_and_resumes() {
    let mut rig = Rig::new();
    rig.run(1.0, Rig::normal);
    assert!(!rig.stale());
    let stall_start = rig.world.time_s();
    let mut held = None;
    let mut stale_during = 0;
    rig.run(2.0, |r, t, _| {
        // Nothing is sent; once the last sample's one-frame bridge is over, the character's
        // targets must stay the last good pose.
        if r.stale() {
            stale_during += 1;
        }
        if t > stall_start + 0.05 {
            let now = &r.world.characters[0].targets().com_m;
            assert_eq!(now, held.get_or_insert_with(|| now.clone()));
        }
    });
    assert!(rig.stale());
    assert!(stale_during > 200, "{stale_during}");
    let stale_s = rig.world.characters[0].stale_seconds();
    assert!((stale_s - 1.9).abs() < 0.02, "stale for {stale_s} s");
    let status = rig.world.characters[0].source_status().unwrap();
    assert!(status.contains("no good sample for 2.0 s"), "{status}");
    rig.recover(1.0);
    assert!(rig.world.characters[0].source_status().is_none());
    let report = rig.world.characters[0].report();
    assert!((report.stale_seconds - stale_s).abs() < 0.01);
}

#[test]
fn bursts_of_garbage_are_counted_as_malformed_and_change_nothing() {
    let mut rig = Rig::new();
    rig.run(0.5, Rig::normal);
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut bursts = 0_u64;
    rig.run(1.0, |r, t, pose| {
        r.normal(t, pose);
        for _ in 0..5 {
            // xorshift bytes of any length up to 600.
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let len = (state % 600) as usize + 1;
            let bytes: Vec<u8> = (0..len)
                .map(|i| (state.rotate_left(i as u32 % 64) & 0xff) as u8)
                .collect();
            r.send_raw(&bytes);
            bursts += 1;
        }
    });
    let rejected = rig.rejected();
    assert_eq!(rejected.malformed, bursts, "{rejected:?}");
    assert!(!rig.stale());
    rig.recover(0.5);
}

#[test]
fn oversized_datagrams_are_rejected_whole() {
    let mut rig = Rig::new();
    rig.run(0.5, Rig::normal);
    // A real packet padded to the largest UDP payload: it must not parse as its prefix.
    let mut sent = 0;
    rig.run(0.5, |r, t, pose| {
        r.normal(t, pose);
        let mut big = r.sender.last_datagram().to_vec();
        big.resize(65_507, 0xab);
        r.send_raw(&big);
        sent += 1;
    });
    assert_eq!(rig.rejected().malformed, sent);
    rig.recover(0.5);
}

#[test]
fn a_flood_at_ten_times_the_rate_is_taken_in_stride() {
    let mut rig = Rig::new();
    rig.run(0.5, Rig::normal);
    // Every frame's datagram ten times over: 1200 datagrams a second, nine in ten duplicates.
    let (mut flood, mut repeats) = (0, 0);
    rig.run(1.0, |r, t, pose| {
        r.normal(t, pose);
        let datagram = r.sender.last_datagram().to_vec();
        for _ in 0..9 {
            r.send_raw(&datagram);
            repeats += 1;
        }
        flood += 10;
    });
    let counters = rig.world.characters[0].samples_rejected();
    assert_eq!(counters.duplicate, repeats, "{counters:?}");
    assert_eq!(counters.total(), counters.duplicate, "{counters:?}");
    assert!(flood >= 1190, "{flood}");
    assert!(!rig.stale());
    rig.recover(0.5);
}

#[test]
fn a_sender_clock_jumping_ahead_ten_seconds_is_followed_at_once() {
    let mut rig = Rig::new();
    rig.run(1.0, Rig::normal);
    rig.run(1.0, |r, t, pose| {
        r.send(t + SENDER_CLOCK_OFFSET_S + 10.0, pose);
    });
    // The offset estimate takes the least-delayed recent packet: the jump is absorbed at once.
    assert_eq!(rig.rejected().stale, 0, "{:?}", rig.rejected());
    assert_eq!(rig.world.characters[0].stale_seconds(), 0.0);
    let error = rig.tracking_error_m();
    assert!(error < 0.1, "{error}");
}

#[test]
fn a_sender_clock_jumping_back_ten_seconds_is_stale_until_the_offset_window_forgets() {
    let mut rig = Rig::new();
    rig.run(1.0, Rig::normal);
    rig.run(3.0, |r, t, pose| {
        r.send(t + SENDER_CLOCK_OFFSET_S - 10.0, pose);
    });
    let rejected = rig.rejected();
    // 256 datagrams (OFFSET_WINDOW) carry the old offset: about 2.1 s of stale samples.
    let window = kdcap_mocap::OFFSET_WINDOW as u64;
    assert!(
        rejected.stale >= window - 5 && rejected.stale <= window + 5,
        "{rejected:?}"
    );
    let stale_s = rig.world.characters[0].stale_seconds();
    assert!((1.9..2.3).contains(&stale_s), "stale for {stale_s} s");
    assert!(!rig.stale());
    let error = rig.tracking_error_m();
    assert!(error < 0.1, "{error}");
}

#[test]
fn a_skeleton_change_mid_stream_is_refused_and_the_old_skeleton_kept() {
    let mut rig = Rig::new();
    rig.run(0.5, Rig::normal);
    let skeleton = rig.world.characters[0].source_skeleton().clone();
    // Another skeleton: one joint fewer, renamed.
    let mut other = Skeleton {
        joints: skeleton.joints[..skeleton.joints.len() - 1].to_vec(),
    };
    for j in &mut other.joints {
        j.name = format!("other_{}", j.name);
    }
    let other_pose = Pose::rest(&other);
    let addr = rig.raw.peer_addr().unwrap();
    let mut other_sender = UdpSender::connect(addr, &other).unwrap();
    let mut refused = 0;
    rig.run(1.0, |r, t, _| {
        other_sender
            .send_pose(t + SENDER_CLOCK_OFFSET_S, &other_pose)
            .unwrap();
        r.sent.fetch_add(1, Ordering::SeqCst);
        refused += 1;
    });
    let c = &rig.world.characters[0];
    assert_eq!(c.samples_rejected().wrong_skeleton, refused);
    assert_eq!(c.source_skeleton(), &skeleton, "the old skeleton is kept");
    assert!(c.is_source_stale());
    let status = c.source_status().unwrap();
    assert!(status.contains("another skeleton"), "{status}");
    rig.recover(0.5);
}

#[test]
fn a_scene_file_drives_a_character_from_a_udp_stream() {
    let Some(clip_path) = kdcap_testkit::testdata::shared_data("mocap/cmu/131_01.bvh") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(&clip_path, dir.path().join("skeleton.bvh")).unwrap();
    let port = UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let path = dir.path().join("live.ron");
    std::fs::write(
        &path,
        format!(
            r#"(characters: [(name: "live", source: Udp(port: {port}, skeleton: "skeleton.bvh"))])"#
        ),
    )
    .unwrap();
    let scene = Scene::load(&path).unwrap();
    let mut world = World::from_scene(&scene, &RunOptions::default()).unwrap();
    assert_eq!(world.characters[0].source_name(), format!("udp:{port}"));
    // Until the stream starts the character holds the file's first frame.
    let clip = kdcap_mocap::read_bvh_file(&clip_path).unwrap();
    let mut sender = UdpSender::connect(("127.0.0.1", port), clip.skeleton()).unwrap();
    let dt = world.dt_s();
    let frames = (1.0 * RATE_HZ) as usize;
    for frame in 1..=frames {
        let t = frame as f64 / RATE_HZ;
        sender
            .send_pose(t + SENDER_CLOCK_OFFSET_S, &clip.pose(frame))
            .unwrap();
        // Loopback delivers at once; a moment's grace keeps the test from racing it.
        std::thread::sleep(Duration::from_micros(300));
        while world.time_s() + dt <= t + 1e-9 {
            world.step();
        }
    }
    let c = &world.characters[0];
    assert!(!c.is_source_stale(), "{:?}", c.source_status());
    assert_eq!(
        c.samples_rejected().total(),
        0,
        "{:?}",
        c.samples_rejected()
    );
    // The targets are the stream's latest frame: its pelvis moved with the clip.
    let first_root = clip.pose(0).translations[0];
    let last_root = clip.pose(frames).translations[0];
    assert!(
        first_root.distance(last_root) > 1.0,
        "the clip's root hardly moves"
    );
    let target_pelvis = c.targets().com_m[0];
    let pelvis = c.state().segments[0].com_m;
    assert!(
        pelvis.distance(target_pelvis) < 0.1,
        "{pelvis} vs {target_pelvis}"
    );
    assert_eq!(c.watchdog.resets(), 0);
    // A path outside the scene's folder is refused like any asset path.
    let outside = format!(
        r#"(characters: [(name: "live", source: Udp(port: {port}, skeleton: "/etc/x.bvh"))])"#
    );
    let err = Scene::parse(&outside, Path::new("o.ron"), dir.path()).unwrap_err();
    assert!(err.to_string().contains("characters[0].source"), "{err}");
}
