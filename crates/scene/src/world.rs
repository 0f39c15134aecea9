//! The simulation world of a scene: the physics world and its driven characters, stepped at a
//! fixed dt on the simulation clock.

use std::path::PathBuf;

use glam::Vec3;
use kdcap_kd::{DampingMode, GainPreset, ServoMode};
use kdcap_physics::{PhysicsWorld, WorldSettings};

use crate::sources::{OpenedSource, open_source_with};
use crate::{DrivenCharacter, Scene, SceneError, SourceSpec};

/// Changes to a scene for one run (the `kdcap run` options).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunOptions {
    /// Clips that replace the sources of the scene's characters, in order (`kdcap run
    /// --clip`; with `sources`, they replace the sources of the characters after those).
    pub clips: Vec<PathBuf>,
    /// Sources that replace the sources of the scene's characters, in order (`kdcap run
    /// --source`); paths as given (not resolved against the scene folder).
    pub sources: Vec<SourceOverride>,
    /// Simulated seconds; `None`: one pass through the longest source.
    pub seconds: Option<f64>,
    /// A preset for every character in place of the scene's.
    pub preset: Option<GainPreset>,
    /// Gain overrides `kp=…,dp=…,kq=…,dq=…` on top of every character's gains.
    pub set: Option<String>,
    /// Physics step, seconds, in place of the scene's.
    pub dt_s: Option<f64>,
    /// Servo integration for every character.
    pub servo: Option<ServoMode>,
    /// Damping mode for every character.
    pub damping: Option<DampingMode>,
    /// Which asset paths the scene file may name (read where the scene is loaded:
    /// `kdcap run --allow-outside-paths`).
    pub path_rule: crate::PathRule,
    /// Where live UDP sources listen and whom they hear (default: loopback only;
    /// `kdcap run --bind/--allow-sender`).
    pub receivers: kdcap_mocap::ReceiverAccess,
}

/// A source given for one run in place of a character's scene source.
#[derive(Debug, Clone, PartialEq)]
pub enum SourceOverride {
    /// This source.
    Spec(SourceSpec),
    /// A kdcap UDP stream on this port, on the skeleton of the character's scene source (its
    /// `Clip` or `Udp` file): what the character is built on is what the stream must carry.
    UdpOnSceneSkeleton(u16),
}

impl SourceOverride {
    /// Whether it is a live stream (see [`SourceSpec::is_live`]).
    pub fn is_live(&self) -> bool {
        match self {
            Self::Spec(spec) => spec.is_live(),
            Self::UdpOnSceneSkeleton(_) => true,
        }
    }

    /// The source for character `index` of `scene`.
    fn spec_for(&self, scene: &Scene, index: usize) -> Result<SourceSpec, SceneError> {
        match self {
            Self::Spec(spec) => Ok(spec.clone()),
            Self::UdpOnSceneSkeleton(port) => match scene.resolved_source(index) {
                Some(SourceSpec::Clip(skeleton) | SourceSpec::Udp { skeleton, .. }) => {
                    Ok(SourceSpec::Udp {
                        port: *port,
                        skeleton,
                    })
                }
                _ => Err(SceneError::BadOption {
                    field: "--source".into(),
                    reason: format!(
                        "udp:{port} streams on the skeleton of character {index}'s scene source, which names no BVH file (a stand-in or VMC source): give the scene a Udp(port: …, skeleton: \"FILE.bvh\") source, or use vmc:{port}"
                    ),
                }),
            },
        }
    }
}

impl RunOptions {
    /// Whether a character of `scene` is driven by a live stream in this run (the run then
    /// follows the wall clock).
    pub fn has_live_source(&self, scene: &Scene) -> bool {
        (0..scene.characters.len()).any(|i| match self.sources.get(i) {
            Some(o) => o.is_live(),
            None if i < self.sources.len() + self.clips.len() => false,
            None => scene.characters[i].source.is_live(),
        })
    }

    /// Checks the run length and the physics step against [`crate::limits`]; the error names
    /// the flag (`--seconds: 1e7 is outside (0, 86400] s`).
    pub fn validate(&self) -> Result<(), SceneError> {
        let bad = |field: &'static str| {
            move |e: crate::limits::RangeError| SceneError::BadOption {
                field: field.to_owned(),
                reason: e.to_string(),
            }
        };
        if let Some(s) = self.seconds {
            crate::limits::RUN_S.check(s).map_err(bad("--seconds"))?;
        }
        if let Some(dt) = self.dt_s {
            crate::limits::PHYSICS_DT_S.check(dt).map_err(bad("--dt"))?;
        }
        Ok(())
    }
}

/// The simulation: physics world and characters, stepped on the simulation clock.
pub struct World {
    /// The physics world.
    pub physics: PhysicsWorld,
    /// The characters, in scene order.
    pub characters: Vec<DrivenCharacter>,
    /// Who owns each collider (ground, characters' segments, objects): register scene
    /// objects here to see them named in the contacts and to grasp them.
    pub registry: kdcap_contact::ColliderRegistry,
    /// The scene objects, in scene order (then as commands added them).
    pub objects: crate::objects::SceneObjects,
    pub(crate) scripted: crate::scripted::ScriptedCommands,
    external_forces: Vec<(usize, usize, Vec3)>,
    pushes: crate::push::Pushes,
    longest_source_s: f64,
    /// Per character, whether this step's control met a non-finite value (kept between the
    /// control and the observe parts of a step, reused so a step does not allocate).
    nan_met: Vec<bool>,
}

/// How long the two timed parts of one [`World::step_timed`] took, microseconds, by the
/// clock the caller gave.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepTiming {
    /// Sources, target conditioning, KD controller and the object drives.
    pub controller_us: f64,
    /// The joint friction and rapier's step.
    pub physics_us: f64,
}

impl std::fmt::Debug for World {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("World")
            .field("physics", &self.physics)
            .field("characters", &self.characters)
            .finish_non_exhaustive()
    }
}

impl World {
    /// Builds the scene with `options`: opens every source, builds every character on its
    /// source's skeleton, posed at the source's first sample.
    pub fn from_scene(scene: &Scene, options: &RunOptions) -> Result<Self, SceneError> {
        let sources = open_scene_sources(scene, options)?;
        Self::from_scene_with_sources(scene, options, sources)
    }

    /// [`World::from_scene`] with the characters' sources given, one per character in scene
    /// order (a take's recorded samples, say); `options.clips` is not read.
    pub fn from_scene_with_sources(
        scene: &Scene,
        options: &RunOptions,
        sources: Vec<OpenedSource>,
    ) -> Result<Self, SceneError> {
        options.validate()?;
        if sources.len() != scene.characters.len() {
            return Err(SceneError::BadOption {
                field: "sources".into(),
                reason: format!(
                    "{} sources given, the scene has {} characters",
                    sources.len(),
                    scene.characters.len()
                ),
            });
        }
        let dt = options.dt_s.unwrap_or(scene.physics_dt_s);
        let mut physics = PhysicsWorld::new(&WorldSettings {
            dt_s: dt as f32,
            ground_friction: Some(scene.ground.friction),
            ..WorldSettings::default()
        });
        let mut characters = Vec::with_capacity(scene.characters.len());
        let mut longest_source_s: f64 = 0.0;
        for (i, (spec, opened)) in scene.characters.iter().zip(sources).enumerate() {
            longest_source_s = longest_source_s.max(opened.duration_s);
            let name = spec.name.clone();
            let mut character =
                crate::rebuild::build_character(&mut physics, spec, i, options, opened, 0.0)?
                    .map_err(|_| SceneError::Character {
                        character: name,
                        reason: "its source gave no pose at time 0".into(),
                    })?;
            character.mesh = spec.mesh.as_ref().map(|m| scene.base_dir.join(m));
            characters.push(character);
        }
        let mut registry = kdcap_contact::ColliderRegistry::new(&physics);
        for (i, c) in characters.iter().enumerate() {
            registry.add_character(i, &c.character);
        }
        let objects =
            crate::objects::SceneObjects::build_scene(scene, &mut physics, &mut registry)?;
        let nan_met = Vec::with_capacity(characters.len());
        let mut world = Self {
            physics,
            characters,
            registry,
            objects,
            scripted: crate::scripted::ScriptedCommands::default(),
            external_forces: Vec::new(),
            pushes: crate::push::Pushes::default(),
            longest_source_s,
            nan_met,
        };
        world.scripted = crate::scripted::ScriptedCommands::checked(scene, &world)?;
        crate::target_frame::check(scene, &world)?;
        Ok(world)
    }

    /// Length of one pass through the longest source, seconds (the default run length).
    pub fn longest_source_s(&self) -> f64 {
        self.longest_source_s
    }

    /// Simulated time, seconds.
    pub fn time_s(&self) -> f64 {
        self.physics.time_s()
    }

    /// The physics step, seconds.
    pub fn dt_s(&self) -> f64 {
        f64::from(self.physics.dt_s())
    }

    /// The character called `name`.
    pub fn character(&self, name: &str) -> Option<&DrivenCharacter> {
        self.characters.iter().find(|c| c.name == name)
    }

    /// The character called `name`, mutably (to change its controller's settings).
    pub fn character_mut(&mut self, name: &str) -> Option<&mut DrivenCharacter> {
        self.characters.iter_mut().find(|c| c.name == name)
    }

    /// Adds an external force (world, newtons) at the centre of mass of `segment` of
    /// character `character` for the next step only.
    pub fn push(&mut self, character: usize, segment: usize, force_n: Vec3) {
        self.external_forces.push((character, segment, force_n));
    }

    /// The pushes acting in the coming step (`Push` commands), for the operator's arrows.
    pub fn pushes(&self) -> &[crate::push::ActivePush] {
        self.pushes.active()
    }

    /// Starts a `Push` command: `force_n` on `segment` of the character called `character`
    /// for `seconds`; an error says why it was refused.
    pub(crate) fn start_push(
        &mut self,
        character: &str,
        segment: &str,
        force_n: Vec3,
        seconds: f64,
    ) -> Result<(), crate::CommandError> {
        crate::push::validate(force_n, seconds).map_err(crate::CommandError::Invalid)?;
        let index = self
            .characters
            .iter()
            .position(|c| c.name == character)
            .ok_or_else(|| crate::CommandError::NoCharacter(character.to_owned()))?;
        let body = crate::controller_commands::segment_body(&self.characters[index], segment)?;
        let dt = self.dt_s();
        self.pushes.start(index, body, force_n, seconds, dt);
        Ok(())
    }

    /// One controller pass over all characters for the step ending at `now + dt`
    /// (targets from the sources polled at that time); returns per character whether a
    /// non-finite value was met.
    fn control(&mut self) {
        let t_next = self.time_s() + self.dt_s();
        self.nan_met.clear();
        self.update_target_frames();
        for c in &mut self.characters {
            let bad_sample = c.update_targets(t_next);
            let bad_output = c.control(&mut self.physics);
            self.nan_met.push(bad_sample || bad_output);
        }
        self.pushes.take_step(&mut self.external_forces);
        for (ci, segment, _) in &self.external_forces {
            // A push is an outside force the performance cannot know: it softens as a strike.
            if let Some(c) = self.characters.get_mut(*ci) {
                c.contacts.softener.disturb(*segment);
            }
        }
        for (ci, segment, force) in self.external_forces.drain(..) {
            let handle = self
                .characters
                .get(ci)
                .and_then(|c| c.character.bodies().get(segment).copied());
            if let (Some(h), true) = (handle, force.is_finite()) {
                self.physics.rapier.bodies[h].add_force(force, true);
            }
        }
    }

    fn observe(&mut self) {
        let now = self.time_s();
        for (c, nan) in self.characters.iter_mut().zip(&self.nan_met) {
            c.observe(&mut self.physics, now, *nan);
            c.observe_contacts(&self.physics, &self.registry);
            c.let_go_as_performed(&mut self.physics, now);
        }
        self.objects.observe(&self.physics, now);
    }

    /// Advances the simulation by one physics step: sources, controller, physics, metrics.
    pub fn step(&mut self) {
        self.step_timed(&mut || 0.0);
    }

    /// [`World::step`], reading `clock` (seconds) around the controller and the physics
    /// parts; returns their durations. The clock only measures, it never drives anything.
    pub fn step_timed(&mut self, clock: &mut dyn FnMut() -> f64) -> StepTiming {
        let t0 = clock();
        self.apply_scripted_commands();
        self.control();
        let dt_s = self.physics.dt_s();
        self.objects
            .drive(&mut self.physics, &self.characters, dt_s);
        let t1 = clock();
        for c in &self.characters {
            c.character.apply_joint_damping(&mut self.physics);
        }
        self.physics.step();
        let t2 = clock();
        self.observe();
        StepTiming {
            controller_us: (t1 - t0) * 1e6,
            physics_us: (t2 - t1) * 1e6,
        }
    }

    /// Hex hash of the simulation state (bit patterns of every body's pose and velocities).
    pub fn state_hash(&self) -> String {
        format!("{:016x}", self.physics.state_hash())
    }
}

/// Opens the source of every character of `scene`, in scene order: `options.clips` in order,
/// then the scene's own sources; each with its character's root modifiers applied.
pub fn open_scene_sources(
    scene: &Scene,
    options: &RunOptions,
) -> Result<Vec<OpenedSource>, SceneError> {
    let given = options.sources.len() + options.clips.len();
    if given > scene.characters.len() {
        return Err(SceneError::BadOption {
            field: "--source".into(),
            reason: format!(
                "{given} sources given (--source and --clip), the scene has {} characters",
                scene.characters.len()
            ),
        });
    }
    let mut sources = Vec::with_capacity(scene.characters.len());
    for (i, spec) in scene.characters.iter().enumerate() {
        let clip = i
            .checked_sub(options.sources.len())
            .and_then(|k| options.clips.get(k));
        let source_spec = match (options.sources.get(i), clip) {
            (Some(given), _) => given.spec_for(scene, i)?,
            (None, Some(clip)) => SourceSpec::Clip(clip.clone()),
            (None, None) => scene
                .resolved_source(i)
                .unwrap_or_else(|| spec.source.clone()),
        };
        let mut opened = open_source_with(&source_spec, spec.unit_scale, &options.receivers)?;
        // The character is `scale` times its source: the offset is in world metres.
        opened.source = spec
            .root
            .wrap(opened.source, opened.metres_per_unit * spec.scale);
        opened.duration_s += spec.root.time_shift_s.max(0.0);
        sources.push(opened);
    }
    Ok(sources)
}
