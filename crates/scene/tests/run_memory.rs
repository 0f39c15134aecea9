//! A run's memory does not depend on its length: a counting global allocator measures the
//! heap a run holds after its first step, for a run of a second and for one of a day (the
//! longest `--seconds`); the runner used to reserve two `f64` per step up front (a run of
//! 1e7 s asked for 38 GB and aborted).

#![expect(clippy::unwrap_used, reason = "tests panic on broken fixtures")]

use std::alloc::{GlobalAlloc, Layout, System};
use std::path::Path;
use std::sync::atomic::{AtomicI64, Ordering};

use kdcap_scene::{Run, RunObserver, RunOptions, Scene, World, limits};

struct Counting;

static LIVE_BYTES: AtomicI64 = AtomicI64::new(0);

#[expect(
    unsafe_code,
    reason = "a GlobalAlloc impl is unsafe by definition; it only counts and forwards to System"
)]
// SAFETY: every call is forwarded unchanged to the system allocator.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LIVE_BYTES.fetch_add(layout.size() as i64, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE_BYTES.fetch_sub(layout.size() as i64, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LIVE_BYTES.fetch_add(new_size as i64 - layout.size() as i64, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Stops the run after its first step (by unwinding, without the panic hook), noting the heap
/// then.
struct FirstStep {
    live_bytes: Option<i64>,
}

struct Stop;

impl RunObserver for FirstStep {
    fn stepped(&mut self, _world: &World) {
        self.live_bytes = Some(LIVE_BYTES.load(Ordering::Relaxed));
        std::panic::resume_unwind(Box::new(Stop));
    }
}

/// The heap the run of `seconds` holds after its first step, above what it held before.
fn held_after_the_first_step(scene: &Scene, seconds: f64) -> i64 {
    let mut world = World::from_scene(scene, &RunOptions::default()).unwrap();
    let mut observer = FirstStep { live_bytes: None };
    let before = LIVE_BYTES.load(Ordering::Relaxed);
    let stopped = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        Run::for_seconds(seconds)
            .observer(&mut observer)
            .on(&mut world)
    }));
    assert!(stopped.is_err(), "the observer stops the run");
    observer.live_bytes.unwrap() - before
}

#[test]
fn a_day_long_run_holds_what_a_second_long_one_does() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scene = Scene::load(&root.join("scenes/default.ron")).unwrap();
    let second = held_after_the_first_step(&scene, 1.0);
    let day = held_after_the_first_step(&scene, limits::RUN_S.max);
    println!("held after the first step: {second} B (1 s), {day} B (a day)");
    // 41 million steps: reserving per step held 664 MB more. The first step's own heap
    // varies by about a kilobyte from run to run (rapier's hash sets).
    assert!(
        (day - second).abs() < 64 * 1024,
        "a day's run holds {day} B, a second's {second} B"
    );
}
