//! A scene's own timed commands (`commands: [...]` in the scene file), applied by the world
//! at the first step boundary at or after their time, after any given with `--commands`.

use crate::{CommandList, Scene, SceneError, World};

/// The scene's commands, checked against the world, and how many have been applied.
#[derive(Debug, Clone, Default)]
pub(crate) struct ScriptedCommands {
    list: CommandList,
    applied: usize,
}

impl ScriptedCommands {
    /// The commands of `scene`, checked against `world` (names, targets, gain strings).
    pub(crate) fn checked(scene: &Scene, world: &World) -> Result<Self, SceneError> {
        let list = CommandList::new(scene.commands.clone(), &scene.origin);
        list.check(world)?;
        Ok(Self { list, applied: 0 })
    }
}

impl World {
    /// Applies the scene's commands that are due now (half a step of tolerance, as the
    /// runner's); refusals are recorded where each kind records them.
    pub(crate) fn apply_scripted_commands(&mut self) {
        let due = self.time_s() + 0.5 * self.dt_s();
        while let Some(c) = self.scripted.list.commands.get(self.scripted.applied) {
            if c.at_s > due {
                break;
            }
            let c = c.clone();
            self.scripted.applied += 1;
            self.apply_command(&c);
        }
    }
}
