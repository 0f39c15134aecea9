//! No heap allocation per step in steady state: a counting global allocator around the system
//! one counts every allocation while the KD controller steps, and per part of the default
//! scene's whole step (everything but rapier's own step must allocate nothing).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

#[expect(
    unsafe_code,
    reason = "a GlobalAlloc impl is unsafe by definition; it only counts and forwards to System"
)]
// SAFETY: every call is forwarded unchanged to the system allocator.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

const STEPS: u64 = 480;

/// The counter is global: tests that count hold this lock so that they don't run at once.
static COUNTING: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn allocations_during(mut step: impl FnMut()) -> u64 {
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for _ in 0..STEPS {
        step();
    }
    ALLOCATIONS.load(Ordering::Relaxed) - before
}

// The KD controller step (state read-out, outboard inertia, u_K, u_D) of a standing character
// allocates nothing once warm. The rapier step itself still allocates (its modified-body set,
// joint candidates and island solver sync are rebuilt each step), so the whole step is not
// asserted here; BENCHMARKS.md has the measured counts.
#[test]
fn kd_controller_step_allocates_nothing() {
    let _counting = COUNTING
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let mut standing = kdcap_bench::StandingCharacter::new(0.0).unwrap();
    let allocations = allocations_during(|| {
        assert_eq!(standing.controller_step().non_finite_outputs, 0);
        standing.clear_forces();
    });
    println!("KD controller: {allocations} allocations over {STEPS} steps");
    assert_eq!(
        allocations, 0,
        "the KD controller allocated in steady state"
    );
    // Still a real controller: the character stands on it.
    for _ in 0..STEPS {
        standing.full_step();
    }
    assert!(standing.pelvis_height_m() > 0.7, "the character fell");
}

/// Allocations per part of the default scene's whole step over [`STEPS`] steps (control:
/// sources, targets, KD controller, objects; rapier's step with the joint friction before
/// it; observe: metrics, contacts, balance), and the number of steps whose control part
/// allocated.
fn scene_step_allocations(fixture: &mut kdcap_bench::SceneFixture) -> ([u64; 3], u64) {
    let mut parts = [0_u64; 3];
    let mut allocating_control_steps = 0;
    for _ in 0..STEPS {
        let mut marks = [0_u64; 2];
        let mut calls = 0;
        let start = ALLOCATIONS.load(Ordering::Relaxed);
        fixture.world.step_timed(&mut || {
            // Called before the control part, before the physics step and after it.
            if calls > 0 {
                marks[calls - 1] = ALLOCATIONS.load(Ordering::Relaxed);
            }
            calls += 1;
            0.0
        });
        let end = ALLOCATIONS.load(Ordering::Relaxed);
        parts[0] += marks[0] - start;
        parts[1] += marks[1] - marks[0];
        parts[2] += end - marks[1];
        allocating_control_steps += u64::from(marks[0] > start);
    }
    (parts, allocating_control_steps)
}

// The default scene's step: outside rapier, nothing allocates in steady state. Sources fill the
// reused samples of their `SampleBuffer` in place (the stand-in performer solves each 120 Hz
// pose into a reused one; conditioning copies into its own), targets and the controller reuse
// their buffers, and the report's run-long figures are fixed-size (medians from histograms).
// The run is deterministic, so these counts are too. rapier's own step allocates every step
// (its modified-body set is taken and regrown, the island solver and step bookkeeping
// allocate): printed, not asserted (BENCHMARKS.md has the counts).
#[test]
fn scene_step_allocates_nothing_outside_rapier() {
    let _counting = COUNTING
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scene = kdcap_scene::Scene::load(&root.join("scenes/default.ron"))
        .expect("the default scene loads");
    let mut fixture = kdcap_bench::SceneFixture::new(&scene, 1).expect("the default scene builds");
    // Warm-up: buffers grow to their steady-state sizes.
    for _ in 0..3 {
        scene_step_allocations(&mut fixture);
    }
    let ([control, physics, observe], allocating) = scene_step_allocations(&mut fixture);
    println!(
        "default scene, {STEPS} steps: control {control} (in {allocating} steps), rapier step {physics}, observe {observe} allocations"
    );
    // 120 samples arrived in these 480 steps, each solved by the stand-in performer and
    // conditioned.
    assert_eq!(
        (control, allocating),
        (0, 0),
        "the control part (sources, targets, controller) allocated in {allocating} of {STEPS} steps"
    );
    assert_eq!(
        observe, 0,
        "the observe part (metrics, contacts, balance, watchdog) allocated in {STEPS} steps"
    );
}
