//! The server's simulation thread: steps the world in real time (paced on the wall clock) and
//! sends every client the state every few steps.

use std::collections::VecDeque;
use std::sync::Arc;
use std::time::{Duration, Instant};

use kdcap_scene::{Report, Run, RunObserver, World};

use crate::datagram::{MAX_OBJECTS_PER_DATAGRAM, ObjectsDatagram, SegmentPose, StateDatagram};
use crate::report::StepHash;
use crate::server::remote::Rebuilds;
use crate::server::session::{Shared, lock};

/// The most the simulation catches up after falling behind the wall clock, seconds; beyond
/// that it lets the time go (runs slower than real time) rather than racing.
const MAX_CATCH_UP_S: f64 = 0.1;
/// States remembered for the report.
pub(crate) const RECENT_STATES: usize = 512;

/// What the simulation thread hands back.
pub(crate) struct SimOutcome {
    pub(crate) report: Report,
    pub(crate) states_sent: u64,
    pub(crate) state_send_errors: u64,
    pub(crate) recent_states: VecDeque<StepHash>,
    pub(crate) last_step_hash: (u64, u64),
    pub(crate) lag_s: f64,
}

/// Runs `world` in real time for `seconds` of simulated time through the scene's runner,
/// sending the state every few steps.
pub(crate) fn run_simulation(
    mut world: World,
    rebuilds: Rebuilds,
    shared: &Arc<Shared>,
    seconds: f64,
) -> SimOutcome {
    let mut pacer = RealTime {
        shared,
        rebuilds,
        every: u64::from(shared.state_every_steps.max(1)),
        dt_s: world.dt_s(),
        start: Instant::now(),
        dropped_s: 0.0,
        steps: 0,
        broadcaster: Broadcaster::default(),
    };
    let report = Run::for_seconds(seconds)
        .observer(&mut pacer)
        .on(&mut world);
    SimOutcome {
        last_step_hash: (pacer.steps, world.physics.state_hash()),
        report,
        states_sent: pacer.broadcaster.sent,
        state_send_errors: pacer.broadcaster.errors,
        recent_states: pacer.broadcaster.recent,
        lag_s: pacer.dropped_s,
    }
}

/// Paces the runner on the wall clock and broadcasts the state.
struct RealTime<'a> {
    shared: &'a Shared,
    /// Characters to rebuild on joining clients' skeletons.
    rebuilds: Rebuilds,
    every: u64,
    dt_s: f64,
    start: Instant,
    /// Wall-clock seconds let go while behind.
    dropped_s: f64,
    steps: u64,
    broadcaster: Broadcaster,
}

impl RunObserver for RealTime<'_> {
    fn between_steps(&mut self, world: &mut World) {
        self.rebuilds.apply(world, &self.shared.remote);
    }

    fn stepped(&mut self, world: &World) {
        self.steps += 1;
        if self.steps.is_multiple_of(self.every) {
            self.broadcaster.send(world, self.shared, self.steps);
        }
        // The next step is due when the wall clock reaches the time this one ended at.
        let due_s = self.steps as f64 * self.dt_s;
        let wall_s = self.start.elapsed().as_secs_f64() - self.dropped_s;
        if due_s > wall_s {
            std::thread::sleep(Duration::from_secs_f64(due_s - wall_s));
        } else if wall_s - due_s > MAX_CATCH_UP_S {
            self.dropped_s += wall_s - due_s - MAX_CATCH_UP_S;
        }
    }
}

/// Encodes and sends the state and objects datagrams; reuses its buffers.
#[derive(Default)]
struct Broadcaster {
    datagram: StateDatagram,
    objects: ObjectsDatagram,
    bytes: Vec<u8>,
    connections: Vec<quinn::Connection>,
    sent: u64,
    errors: u64,
    recent: VecDeque<StepHash>,
}

impl Broadcaster {
    fn send(&mut self, world: &World, shared: &Shared, step: u64) {
        self.connections.clear();
        for slot in &shared.slots {
            if let Some(holder) = lock(&slot.holder).as_ref() {
                self.connections.push(holder.connection.clone());
            }
        }
        let hash = world.physics.state_hash();
        if self.recent.len() == RECENT_STATES {
            self.recent.pop_front();
        }
        self.recent.push_back(StepHash {
            step,
            state_hash: format!("{hash:016x}"),
        });
        if self.connections.is_empty() {
            return;
        }
        self.datagram.step = step;
        self.datagram.time_s = world.time_s();
        self.datagram.state_hash = hash;
        for (index, character) in world.characters.iter().enumerate() {
            self.datagram.character = index as u16;
            self.datagram.segments.clear();
            self.datagram
                .segments
                .extend(character.state().segments.iter().map(|s| SegmentPose {
                    origin_m: s.origin_m,
                    rotation: s.rotation,
                }));
            let encoded = self.datagram.encode_into(&mut self.bytes);
            self.broadcast(encoded.is_ok());
        }
        self.send_objects(world, step, hash);
    }

    /// The objects' poses, `MAX_OBJECTS_PER_DATAGRAM` to a datagram (none for a scene
    /// without objects). The server checked at bind that the scene's objects fit `u16`.
    fn send_objects(&mut self, world: &World, step: u64, hash: u64) {
        let total = u16::try_from(world.objects.len()).unwrap_or(u16::MAX);
        self.objects.step = step;
        self.objects.time_s = world.time_s();
        self.objects.state_hash = hash;
        self.objects.total = total;
        self.objects.first = 0;
        self.objects.poses.clear();
        for object in world.objects.iter().take(usize::from(total)) {
            let (origin_m, rotation) = object.pose(&world.physics);
            self.objects.poses.push(SegmentPose { origin_m, rotation });
            if self.objects.poses.len() == MAX_OBJECTS_PER_DATAGRAM {
                self.flush_objects();
            }
        }
        if !self.objects.poses.is_empty() {
            self.flush_objects();
        }
    }

    /// Sends the gathered run of object poses and starts the next run behind it.
    fn flush_objects(&mut self) {
        let encoded = self.objects.encode_into(&mut self.bytes);
        self.broadcast(encoded.is_ok());
        self.objects.first = self
            .objects
            .first
            .saturating_add(self.objects.poses.len() as u16);
        self.objects.poses.clear();
    }

    /// Sends the encoded bytes to every connection (`encoded`: whether they were encoded;
    /// if not, every send counts as an error).
    fn broadcast(&mut self, encoded: bool) {
        if !encoded {
            self.errors += self.connections.len() as u64;
            return;
        }
        let bytes = bytes::Bytes::copy_from_slice(&self.bytes);
        for connection in &self.connections {
            match connection.send_datagram(bytes.clone()) {
                Ok(()) => self.sent += 1,
                Err(err) => {
                    self.errors += 1;
                    tracing::debug!(%err, "state datagram not sent");
                }
            }
        }
    }
}
