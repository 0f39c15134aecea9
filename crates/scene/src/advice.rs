//! The stability advisor's warnings for a world's characters, in words that name the
//! character, the segment and the limit.

use kdcap_kd::stability::violations;
use kdcap_physics::PhysicsWorld;

use crate::{DrivenCharacter, World};

/// The servos of `character` past their stability limit at its current gains, multipliers,
/// masses and step `dt_s`, each as `segment: what`. The load ratios are read from `physics`
/// first, so this holds before the first step too.
pub fn character_stability_warnings(
    character: &mut DrivenCharacter,
    physics: &PhysicsWorld,
    dt_s: f64,
) -> Vec<String> {
    character
        .controller
        .refresh_loads(physics, &character.character);
    let segments = &character.character.spec().segments;
    violations(&character.controller.stability(dt_s as f32))
        .map(|m| {
            let name = segments.get(m.segment).map_or("?", |s| s.kind.name());
            format!("{name}: {m}")
        })
        .collect()
}

/// [`character_stability_warnings`] of every character of `world`, each prefixed with the
/// character's name.
pub fn stability_warnings(world: &mut World) -> Vec<String> {
    let dt = world.dt_s();
    let mut out = Vec::new();
    for c in &mut world.characters {
        let name = c.name.clone();
        out.extend(
            character_stability_warnings(c, &world.physics, dt)
                .into_iter()
                .map(|w| format!("{name} {w}")),
        );
    }
    out
}
