//! The recorder driven step by step (as the GUI drives it): what is on disk never lags the
//! simulation by more than the flush interval.

#![expect(clippy::unwrap_used, reason = "tests panic on broken fixtures")]

use std::path::{Path, PathBuf};

use kdcap_scene::{Run, RunObserver, RunOptions, Scene, TimedCommand, World, open_scene_sources};
use kdcap_take::{FLUSH_SIM_S, FRAMES_FIELD_DIGITS, TakeRecorder, TakeSetup};

/// Forwards to the recorder and, every few steps, reads how far the BVH on disk reaches.
struct Watch {
    recorder: TakeRecorder,
    bvh: PathBuf,
    worst_lag_s: f64,
    checks: u32,
}

impl Watch {
    fn frames_on_disk(&self) -> u64 {
        let text = std::fs::read(&self.bvh).unwrap();
        let Some(at) = text.windows(8).position(|w| w == b"Frames: ") else {
            return 0;
        };
        let digits = &text[at + 8..at + 8 + FRAMES_FIELD_DIGITS];
        std::str::from_utf8(digits).unwrap().parse().unwrap()
    }
}

impl RunObserver for Watch {
    fn command_applied(&mut self, world: &World, command: &TimedCommand) {
        self.recorder.record_command(world, command);
    }

    fn stepped(&mut self, world: &World) {
        self.recorder.record_step(world);
        if world.physics.step_count().is_multiple_of(8) {
            // Frame k (from 0) is the state at k / 120 s.
            let frames = self.frames_on_disk();
            let reached_s = frames.saturating_sub(1) as f64 / 120.0;
            self.worst_lag_s = self.worst_lag_s.max(world.time_s() - reached_s);
            self.checks += 1;
        }
    }
}

#[test]
fn the_take_on_disk_lags_the_simulation_by_at_most_the_flush_interval() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/default.ron");
    let scene = Scene::load(&file).unwrap();
    let options = RunOptions::default();
    let sources = open_scene_sources(&scene, &options).unwrap();
    let setup = TakeSetup::for_run(&file, &options, 3.0, &sources).unwrap();
    let mut world = World::from_scene_with_sources(&scene, &options, sources).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("take");
    let recorder = TakeRecorder::create(&dir, &setup, &world).unwrap();
    let mut watch = Watch {
        recorder,
        bvh: dir.join("actor.bvh"),
        worst_lag_s: 0.0,
        checks: 0,
    };
    let report = Run::for_seconds(3.0).observer(&mut watch).on(&mut world);
    assert!(watch.checks > 100);
    // One flush interval, plus the frame and step in flight.
    let bound = FLUSH_SIM_S + 1.0 / 120.0 + world.dt_s();
    assert!(
        watch.worst_lag_s <= bound,
        "{} s behind (bound {bound} s)",
        watch.worst_lag_s
    );
    let summary = watch.recorder.finish(&report).unwrap();
    assert_eq!(summary.frames, [361]);
    assert!(summary.flushes >= 6, "{} flushes in 3 s", summary.flushes);
}
