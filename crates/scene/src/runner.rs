//! The headless runner: steps a scene for a given simulated time and reports on it. Driven by
//! simulation time alone; the wall clock is only read to measure, so runs are deterministic.

use kdcap_mocap::monotonic_now_s;

use crate::binned_median::BinnedMedian;
use crate::{CommandList, Report, RunOptions, Scene, SceneError, TimedCommand, World};

/// Builds `scene` with `options` and runs it headless for `options.seconds` (else the
/// longest source), without commands.
pub fn run_headless(scene: &Scene, options: &RunOptions) -> Result<Report, SceneError> {
    let mut world = World::from_scene(scene, options)?;
    let seconds = options.seconds.unwrap_or_else(|| world.longest_source_s());
    Ok(Run::for_seconds(seconds).on(&mut world))
}

/// The world a headless run of `scene` with `commands` starts from (the commands checked
/// against it) and the run's length: `options.seconds`, else the longest source.
pub fn prepare_headless(
    scene: &Scene,
    options: &RunOptions,
    commands: &CommandList,
) -> Result<(World, f64), SceneError> {
    let world = World::from_scene(scene, options)?;
    commands.check(&world)?;
    let seconds = options.seconds.unwrap_or_else(|| world.longest_source_s());
    Ok((world, seconds))
}

/// One run of a world: how long, which timed commands, who watches it, whether it follows
/// the wall clock. The one way every caller steps a world for a stretch of time:
///
/// ```no_run
/// # fn f(world: &mut kdcap_scene::World, commands: &kdcap_scene::CommandList) {
/// use kdcap_scene::Run;
/// let report = Run::for_seconds(2.0).commands(commands).on(world);
/// # }
/// ```
pub struct Run<'a> {
    /// Simulated seconds (rounded to whole steps).
    pub seconds: f64,
    /// Applied in order, each at the first step boundary at or after its time.
    pub commands: &'a [TimedCommand],
    /// Told of every applied command and every step; may edit the world between steps.
    pub observer: Option<&'a mut dyn RunObserver>,
    /// Whether each step waits for the wall clock to reach its simulated time (a run with a
    /// live source, see [`WallClockPaced`]).
    pub paced: bool,
}

impl<'a> Run<'a> {
    /// A run of `seconds` without commands or observer, as fast as it goes.
    pub fn for_seconds(seconds: f64) -> Self {
        Self {
            seconds,
            commands: &[],
            observer: None,
            paced: false,
        }
    }

    /// The same run applying `commands`.
    #[must_use]
    pub fn commands(self, commands: &'a CommandList) -> Self {
        Self {
            commands: &commands.commands,
            ..self
        }
    }

    /// The same run told to `observer`.
    #[must_use]
    pub fn observer(self, observer: &'a mut dyn RunObserver) -> Self {
        Self {
            observer: Some(observer),
            ..self
        }
    }

    /// The same run, paced to the wall clock when `paced`.
    #[must_use]
    pub fn paced(self, paced: bool) -> Self {
        Self { paced, ..self }
    }

    /// Steps `world` through the run and reports on it.
    pub fn on(self, world: &mut World) -> Report {
        let mut nothing = ();
        let observer: &mut dyn RunObserver = match self.observer {
            Some(o) => o,
            None => &mut nothing,
        };
        if self.paced {
            run_observed(
                world,
                self.seconds,
                self.commands,
                &mut WallClockPaced::new(observer),
            )
        } else {
            run_observed(world, self.seconds, self.commands, observer)
        }
    }
}

/// Sees a run as it happens (a take recorder): every command as it is applied and the world
/// after every step. Both default to doing nothing.
pub trait RunObserver {
    /// `command` was just applied to `world`, at the step boundary at `world.time_s()`.
    fn command_applied(&mut self, world: &World, command: &TimedCommand) {
        let _ = (world, command);
    }

    /// `world` has just taken a step ([`crate::DrivenCharacter::last_poll`] is that step's).
    fn stepped(&mut self, world: &World) {
        let _ = world;
    }

    /// At each step boundary, before the step: the observer may change `world` (a server
    /// rebuilding a joining actor's character on their skeleton).
    fn between_steps(&mut self, world: &mut World) {
        let _ = world;
    }
}

/// The observer that observes nothing.
impl RunObserver for () {}

/// `inner`, with each step held until the wall clock has reached its simulation time (since
/// the pacer was made): how a run with a live source ([`crate::RunOptions::has_live_source`])
/// follows the wall clock headless, as its receivers stamp samples on arrival.
pub struct WallClockPaced<'a> {
    inner: &'a mut dyn RunObserver,
    start: std::time::Instant,
}

impl<'a> WallClockPaced<'a> {
    /// Paces `inner`'s run from now on.
    pub fn new(inner: &'a mut dyn RunObserver) -> Self {
        Self {
            inner,
            start: std::time::Instant::now(),
        }
    }
}

impl RunObserver for WallClockPaced<'_> {
    fn command_applied(&mut self, world: &World, command: &TimedCommand) {
        self.inner.command_applied(world, command);
    }

    fn between_steps(&mut self, world: &mut World) {
        self.inner.between_steps(world);
    }

    fn stepped(&mut self, world: &World) {
        self.inner.stepped(world);
        let due = std::time::Duration::from_secs_f64(world.time_s().max(0.0));
        if let Some(wait) = due.checked_sub(self.start.elapsed()) {
            std::thread::sleep(wait);
        }
    }
}

/// The one command loop: `commands` applied with half a step of tolerance, `observer` told.
fn run_observed(
    world: &mut World,
    seconds: f64,
    commands: &[TimedCommand],
    observer: &mut dyn RunObserver,
) -> Report {
    let mut pending = commands.iter().peekable();
    let dt = world.dt_s();
    let steps = (seconds / dt).round().max(0.0) as u64;
    let mut times = StepTimes::new();
    let mut clock = monotonic_now_s;
    let start = monotonic_now_s();
    for _ in 0..steps {
        // Half a step of tolerance: a command at t applies at the boundary nearest to t.
        while let Some(c) = pending.next_if(|c| c.at_s <= world.time_s() + 0.5 * dt) {
            world.apply_command(c);
            observer.command_applied(world, c);
        }
        observer.between_steps(world);
        let timing = world.step_timed(&mut clock);
        times.push(timing.controller_us, timing.physics_us);
        observer.stepped(world);
    }
    let wall_seconds = monotonic_now_s() - start;
    world_report(world, steps, wall_seconds, &times)
}

/// The median of a run's step times (microseconds) in fixed memory, so a run's memory does
/// not depend on its length: a histogram of their logarithms from 0.01 µs to 1 s, exact to
/// 0.03 % of the value.
struct StepTimeMedian(BinnedMedian);

impl StepTimeMedian {
    const LOW_US: f64 = 1e-2;
    const HIGH_US: f64 = 1e6;
    const BINS: usize = 40_000;

    fn new() -> Self {
        Self(BinnedMedian::new(
            Self::LOW_US.ln(),
            Self::HIGH_US.ln(),
            Self::BINS,
        ))
    }

    fn push(&mut self, us: f64) {
        self.0.push(us.max(Self::LOW_US).ln());
    }

    /// The median, microseconds; 0 with no steps.
    fn median(&self) -> f64 {
        if self.0.is_empty() {
            0.0
        } else {
            self.0.median().exp()
        }
    }
}

/// The controller and physics times of a run's steps, kept for their medians in fixed memory
/// (a run of hours holds as much as a run of a second). The GUI's takes keep them too.
pub struct StepTimes {
    controller_us: StepTimeMedian,
    physics_us: StepTimeMedian,
}

impl StepTimes {
    /// No steps yet.
    pub fn new() -> Self {
        Self {
            controller_us: StepTimeMedian::new(),
            physics_us: StepTimeMedian::new(),
        }
    }

    /// One step's controller and physics times, microseconds.
    pub fn push(&mut self, controller_us: f64, physics_us: f64) {
        self.controller_us.push(controller_us);
        self.physics_us.push(physics_us);
    }
}

impl Default for StepTimes {
    fn default() -> Self {
        Self::new()
    }
}

/// The report of `world` after `steps` steps that took `wall_seconds`, with the medians of the
/// steps' `times`. The GUI's takes end with this report too.
pub fn world_report(world: &World, steps: u64, wall_seconds: f64, times: &StepTimes) -> Report {
    let controller_us_median = times.controller_us.median();
    let physics_us_median = times.physics_us.median();
    let sim_seconds = steps as f64 * world.dt_s();
    Report {
        characters: world
            .characters
            .iter()
            .map(crate::DrivenCharacter::report)
            .collect(),
        sim_seconds,
        physics_dt: world.dt_s(),
        steps,
        wall_seconds,
        realtime_factor: if wall_seconds > 0.0 {
            sim_seconds / wall_seconds
        } else {
            0.0
        },
        controller_us_median,
        physics_us_median,
        state_hash: world.state_hash(),
        objects: world.objects.report(),
        object_refusals: world.objects.refusals().to_vec(),
    }
}
