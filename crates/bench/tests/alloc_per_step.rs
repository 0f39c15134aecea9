//! No heap allocation per controller step in steady state: a counting global allocator around
//! the system one counts every allocation while the KD controller steps.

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

fn allocations_during(mut step: impl FnMut()) -> u64 {
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for _ in 0..STEPS {
        step();
    }
    ALLOCATIONS.load(Ordering::Relaxed) - before
}

// The KD controller step (state read-out, outboard inertia, u_K, u_D) of a standing character
// allocates nothing once warm. The rapier step itself still allocates (about 19 times per step
// in rapier 0.36: its modified-body set, solver graph and island solver are rebuilt each step),
// so the whole step is not asserted here; BENCHMARKS.md has the measured counts.
#[test]
fn kd_controller_step_allocates_nothing() {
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
