//! The simulation thread: owns the world, steps it at a fixed rate in real time, applies the
//! UI's commands before the next step and publishes a snapshot after every step.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, Sender};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use kdcap_scene::StepTiming;

use super::command::{SimCommand, TimedCommand};
use super::latency::{LatencySummary, LatencyWindow};
use super::pacer::Pacer;
use super::plot_history::SharedPlots;
use super::priority;
use super::snapshot::{Snapshot, SnapshotSlot};

/// A simulation the thread can run: the scene's world behind the operator's commands.
pub trait SimWorld: Send + 'static {
    /// The fixed physics step, seconds.
    fn dt_s(&self) -> f64;
    /// Simulated time now, seconds.
    fn sim_time_s(&self) -> f64;
    /// Runs one step. Sources are polled at the world's simulated time: the thread's pacing
    /// keeps that in step with the wall clock, so nothing here reads the session clock.
    fn step(&mut self) -> StepTiming;
    /// Applies one operator command; the error says why it was refused.
    fn apply(&mut self, command: &SimCommand) -> Result<(), String>;
    /// Writes the world's state into `out` (everything but `out.stats`' timing and latency
    /// fields, which the thread owns), with `out.newest_capture_s` in *simulated* time (the
    /// thread converts it to the session clock). Reuses `out`'s allocations where it can.
    fn fill_snapshot(&self, out: &mut Snapshot);
}

/// How the thread runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Most steps run back to back to catch up after a stall; beyond it simulated time slips.
    pub max_catch_up: u32,
    /// Ask the OS to run the simulation thread ahead of the UI and renderer threads (see
    /// [`super::priority`]); where that is not permitted the thread runs at normal priority.
    pub raise_priority: bool,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            max_catch_up: 16,
            raise_priority: true,
        }
    }
}

/// The UI's side of a running simulation thread. Dropping it stops and joins the thread.
#[derive(Debug)]
pub struct SimHandle {
    slot: Arc<SnapshotSlot>,
    plots: SharedPlots,
    commands: Sender<SimCommand>,
    stop: Arc<AtomicBool>,
    clock_start: Instant,
    thread: Option<JoinHandle<Vec<TimedCommand>>>,
}

impl SimHandle {
    /// Starts a thread named `kdcap-sim` that owns `world` and runs it in real time.
    pub fn spawn<W: SimWorld>(world: W, options: SimOptions) -> std::io::Result<Self> {
        let clock_start = Instant::now();
        let mut first = Snapshot::default();
        world.fill_snapshot(&mut first);
        first.stats.dt_s = world.dt_s();
        let slot = Arc::new(SnapshotSlot::new(first));
        let (commands, receiver) = mpsc::channel();
        let stop = Arc::new(AtomicBool::new(false));
        let plots = SharedPlots::default();
        let runner = Runner {
            world,
            slot: Arc::clone(&slot),
            plots: Arc::clone(&plots),
            receiver,
            stop: Arc::clone(&stop),
            clock_start,
            options,
        };
        let thread = std::thread::Builder::new()
            .name("kdcap-sim".to_owned())
            .spawn(move || runner.run())?;
        Ok(Self {
            slot,
            plots,
            commands,
            stop,
            clock_start,
            thread: Some(thread),
        })
    }

    /// The newest published snapshot.
    pub fn latest(&self) -> Arc<Snapshot> {
        self.slot.latest()
    }

    /// The live plots' history, recorded on the simulation thread.
    pub fn plots(&self) -> SharedPlots {
        Arc::clone(&self.plots)
    }

    /// The slot snapshots are published through, for readers on other threads or windows.
    pub fn snapshots(&self) -> Arc<SnapshotSlot> {
        Arc::clone(&self.slot)
    }

    /// Queues a command for the next step. Returns false if the simulation thread has ended.
    pub fn send(&self, command: SimCommand) -> bool {
        self.commands.send(command).is_ok()
    }

    /// A sender for commands, for code that only issues commands.
    pub fn sender(&self) -> Sender<SimCommand> {
        self.commands.clone()
    }

    /// The session clock now: seconds since the simulation thread started (the clock sample
    /// capture times and `Snapshot::published_at_s` are in).
    pub fn session_now_s(&self) -> f64 {
        self.clock_start.elapsed().as_secs_f64()
    }

    /// Stops the thread and returns every command it applied, in order, with its simulation time.
    pub fn stop(mut self) -> Vec<TimedCommand> {
        self.stop_and_join()
    }

    fn stop_and_join(&mut self) -> Vec<TimedCommand> {
        self.stop.store(true, Ordering::Relaxed);
        self.thread
            .take()
            .and_then(|t| t.join().ok())
            .unwrap_or_default()
    }
}

impl Drop for SimHandle {
    fn drop(&mut self) {
        self.stop_and_join();
    }
}

/// Latency percentiles are recomputed every this many steps (sorting the window every step
/// would cost more than the step).
const LATENCY_SUMMARY_EVERY: u64 = 64;

struct Runner<W> {
    world: W,
    slot: Arc<SnapshotSlot>,
    plots: SharedPlots,
    receiver: Receiver<SimCommand>,
    stop: Arc<AtomicBool>,
    clock_start: Instant,
    options: SimOptions,
}

impl<W: SimWorld> Runner<W> {
    fn now_s(&self) -> f64 {
        self.clock_start.elapsed().as_secs_f64()
    }

    fn run(mut self) -> Vec<TimedCommand> {
        let sim_priority = if self.options.raise_priority {
            priority::raise_current_thread()
        } else {
            priority::Priority::Normal("not asked to raise it".to_owned())
        };
        tracing::info!("simulation thread priority: {sim_priority}");
        let sim_priority = sim_priority.to_string();
        let dt = self.world.dt_s();
        let mut pacer = Pacer::new(dt, self.options.max_catch_up, self.now_s());
        let mut log = Vec::new();
        let mut spare: Option<Arc<Snapshot>> = None;
        let mut latency = LatencyWindow::new(2048);
        let mut steps: u64 = 0;
        let mut commands_applied: u64 = 0;
        let mut last_error: Option<String> = None;
        let mut last_capture: Option<f64> = None;
        let mut rate = RateMeter::new(self.now_s());
        let mut summary = LatencySummary::default();
        let mut overloaded = false;
        while !self.stop.load(Ordering::Relaxed) {
            if std::mem::take(&mut overloaded) {
                std::thread::sleep(Duration::from_millis(1));
            }
            let due = pacer.due(self.now_s());
            if due == 0 {
                let wait = pacer.next_due_s() - self.now_s();
                if wait > 0.0 {
                    std::thread::sleep(Duration::from_secs_f64(wait.min(0.01)));
                }
                continue;
            }
            if due >= self.options.max_catch_up.max(1) {
                // Behind by a whole catch-up batch: the machine cannot keep up. Leave the CPU
                // to the UI for a moment after this batch (the thread may run real-time), and
                // let simulated time slip instead.
                overloaded = true;
            }
            for _ in 0..due {
                while let Ok(command) = self.receiver.try_recv() {
                    match self.world.apply(&command) {
                        Ok(()) => commands_applied += 1,
                        Err(why) => last_error = Some(why),
                    }
                    log.push(TimedCommand {
                        sim_time_s: self.world.sim_time_s(),
                        step: steps,
                        command,
                    });
                }
                let timing = self.world.step();
                steps += 1;
                pacer.ran(1);
                // Reuse the snapshot published two steps ago; cloned only if the UI still
                // holds it.
                let mut next = spare.take().unwrap_or_default();
                let snap = Arc::make_mut(&mut next);
                self.world.fill_snapshot(snap);
                let now = self.now_s();
                // The world reports capture times in simulated time; the simulated instant
                // `t` was due on the session clock at `t + (scheduled - sim_time)`.
                let sim_to_session = pacer.scheduled_s() - self.world.sim_time_s();
                snap.newest_capture_s = snap.newest_capture_s.map(|c| c + sim_to_session);
                if let Some(capture) = snap.newest_capture_s
                    && last_capture != Some(capture)
                {
                    latency.push(now - capture);
                    last_capture = Some(capture);
                }
                if steps % LATENCY_SUMMARY_EVERY == 1 {
                    summary = latency.summary();
                }
                let stats = &mut snap.stats;
                stats.steps = steps;
                stats.dt_s = dt;
                stats.rate_hz = rate.tick(now);
                stats.controller_us = timing.controller_us;
                stats.physics_us = timing.physics_us;
                stats.slipped_s = pacer.slipped_s();
                stats.capture_to_publish_p50_s = summary.p50_s;
                stats.capture_to_publish_p99_s = summary.p99_s;
                stats.commands_applied = commands_applied;
                stats.last_command_error.clone_from(&last_error);
                stats.sim_priority.clone_from(&sim_priority);
                snap.published_at_s = now;
                self.plots
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner)
                    .record(snap);
                spare = Some(self.slot.publish(next));
            }
        }
        log
    }
}

/// Steps per second over windows of one second.
struct RateMeter {
    window_start_s: f64,
    count: u32,
    rate_hz: f64,
}

impl RateMeter {
    fn new(now_s: f64) -> Self {
        Self {
            window_start_s: now_s,
            count: 0,
            rate_hz: 0.0,
        }
    }

    fn tick(&mut self, now_s: f64) -> f64 {
        self.count += 1;
        let span = now_s - self.window_start_s;
        if span >= 1.0 {
            self.rate_hz = f64::from(self.count) / span;
            self.count = 0;
            self.window_start_s = now_s;
        }
        self.rate_hz
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{CharacterView, TransportCommand};

    /// Stands in for the world in tests of the thread's own contract (pacing, commands,
    /// publishing); the real world is exercised by the GUI tests.
    struct StepCounter {
        steps: u64,
        dt: f64,
        applied: Vec<(u64, SimCommand)>,
    }

    impl SimWorld for StepCounter {
        fn dt_s(&self) -> f64 {
            self.dt
        }
        fn sim_time_s(&self) -> f64 {
            self.steps as f64 * self.dt
        }
        fn step(&mut self) -> StepTiming {
            self.steps += 1;
            StepTiming::default()
        }
        fn apply(&mut self, command: &SimCommand) -> Result<(), String> {
            if matches!(
                command,
                SimCommand::Transport {
                    command: TransportCommand::SetSpeed(s),
                    ..
                } if *s <= 0.0
            ) {
                return Err("speed must be > 0".to_owned());
            }
            self.applied.push((self.steps, command.clone()));
            Ok(())
        }
        fn fill_snapshot(&self, out: &mut Snapshot) {
            out.sim_time_s = self.sim_time_s();
            out.characters.clear();
            out.characters.push(CharacterView {
                name: format!("applied {}", self.applied.len()),
                ..CharacterView::default()
            });
        }
    }

    fn wait_until(handle: &SimHandle, what: impl Fn(&Snapshot) -> bool) -> Arc<Snapshot> {
        let deadline = Instant::now() + Duration::from_secs(10);
        loop {
            let snap = handle.latest();
            if what(&snap) {
                return snap;
            }
            assert!(
                Instant::now() < deadline,
                "timed out waiting for the simulation"
            );
            std::thread::sleep(Duration::from_millis(2));
        }
    }

    #[test]
    fn steps_while_the_reader_holds_a_snapshot_and_logs_commands_in_sim_time() {
        let world = StepCounter {
            steps: 0,
            dt: 1.0 / 480.0,
            applied: Vec::new(),
        };
        let handle = SimHandle::spawn(world, SimOptions::default()).unwrap();
        let held = handle.latest();
        let snap = wait_until(&handle, |s| s.stats.steps >= 20);
        assert!(snap.sim_time_s > held.sim_time_s);
        // Every published step is a step the world ran: none skipped.
        assert!((snap.sim_time_s - snap.stats.steps as f64 / 480.0).abs() < 1e-9);
        assert!(handle.send(SimCommand::scene(
            "actor",
            kdcap_scene::Command::Kinematic(false)
        )));
        assert!(handle.send(SimCommand::Transport {
            source: 0,
            command: TransportCommand::SetSpeed(-1.0),
        }));
        let snap = wait_until(&handle, |s| s.stats.last_command_error.is_some());
        assert_eq!(snap.characters[0].name, "applied 1");
        assert_eq!(snap.stats.commands_applied, 1);
        let log = handle.stop();
        assert_eq!(log.len(), 2);
        assert!((log[0].sim_time_s - log[0].step as f64 / 480.0).abs() < 1e-9);
        assert!(log[0].step >= 20 && log[1].step >= log[0].step);
    }
}
