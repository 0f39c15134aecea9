//! The live receivers listen to trusted senders only: bound to loopback by default, they drop
//! (and count) datagrams from any sender not on their allow-list — here a second loopback
//! address, 127.0.0.2, stands in for a machine on the LAN.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

use std::net::{IpAddr, UdpSocket};
use std::time::{Duration, Instant};

use glam::{Quat, Vec3};
use kdcap_mocap::osc::{OscArg, encode_message};
use kdcap_mocap::udp::UdpReceiver;
use kdcap_mocap::udp::packet::{Packet, skeleton_id};
use kdcap_mocap::vmc::{VmcConfig, VmcReceiver};
use kdcap_mocap::{
    AllowedSenders, ClockSync, Joint, LiveSource, ReceiverAccess, SampleBuffer, Skeleton,
};

fn skeleton() -> Skeleton {
    Skeleton {
        joints: ["Hips", "Spine", "Head"]
            .iter()
            .enumerate()
            .map(|(i, name)| Joint {
                name: (*name).into(),
                parent: i.checked_sub(1),
                offset: Vec3::new(0.0, 0.3, 0.0),
                channels: vec![],
                end_site: None,
            })
            .collect(),
    }
}

fn udp_packet(sequence: u64) -> Vec<u8> {
    let skeleton = skeleton();
    Packet {
        sequence,
        capture_time_s: 1.0,
        skeleton_id: skeleton_id(&skeleton),
        root_translation: Vec3::new(0.0, 0.9, 0.0),
        rotations: vec![Quat::IDENTITY; skeleton.joint_count()],
    }
    .encode()
    .unwrap()
}

fn vmc_frame() -> Vec<u8> {
    let mut out = Vec::new();
    let f = OscArg::Float;
    let args = [
        OscArg::String("Head"),
        f(0.0),
        f(0.0),
        f(0.0),
        f(0.0),
        f(0.0),
        f(0.0),
        f(1.0),
    ];
    encode_message(&mut out, "/VMC/Ext/Bone/Pos", &args);
    out
}

fn sender(ip: &str) -> UdpSocket {
    UdpSocket::bind((ip, 0)).expect("bind a loopback sender (Linux routes all of 127/8)")
}

/// Polls `source` until `done` says its counters are complete (5 s at most).
fn poll_until(source: &mut dyn LiveSource, done: impl Fn(&dyn LiveSource) -> bool) -> usize {
    let mut out = SampleBuffer::new();
    let deadline = Instant::now() + Duration::from_secs(5);
    while !done(&*source) {
        assert!(Instant::now() < deadline, "{:?}", source.source_counters());
        source.poll(1.0, &mut out);
        std::thread::sleep(Duration::from_millis(1));
    }
    out.len()
}

#[test]
fn the_udp_receiver_drops_and_counts_senders_not_allowed() {
    let access = ReceiverAccess::default();
    let mut receiver = UdpReceiver::bind(access.socket_addr(0), skeleton(), ClockSync::Shared)
        .unwrap()
        .allowing(access.senders().clone());
    let to = receiver.local_addr().unwrap();
    assert!(to.ip().is_loopback(), "bound to {to}");
    let stranger = sender("127.0.0.2");
    for k in 0..5 {
        stranger.send_to(&udp_packet(k), to).unwrap();
    }
    sender("127.0.0.1").send_to(&udp_packet(5), to).unwrap();
    let samples = poll_until(&mut receiver, |r| {
        let c = r.source_counters();
        c.foreign_sender + c.received >= 6
    });
    let counters = receiver.source_counters();
    assert_eq!((counters.foreign_sender, counters.received), (5, 1));
    assert_eq!(samples, 1, "only the loopback sender's pose");

    // Allowed by name, the same sender drives it.
    let listed = AllowedSenders::parse(&["127.0.0.2"]).unwrap();
    let mut receiver = receiver.allowing(listed);
    stranger.send_to(&udp_packet(6), to).unwrap();
    let samples = poll_until(&mut receiver, |r| r.source_counters().received >= 2);
    assert_eq!(samples, 1);
    assert_eq!(receiver.source_counters().foreign_sender, 5);
}

#[test]
fn the_vmc_receiver_drops_and_counts_senders_not_allowed() {
    let access = ReceiverAccess::default();
    let mut receiver = VmcReceiver::bind(access.socket_addr(0), skeleton(), VmcConfig::default())
        .unwrap()
        .allowing(access.senders().clone());
    let to = receiver.local_addr().unwrap();
    assert_eq!(to.ip(), "127.0.0.1".parse::<IpAddr>().unwrap());
    let stranger = sender("127.0.0.2");
    for _ in 0..3 {
        stranger.send_to(&vmc_frame(), to).unwrap();
    }
    let friend = sender("127.0.0.1");
    friend.send_to(&vmc_frame(), to).unwrap();
    poll_until(&mut receiver, |r| {
        let c = r.source_counters();
        c.foreign_sender + c.received >= 4
    });
    let counters = receiver.source_counters();
    assert_eq!((counters.foreign_sender, counters.received), (3, 1));
}

#[test]
fn binding_beyond_loopback_needs_the_senders_named() {
    let open: IpAddr = "0.0.0.0".parse().unwrap();
    let none: [&str; 0] = [];
    let err = ReceiverAccess::from_flags(Some(open), &none).unwrap_err();
    assert!(err.to_string().contains("--allow-sender"), "{err}");
    let access = ReceiverAccess::from_flags(Some(open), &["10.0.0.7"]).unwrap();
    assert_eq!(access.socket_addr(9763).to_string(), "0.0.0.0:9763");
}
