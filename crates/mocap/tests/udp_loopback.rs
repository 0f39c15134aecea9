//! Acceptance: kdcap UDP packets over a real loopback socket, with loss, duplicates,
//! reordering, stale packets, NaN packets, packets for another skeleton and garbage datagrams
//! injected from a seeded RNG. The conditioned receiver must yield exactly the fresh, valid,
//! in-order samples, bit for bit as sent, and every counter must equal what was injected.

use std::net::UdpSocket;
use std::time::{Duration, Instant};

use glam::{Quat, Vec3};
use kdcap_mocap::udp::packet::{self, Packet};
use kdcap_mocap::udp::{UdpReceiver, UdpSender};
use kdcap_mocap::{
    ClockSync, Conditioned, ConditioningConfig, Joint, LiveSource, Pose, Sample, SampleBuffer,
    Skeleton,
};

const STEPS: u64 = 2000;
const DT: f64 = 1.0 / 120.0;
/// The sender's clock is unrelated to the receiver's: offset estimation must cope.
const SENDER_EPOCH_S: f64 = 5000.0;
/// Delivery delay the receiver sees for a packet read in the step it was sent.
const DELAY_S: f64 = 0.002;

/// `SplitMix64`: a small seeded generator, so the injected faults are the same every run.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1_u64 << 53) as f64
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Fate {
    Clean,
    Lost,
    Stale,
    Nan,
    WrongSkeleton,
}

fn skeleton() -> Skeleton {
    let names = ["Hips", "Spine", "Head", "LeftArm", "RightArm"];
    let parents = [None, Some(0), Some(1), Some(1), Some(1)];
    Skeleton {
        joints: names
            .iter()
            .zip(parents)
            .map(|(name, parent)| Joint {
                name: (*name).into(),
                parent,
                offset: Vec3::new(0.0, 0.3, 0.0),
                channels: vec![],
                end_site: None,
            })
            .collect(),
    }
}

/// A smooth motion (well under the angular speed limit).
fn pose_at(skeleton: &Skeleton, k: u64) -> Pose {
    let t = k as f32 * DT as f32;
    let mut pose = Pose::rest(skeleton);
    pose.translations[0] = Vec3::new(0.5 * t.sin(), 0.9, 0.1 * t);
    for (j, q) in pose.rotations.iter_mut().enumerate() {
        *q = Quat::from_rotation_y(0.4 * (t + j as f32).sin())
            * Quat::from_rotation_x(0.2 * t.cos());
    }
    pose
}

#[test]
fn only_fresh_valid_in_order_samples_come_through_and_counters_match_injection() {
    let skeleton = skeleton();
    let receiver = UdpReceiver::bind("127.0.0.1:0", skeleton.clone(), ClockSync::EstimateOffset)
        .expect("bind receiver");
    let target = receiver.local_addr().unwrap();
    let config = ConditioningConfig {
        filter: None,
        ..ConditioningConfig::default()
    };
    let mut source = Conditioned::new(receiver, config);
    let mut sender = UdpSender::connect(target, &skeleton).expect("connect sender");
    let raw = UdpSocket::bind("127.0.0.1:0").unwrap();
    raw.connect(target).unwrap();

    // Plan every sequence number's fate; the first and last are clean so the gap count is exact.
    let mut rng = Rng(0x6b64_6361_7020_7564);
    let fates: Vec<Fate> = (0..STEPS)
        .map(|k| {
            let r = rng.unit();
            match () {
                () if k == 0 || k == STEPS - 1 => Fate::Clean,
                () if r < 0.10 => Fate::Lost,
                () if r < 0.15 => Fate::Stale,
                () if r < 0.20 => Fate::Nan,
                () if r < 0.22 => Fate::WrongSkeleton,
                () => Fate::Clean,
            }
        })
        .collect();
    // Reordering: a clean packet is held back and sent after the next one, which must be clean
    // and itself on time — then it arrives behind a newer accepted sample.
    let mut deferred = vec![false; STEPS as usize];
    for k in 1..STEPS as usize - 1 {
        if fates[k] == Fate::Clean
            && fates[k + 1] == Fate::Clean
            && !deferred[k - 1]
            && rng.unit() < 0.05
        {
            deferred[k] = true;
        }
    }

    let mut expected = Vec::new();
    let (mut datagrams, mut duplicates, mut garbage) = (0_u64, 0_u64, 0_u64);
    let mut held_back: Option<Vec<u8>> = None;
    let mut out = SampleBuffer::new();
    let mut received: Vec<(Sample, f64)> = Vec::new();
    for k in 0..STEPS {
        let fate = fates[k as usize];
        let capture_s = SENDER_EPOCH_S + k as f64 * DT;
        let now_s = k as f64 * DT + DELAY_S;
        let pose = pose_at(&skeleton, k);
        match fate {
            Fate::Lost => {}
            Fate::Clean if deferred[k as usize] => {
                let bytes = Packet {
                    sequence: k,
                    capture_time_s: capture_s,
                    skeleton_id: packet::skeleton_id(&skeleton),
                    root_translation: pose.translations[0],
                    rotations: pose.rotations.clone(),
                }
                .encode()
                .unwrap();
                held_back = Some(bytes);
            }
            Fate::Clean => {
                sender.send_with_sequence(k, capture_s, &pose).unwrap();
                datagrams += 1;
                expected.push((k, pose.clone()));
                if rng.unit() < 0.05 {
                    raw.send(sender.last_datagram()).unwrap();
                    datagrams += 1;
                    duplicates += 1;
                }
            }
            Fate::Stale => {
                sender
                    .send_with_sequence(k, capture_s - 0.2, &pose)
                    .unwrap();
                datagrams += 1;
            }
            Fate::Nan => {
                let mut bad = pose.clone();
                bad.rotations[2] = Quat::from_xyzw(f32::NAN, 0.0, 0.0, 1.0);
                sender.send_with_sequence(k, capture_s, &bad).unwrap();
                datagrams += 1;
            }
            Fate::WrongSkeleton => {
                let bytes = Packet {
                    sequence: k,
                    capture_time_s: capture_s,
                    skeleton_id: packet::skeleton_id(&skeleton) ^ 1,
                    root_translation: pose.translations[0],
                    rotations: pose.rotations.clone(),
                }
                .encode()
                .unwrap();
                raw.send(&bytes).unwrap();
                datagrams += 1;
            }
        }
        if !deferred[k as usize]
            && let Some(bytes) = held_back.take()
        {
            raw.send(&bytes).unwrap();
            datagrams += 1;
        }
        if rng.unit() < 0.03 {
            let len = 1 + (rng.next_u64() % 200) as usize;
            let mut bytes: Vec<u8> = (0..len).map(|_| rng.next_u64() as u8).collect();
            if bytes.starts_with(&packet::MAGIC) {
                bytes[0] ^= 0xff;
            }
            assert!(packet::decode(&bytes).is_err());
            raw.send(&bytes).unwrap();
            datagrams += 1;
            garbage += 1;
        }
        // Poll (with this step's clock) until every datagram sent so far has been read.
        let deadline = Instant::now() + Duration::from_secs(5);
        loop {
            out.clear();
            source.poll(now_s, &mut out);
            received.extend(out.iter().map(|s| (s.clone(), now_s)));
            if source.counters().received == datagrams {
                break;
            }
            assert!(
                Instant::now() < deadline,
                "datagrams did not arrive in time"
            );
            std::thread::yield_now();
        }
    }

    // Exactly the clean, on-time packets, in order, bit for bit, and fresh when yielded.
    let got: Vec<u64> = received.iter().map(|(s, _)| s.sequence).collect();
    let want: Vec<u64> = expected.iter().map(|(k, _)| *k).collect();
    assert_eq!(got, want);
    for ((sample, polled_at), (_, pose)) in received.iter().zip(&expected) {
        assert_eq!(&sample.pose, pose, "sequence {}", sample.sequence);
        assert!((polled_at - sample.capture_time_s).abs() <= 0.05);
        assert!(sample.pose.is_finite());
    }

    let count = |f: Fate| fates.iter().filter(|&&x| x == f).count() as u64;
    let reordered = deferred.iter().filter(|&&d| d).count() as u64;
    let n = source.counters();
    eprintln!("injected: {n:?}");
    assert!(count(Fate::Lost) > 150 && reordered > 30 && duplicates > 30 && garbage > 30);
    assert_eq!(n.received, datagrams);
    assert_eq!(n.accepted, expected.len() as u64);
    assert_eq!(n.duplicate, duplicates);
    assert_eq!(n.out_of_order, reordered);
    assert_eq!(n.stale, count(Fate::Stale));
    assert_eq!(n.non_finite, count(Fate::Nan));
    assert_eq!(n.wrong_skeleton, count(Fate::WrongSkeleton));
    assert_eq!(n.malformed, garbage);
    assert_eq!(
        (n.non_unit_quaternion, n.angular_speed, n.wrong_joint_set),
        (0, 0, 0)
    );
    // Every sequence number not accepted is a gap: lost, stale, NaN, wrong skeleton, or late.
    assert_eq!(
        n.sequence_gaps,
        count(Fate::Lost)
            + count(Fate::Stale)
            + count(Fate::Nan)
            + count(Fate::WrongSkeleton)
            + reordered
    );
}
