//! Building one driven character, and rebuilding one in a running world on another skeleton
//! (a remote actor who joins with their own): the scene's settings for the character stay
//! (name, preset, gains, scale, root modifiers), its bodies are made anew on the new source's
//! skeleton, and the grasps that held it or that it held are taken up again by name.

use kdcap_contact::GraspMode;
use kdcap_kd::{GainPreset, KdController};
use kdcap_mocap::SampleBuffer;
use kdcap_physics::{
    BuildOptions, Character, CharacterOptions, CharacterSpec as BodySpec, PhysicsWorld, Side,
};

use crate::driven::lift_onto_floor;
use crate::grounding::Grounding;
use crate::sources::OpenedSource;
use crate::{CharacterSpec, DrivenCharacter, RunOptions, SceneError, World};

impl CharacterSpec {
    /// The body this character has on `skeleton` (`metres_per_unit` metres per skeleton unit,
    /// before the character's scale), its soles laid level under the feet as they stand in
    /// `standing_pose` (the skeleton's reference pose when `None`), or why it cannot have one.
    pub fn body_on(
        &self,
        skeleton: &kdcap_mocap::Skeleton,
        metres_per_unit: f32,
        standing_pose: Option<kdcap_mocap::Pose>,
    ) -> Result<BodySpec, SceneError> {
        BodySpec::from_skeleton(
            skeleton,
            metres_per_unit,
            &BuildOptions {
                total_mass_kg: f64::from(self.mass_kg),
                scale: self.scale,
                standing_pose,
                ..BuildOptions::default()
            },
        )
        .map_err(|e| SceneError::Character {
            character: self.name.clone(),
            reason: e.to_string(),
        })
    }
}

/// Builds character `index` of a scene from its `spec` on `opened`'s skeleton into `physics`,
/// posed at the source's newest finite sample of its poll at `at_s` (simulation seconds).
/// `Ok(Err(opened))`: the source gave no pose yet (nothing was built).
pub(crate) fn build_character(
    physics: &mut PhysicsWorld,
    spec: &CharacterSpec,
    index: usize,
    options: &RunOptions,
    mut opened: OpenedSource,
    at_s: f64,
) -> Result<Result<DrivenCharacter, OpenedSource>, SceneError> {
    let mut initial_poll = SampleBuffer::new();
    opened.source.poll(at_s, &mut initial_poll);
    let Some(first) = initial_poll
        .iter()
        .rev()
        .find(|s| s.pose.is_finite())
        .cloned()
    else {
        return Ok(Err(opened));
    };
    // The first pose lays the soles of feet that have none in the skeleton's rest pose.
    let body = spec.body_on(
        opened.source.skeleton(),
        opened.metres_per_unit,
        Some(first.pose.clone()),
    )?;
    let first_targets = body.targets(&first.pose);
    let grounding = Grounding::new(
        &body,
        &first_targets,
        first.capture_time_s,
        spec.root.offset_m.y,
        spec.plant_feet,
    );
    let mut layout = first_targets.poses;
    for o in &mut layout.origins_m {
        o.y += grounding.offset_m();
    }
    let mut gains = options
        .preset
        .map_or_else(|| spec.gains(), GainPreset::gains);
    if options.preset.is_some() {
        gains = spec.gains.apply(gains);
    }
    if let Some(set) = &options.set {
        gains = gains
            .with_overrides(set)
            .map_err(|e| SceneError::BadOption {
                field: "--set".into(),
                reason: e.to_string(),
            })?;
    }
    // The joint friction is applied before each step (cheaper than rapier's motors).
    let body_options = CharacterOptions {
        joint_damping_in_solver: false,
        ..CharacterOptions::default()
    };
    let character = Character::insert(physics, body, &layout, &body_options);
    let lift = lift_onto_floor(character.lowest_point_y_m(physics));
    for o in &mut layout.origins_m {
        *o += lift;
    }
    character.teleport(physics, &layout, None);
    let mut controller = KdController::new(&character, gains, &spec.multipliers);
    controller.servo = options.servo.unwrap_or_default();
    controller.damping = options.damping.unwrap_or_default();
    let mut driven = DrivenCharacter::new(
        spec.name.clone(),
        index,
        character,
        controller,
        opened.source,
        (&first, initial_poll),
        grounding,
    );
    driven.reference_frames_skipped = opened.reference_frames_skipped as u64;
    driven.set_reactions(spec.reactions);
    driven.frame = crate::target_frame::FrameState::new(spec.frame.clone());
    Ok(Ok(driven))
}

/// What [`World::rebuild_character`] did.
pub enum Rebuilt {
    /// The character stands on the new skeleton, posed at the source's first sample.
    Done,
    /// The source gave no pose yet: nothing changed; try again with it after a later step.
    NoPoseYet(OpenedSource),
}

impl std::fmt::Debug for Rebuilt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Done => f.write_str("Done"),
            Self::NoPoseYet(opened) => write!(f, "NoPoseYet({})", opened.source.name()),
        }
    }
}

/// A grasp to take up again once the character is rebuilt: who, which hand, what, how.
struct HeldGrasp {
    character: usize,
    side: Side,
    target: String,
    mode: GraspMode,
}

/// The grasps held now by character `holder` (every one, or only those of targets named
/// `prefix…`).
fn held_grasps(world: &World, holder: usize, prefix: Option<&str>, out: &mut Vec<HeldGrasp>) {
    let Some(c) = world.characters.get(holder) else {
        return;
    };
    let grasps = &c.contacts.grasps;
    for (side, hand) in [(Side::Left, "left"), (Side::Right, "right")] {
        let Some(mode) = grasps.holding(side) else {
            continue;
        };
        // The one record of this hand still open and not refused is what it holds.
        let held = grasps
            .records()
            .iter()
            .rev()
            .find(|r| r.hand == hand && r.end_s.is_none() && r.refused_reason.is_none());
        if let Some(record) = held
            && prefix.is_none_or(|p| record.object.starts_with(p))
        {
            out.push(HeldGrasp {
                character: holder,
                side,
                target: record.object.clone(),
                mode,
            });
        }
    }
}

impl World {
    /// Rebuilds character `index` on the skeleton of `opened` (already wrapped in the
    /// character's root modifiers, as [`crate::open_scene_sources`] does), with the scene's
    /// settings for it (`spec`, `options`: as the world was built), posed at the source's
    /// newest sample now. Its old bodies, colliders and joints go; the new colliders are
    /// registered; the grasps it held and those of others on its segments are taken up again
    /// by name (a refusal — out of reach, say — is recorded in the grasp records). The
    /// character's report starts afresh except for its watchdog resets.
    pub fn rebuild_character(
        &mut self,
        index: usize,
        spec: &CharacterSpec,
        options: &RunOptions,
        opened: OpenedSource,
    ) -> Result<Rebuilt, SceneError> {
        if index >= self.characters.len() {
            return Err(SceneError::BadOption {
                field: "character".into(),
                reason: format!(
                    "no character {index} (the world has {})",
                    self.characters.len()
                ),
            });
        }
        // Built beside the old one first: a skeleton that builds no body changes nothing.
        let now_s = self.time_s();
        let mut rebuilt =
            match build_character(&mut self.physics, spec, index, options, opened, now_s)? {
                Ok(character) => character,
                Err(opened) => return Ok(Rebuilt::NoPoseYet(opened)),
            };
        // The drawn mesh is the scene's for this character, whatever skeleton drives it.
        rebuilt.mesh.clone_from(&self.characters[index].mesh);
        let mut regrasp = Vec::new();
        let prefix = format!("{}/", self.characters[index].name);
        for holder in 0..self.characters.len() {
            let only = (holder != index).then_some(prefix.as_str());
            held_grasps(self, holder, only, &mut regrasp);
        }
        for g in &regrasp {
            self.characters[g.character]
                .contacts
                .grasps
                .stop(&mut self.physics, g.side, now_s);
        }
        let old = std::mem::replace(&mut self.characters[index], rebuilt);
        for body in old.character.bodies() {
            self.physics.rapier.remove_body(*body);
        }
        // The resets so far stay counted.
        self.characters[index].watchdog = old.watchdog;
        self.registry
            .add_character(index, &self.characters[index].character);
        for g in regrasp {
            // A refusal is kept in the grasp records; the session goes on.
            if let Ok(target) = self.grasp_target(&g.target) {
                let c = &mut self.characters[g.character];
                let _ = c.contacts.grasps.start(
                    &mut self.physics,
                    &c.character,
                    g.side,
                    &target,
                    g.mode,
                    now_s,
                );
            }
        }
        Ok(Rebuilt::Done)
    }
}
