//! The simulation thread's scheduling priority: it runs a few tens of microseconds every
//! physics step and must start each step on time, while the UI (and, on a CPU renderer such as
//! Mesa's lavapipe, its raster threads) can use every core. Under the default time-sharing
//! scheduler a busy machine delays a waking thread by milliseconds; a real-time policy starts
//! it at once. A slow frame then drops frames, never steps.
//!
//! The thread asks for `SCHED_FIFO` at a low real-time priority first ([`SIMULATION_RT_PRIORITY`]:
//! it sleeps between steps, and the kernel's real-time throttling keeps a runaway step from
//! taking a whole core), then for nice [`SIMULATION_NICE`], and runs at normal priority where
//! neither is permitted (no `CAP_SYS_NICE`, no `RLIMIT_RTPRIO`/`RLIMIT_NICE`).

/// The real-time (`SCHED_FIFO`) priority asked for the simulation thread (1 lowest … 99).
pub const SIMULATION_RT_PRIORITY: i32 = 10;

/// The nice value asked for when real-time scheduling is not permitted (−20 highest … 19).
pub const SIMULATION_NICE: i32 = -10;

/// The priority the simulation thread got.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Priority {
    /// `SCHED_FIFO` at this priority.
    RealTime(i32),
    /// Time-sharing at this nice value.
    Nice(i32),
    /// Unchanged, and why.
    Normal(String),
}

impl std::fmt::Display for Priority {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::RealTime(p) => write!(f, "real-time (SCHED_FIFO {p})"),
            Self::Nice(n) => write!(f, "raised (nice {n})"),
            Self::Normal(why) => write!(f, "normal ({why})"),
        }
    }
}

/// Raises the calling thread's priority as far as permitted (see the module documentation).
#[cfg(target_os = "linux")]
pub fn raise_current_thread() -> Priority {
    use rustix::process::setpriority_process;
    use rustix::thread::gettid;
    let fifo = match set_fifo(SIMULATION_RT_PRIORITY) {
        Ok(()) => return Priority::RealTime(SIMULATION_RT_PRIORITY),
        Err(e) => e,
    };
    // On Linux the nice value is per thread: PRIO_PROCESS with a thread id sets that thread's.
    match setpriority_process(Some(gettid()), SIMULATION_NICE) {
        Ok(()) => Priority::Nice(SIMULATION_NICE),
        Err(nice) => Priority::Normal(format!(
            "SCHED_FIFO refused: {fifo}; nice {SIMULATION_NICE} refused: {nice}"
        )),
    }
}

/// Puts the calling thread under `SCHED_FIFO` at `priority` (threads it starts get the normal
/// policy back).
#[cfg(target_os = "linux")]
#[expect(
    unsafe_code,
    reason = "sched_setscheduler has no safe wrapper in our dependencies; the call only reads \
              a sched_param that outlives it"
)]
fn set_fifo(priority: i32) -> std::io::Result<()> {
    let param = libc::sched_param {
        sched_priority: priority,
    };
    // SAFETY: pid 0 names the calling thread; `param` is a valid sched_param for the call.
    let rc = unsafe {
        libc::sched_setscheduler(
            0,
            libc::SCHED_FIFO | libc::SCHED_RESET_ON_FORK,
            &raw const param,
        )
    };
    if rc == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

/// Raises the calling thread's priority (not done on this platform).
#[cfg(not(target_os = "linux"))]
pub fn raise_current_thread() -> Priority {
    Priority::Normal("raising the simulation thread's priority is only done on Linux".to_owned())
}
