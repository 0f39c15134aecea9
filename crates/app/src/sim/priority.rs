//! The simulation thread's scheduling priority: it runs a few tens of microseconds every
//! physics step and must start each step on time, while the UI (and, on a CPU renderer such as
//! Mesa's lavapipe, its raster threads) can use every core. Raising the simulation thread's
//! priority keeps a busy renderer from delaying steps; a slow frame then drops frames, never
//! steps.

/// The nice value asked for the simulation thread (Linux: −20 highest … 19 lowest).
pub const SIMULATION_NICE: i32 = -10;

/// Raises the calling thread's priority to [`SIMULATION_NICE`]. Needs `CAP_SYS_NICE` or an
/// `RLIMIT_NICE` that allows it; without, the error says so and the thread keeps its priority.
#[cfg(target_os = "linux")]
pub fn raise_current_thread() -> Result<(), String> {
    use rustix::process::setpriority_process;
    use rustix::thread::gettid;
    // On Linux the nice value is per thread: PRIO_PROCESS with a thread id sets that thread's.
    setpriority_process(Some(gettid()), SIMULATION_NICE).map_err(|e| {
        format!("cannot set the simulation thread's nice value to {SIMULATION_NICE}: {e}")
    })
}

/// Raises the calling thread's priority (not supported on this platform: always an error).
#[cfg(not(target_os = "linux"))]
pub fn raise_current_thread() -> Result<(), String> {
    Err("raising the simulation thread's priority is only done on Linux".to_owned())
}
