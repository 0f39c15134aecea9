//! A scene character on a `Vmc(port: …)` source, performed by a third-party OSC library
//! (python-osc) over loopback: the character is built on the humanoid skeleton, holds its start
//! pose until the stream begins, then follows the stream as it walks forward.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

mod vmc;

use std::net::UdpSocket;
use std::path::Path;

use kdcap_scene::{Run, RunOptions, Scene, SourceOverride, SourceSpec, World};

fn free_port() -> u16 {
    UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

#[test]
fn a_vmc_source_drives_the_character_on_the_humanoid_skeleton() {
    if !vmc::python_osc_available() {
        return;
    }
    let scene =
        Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/default.ron"))
            .unwrap();
    let port = free_port();
    let options = RunOptions {
        sources: vec![SourceOverride::Spec(SourceSpec::Vmc { port })],
        ..RunOptions::default()
    };
    let mut world = World::from_scene(&scene, &options).unwrap();
    let joints = world.characters[0].source_skeleton().joint_count();
    assert_eq!(
        joints,
        kdcap_scene::vmc_humanoid_clip()
            .unwrap()
            .skeleton()
            .joint_count()
    );
    let start_z = world.characters[0].targets().com_m[0].z;
    let mut performer = vmc::perform(port, 3.0, 0.3);
    // On the wall clock, as a run with a live source is.
    let live = options.has_live_source(&scene);
    assert!(live);
    Run::for_seconds(3.5).paced(live).on(&mut world);
    assert!(performer.wait().unwrap().success());
    let c = &world.characters[0];
    let report = c.report();
    assert!(report.samples_accepted > 100, "{report:?}");
    assert_eq!(report.samples_rejected.total(), 0, "{report:?}");
    assert!(!report.fell, "{report:?}");
    // The stream walked 0.9 m forward; the character went with it.
    let moved = c.state().segments[0].com_m.z - start_z;
    assert!((moved - 0.9).abs() < 0.2, "the pelvis moved {moved} m");
}
