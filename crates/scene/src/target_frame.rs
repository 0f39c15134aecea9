//! Where a character's targets live (the frame of p̂): `frame: World | Root | Object("name")`.
//!
//! - `World` (default): the performance is placed in the world; `u_K` pulls each body toward a
//!   world point (the paper).
//! - `Root`: the targets follow the simulated pelvis horizontally: the character's horizontal
//!   position is its own (pushed, carried, it stays where it went) and the pose follows the
//!   performance around it.
//! - `Object("name")`: the performance rides the object's horizontal motion since the run
//!   began — the board carries its rider. Only the horizontal motion: a vehicle's height and
//!   attitude stay the performance's, because the rider steers the vehicle by its pose (the
//!   glider reads its rider's feet and facing), and targets that tilted or turned with the
//!   vehicle would feed the vehicle's own motion back into its steering; targets that rose
//!   with a thrust board would let it climb with its rider for ever.
//!
//! The offset is added where each sample becomes targets (with the floor lift), so the
//! targets' velocities (finite differences of the samples) carry the frame's motion too.

use glam::Vec3;
use serde::{Deserialize, Serialize};

/// A character's target frame.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum TargetFrame {
    /// World targets (the paper).
    #[default]
    World,
    /// Targets follow the simulated pelvis horizontally.
    Root,
    /// Targets ride the named object's horizontal motion.
    Object(String),
}

impl TargetFrame {
    /// Whether this is the default world frame (the scene file leaves it out).
    pub fn is_world(&self) -> bool {
        *self == Self::World
    }
}

/// A character's frame and where the frame stood when the run began.
#[derive(Debug, Clone, Default)]
pub(crate) struct FrameState {
    pub(crate) frame: TargetFrame,
    /// The object's position when the run began (object frames), world metres.
    origin_m: Option<Vec3>,
}

impl FrameState {
    pub(crate) fn new(frame: TargetFrame) -> Self {
        Self {
            frame,
            origin_m: None,
        }
    }
}

/// Checks that every object frame names an object of `world`; the error names the field.
pub(crate) fn check(scene: &crate::Scene, world: &crate::World) -> Result<(), crate::SceneError> {
    for (i, spec) in scene.characters.iter().enumerate() {
        if let TargetFrame::Object(name) = &spec.frame
            && world.objects.get(name).is_none()
        {
            return Err(crate::SceneError::Invalid {
                path: scene.origin.clone(),
                field: format!("characters[{i}].frame"),
                reason: format!("no object `{name}` in the scene"),
            });
        }
    }
    Ok(())
}

impl crate::World {
    /// Before the targets are updated: every character's frame offset for this step.
    pub(crate) fn update_target_frames(&mut self) {
        for i in 0..self.characters.len() {
            let c = &self.characters[i];
            let offset = match &c.frame.frame {
                TargetFrame::World => continue,
                TargetFrame::Root => {
                    // Where the simulated pelvis is against where the performance puts it.
                    let (Some(sim), Some(target)) =
                        (c.state().segments.first(), c.targets().com_m.first())
                    else {
                        continue;
                    };
                    c.applied_frame_offset_m() + (sim.com_m - *target).with_y(0.0)
                }
                TargetFrame::Object(name) => {
                    let Some((position, _)) = self.objects.get(name).map(|o| o.pose(&self.physics))
                    else {
                        continue;
                    };
                    let c = &mut self.characters[i];
                    let origin = *c.frame.origin_m.get_or_insert(position);
                    (position - origin).with_y(0.0)
                }
            };
            if offset.is_finite() {
                self.characters[i].set_frame_offset(offset);
            }
        }
    }
}
