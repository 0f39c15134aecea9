//! The pushes and reactions of a character, for the operator's view (arrows, checkboxes).

use kdcap_scene::World;

use super::{CharacterView, PushView};

/// Fills `view`'s pushes (each at its segment's centre of mass) and reactions from character
/// number `index` of `world`.
pub(super) fn fill(world: &World, index: usize, view: &mut CharacterView) {
    view.pushes.clear();
    let Some(c) = world.characters.get(index) else {
        return;
    };
    view.reactions = c.reactions();
    let segments = &c.state().segments;
    for p in world.pushes().iter().filter(|p| p.character == index) {
        if let Some(s) = segments.get(p.segment) {
            view.pushes.push(PushView {
                point: s.com_m,
                force_n: p.force_n,
            });
        }
    }
}
