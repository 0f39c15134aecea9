//! Headless screenshots: one frame of a simulated world, rendered offscreen to a PNG
//! (`kdcap run SCENE --headless --screenshot OUT.png`). It draws through the same snapshot →
//! draw list path as the GUI's views, so what it shows is what an operator would see.

use std::path::Path;

use anyhow::Context as _;
use glam::Mat4;
use kdcap_render::{
    Camera, DrawList, FirstPersonCamera, FollowCamera, OffscreenOptions, OffscreenRenderer,
    OrbitCamera,
};

use super::body_map::BodyRegion;
use super::scene_view::{self, SkinUploads, ViewOptions};
use crate::sim::{BodyView, Snapshot};

/// Which camera a screenshot is taken from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum ShotCamera {
    /// The operator's default orbit view, centred on the first character.
    #[default]
    Orbit,
    /// The actor projection's third-person follow camera.
    Follow,
    /// From the first character's head (the actor's HMD-like view).
    FirstPerson,
}

/// The camera `mode` gives for `snap` (the first character's pelvis and head place it).
pub fn camera_for(snap: &Snapshot, mode: ShotCamera) -> Camera {
    let bodies: &[BodyView] = snap.characters.first().map_or(&[], |c| &c.bodies);
    let root = bodies.first();
    let head = bodies
        .iter()
        .find(|b| BodyRegion::of(&b.name) == BodyRegion::Head);
    match (mode, head) {
        (ShotCamera::FirstPerson, Some(head)) => FirstPersonCamera::default().camera(
            Mat4::from_rotation_translation(head.rotation, head.position),
        ),
        (ShotCamera::Orbit, _) => {
            let mut orbit = OrbitCamera::default();
            if let Some(root) = root {
                orbit.target.x = root.position.x;
                orbit.target.z = root.position.z;
            }
            orbit.camera()
        }
        (ShotCamera::Follow | ShotCamera::FirstPerson, _) => {
            let mut follow = FollowCamera::default();
            if let Some(bounds) = super::actor::characters_bounds(snap) {
                let offset = follow.offset_m;
                super::actor::frame_characters(&mut follow, offset, bounds, 0.0);
            }
            follow.camera()
        }
    }
}

/// Renders `snap` from `camera` at `width` × `height` and writes it to `path` as PNG.
pub fn write_png(
    snap: &Snapshot,
    camera: &Camera,
    width: u32,
    height: u32,
    path: &Path,
) -> anyhow::Result<()> {
    let mut draw_list = DrawList::default();
    let mut renderer = OffscreenRenderer::new(OffscreenOptions::default())?;
    let meshes = SkinUploads::default().sync(renderer.renderer_mut(), snap);
    scene_view::build(snap, ViewOptions::default(), &meshes, &mut draw_list);
    let image = renderer.render_to_image(&draw_list, camera, width, height)?;
    image
        .save(path)
        .with_context(|| format!("writing the screenshot to {}", path.display()))
}

/// Parses `WxH` (e.g. `1280x720`) into a size of at least 1 × 1 and at most 8192 × 8192.
pub fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (w, h) = text
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("`{text}` is not a size: write WIDTHxHEIGHT, e.g. 1280x720"))?;
    let side = |s: &str| {
        s.trim()
            .parse::<u32>()
            .ok()
            .filter(|v| (1..=8192).contains(v))
            .ok_or_else(|| format!("`{s}` in `{text}` is not a side of 1 to 8192 pixels"))
    };
    Ok((side(w)?, side(h)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_bad_ones_say_why() {
        assert_eq!(parse_size("1280x720"), Ok((1280, 720)));
        assert_eq!(parse_size("64X48"), Ok((64, 48)));
        assert!(parse_size("1280").unwrap_err().contains("WIDTHxHEIGHT"));
        assert!(parse_size("0x10").unwrap_err().contains("`0`"));
        assert!(parse_size("10x99999").unwrap_err().contains("1 to 8192"));
    }

    #[test]
    fn an_empty_snapshot_still_has_a_camera() {
        for mode in [
            ShotCamera::Orbit,
            ShotCamera::Follow,
            ShotCamera::FirstPerson,
        ] {
            let camera = camera_for(&Snapshot::default(), mode);
            assert!(camera.eye.is_finite() && camera.target.is_finite());
        }
    }
}
