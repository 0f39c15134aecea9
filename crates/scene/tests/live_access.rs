//! A scene's `Udp` source listens on loopback only unless the run says otherwise, hears only
//! the senders it is allowed, and rejects a root outside the capture volume — a finite but
//! absurd 1e30 never reaches the character.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

use std::net::{IpAddr, UdpSocket};
use std::time::{Duration, Instant};

use glam::{Quat, Vec3};
use kdcap_mocap::udp::packet::{Packet, skeleton_id};
use kdcap_mocap::{LiveSource, ReceiverAccess, SampleBuffer, monotonic_now_s, read_bvh_file};
use kdcap_scene::{SourceSpec, open_source_with};

/// Two joints in centimetres, the root 90 cm up.
const SKELETON_BVH: &str = "HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Spine
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 10 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.008333
0 90 0 0 0 0 0 0 0
0 90 0 0 0 0 0 0 0
";

fn free_port() -> u16 {
    UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// Opens the scene source `Udp(port, skeleton)` with `access`.
fn open(dir: &std::path::Path, access: &ReceiverAccess) -> (Box<dyn LiveSource>, u16, u32) {
    let skeleton = dir.join("skeleton.bvh");
    std::fs::write(&skeleton, SKELETON_BVH).unwrap();
    let id = skeleton_id(read_bvh_file(&skeleton).unwrap().skeleton());
    let port = free_port();
    let spec = SourceSpec::Udp {
        port,
        skeleton: skeleton.clone(),
    };
    let opened = open_source_with(&spec, None, access).unwrap();
    (opened.source, port, id)
}

fn packet(id: u32, sequence: u64, root: Vec3) -> Vec<u8> {
    Packet {
        sequence,
        capture_time_s: monotonic_now_s(),
        skeleton_id: id,
        root_translation: root,
        rotations: vec![Quat::IDENTITY; 2],
    }
    .encode()
    .unwrap()
}

/// Polls until the source has seen `datagrams` (allowed or not), 5 s at most.
fn poll_until_seen(source: &mut dyn LiveSource, datagrams: u64) -> usize {
    let mut out = SampleBuffer::new();
    let mut good = 0;
    let deadline = Instant::now() + Duration::from_secs(5);
    loop {
        out.clear();
        source.poll(monotonic_now_s(), &mut out);
        good += out.iter().filter(|s| s.sequence > 0).count();
        let c = source.source_counters();
        if c.received + c.foreign_sender >= datagrams {
            return good;
        }
        assert!(Instant::now() < deadline, "{c:?}");
        std::thread::sleep(Duration::from_millis(1));
    }
}

#[test]
fn a_udp_source_binds_loopback_and_hears_loopback_senders_only() {
    let dir = tempfile::tempdir().unwrap();
    let (mut source, port, id) = open(dir.path(), &ReceiverAccess::default());
    // Bound to 127.0.0.1 only: another loopback address can take the same port (it could
    // not if the source held every interface).
    let _neighbour = UdpSocket::bind(("127.0.0.2", port)).expect("the port is free on 127.0.0.2");
    let stranger = UdpSocket::bind("127.0.0.2:0").unwrap();
    let local = UdpSocket::bind("127.0.0.1:0").unwrap();
    for k in 1..=3 {
        stranger
            .send_to(
                &packet(id, k, Vec3::new(0.0, 90.0, 0.0)),
                ("127.0.0.1", port),
            )
            .unwrap();
    }
    local
        .send_to(
            &packet(id, 4, Vec3::new(0.0, 90.0, 0.0)),
            ("127.0.0.1", port),
        )
        .unwrap();
    let good = poll_until_seen(source.as_mut(), 4);
    assert_eq!(good, 1, "only the loopback sender's sample");
    assert_eq!(source.source_counters().foreign_sender, 3);
}

#[test]
fn a_root_outside_the_capture_volume_is_rejected_and_counted() {
    let dir = tempfile::tempdir().unwrap();
    let (mut source, port, id) = open(dir.path(), &ReceiverAccess::default());
    let local = UdpSocket::bind("127.0.0.1:0").unwrap();
    // 1e30 cm, and 1.5 km in centimetres: both outside ±1 km.
    for (k, x) in [(1, 1e30_f32), (2, 150_000.0)] {
        local
            .send_to(&packet(id, k, Vec3::new(x, 90.0, 0.0)), ("127.0.0.1", port))
            .unwrap();
    }
    local
        .send_to(
            &packet(id, 3, Vec3::new(500.0, 90.0, 0.0)),
            ("127.0.0.1", port),
        )
        .unwrap();
    let good = poll_until_seen(source.as_mut(), 3);
    assert_eq!(good, 1, "only the root 5 m out");
    let counters = source.condition_counters().unwrap();
    assert_eq!(counters.outside_capture_volume, 2, "{counters:?}");
}

#[test]
fn a_named_sender_is_heard() {
    let dir = tempfile::tempdir().unwrap();
    let loopback: IpAddr = "127.0.0.1".parse().unwrap();
    let access = ReceiverAccess::from_flags(Some(loopback), &["127.0.0.2"]).unwrap();
    let (mut source, port, id) = open(dir.path(), &access);
    let named = UdpSocket::bind("127.0.0.2:0").unwrap();
    named
        .send_to(
            &packet(id, 1, Vec3::new(0.0, 90.0, 0.0)),
            ("127.0.0.1", port),
        )
        .unwrap();
    assert_eq!(poll_until_seen(source.as_mut(), 1), 1);
    assert_eq!(source.source_counters().foreign_sender, 0);
}
