//! Shared by the render tests and benches: the GPU test constructor, the golden-image check and
//! the canonical scenes.

pub mod scenes;
pub mod skinned_gltf;
pub mod snapshot;

use kdcap_render::{AdapterPreference, OffscreenOptions, OffscreenRenderer, RenderError};

/// An offscreen renderer on the software adapter (lavapipe) with no MSAA, on a fresh device.
/// `None` (with the reason printed) when no adapter exists, unless env `CI` is set: then a
/// missing adapter fails the test.
pub fn offscreen(sample_count: u32) -> Option<OffscreenRenderer> {
    match OffscreenRenderer::new(OffscreenOptions {
        sample_count,
        adapter: AdapterPreference::Software,
        ..OffscreenOptions::default()
    }) {
        Ok(renderer) => Some(renderer),
        Err(err @ RenderError::NoAdapter { .. }) => {
            assert!(
                std::env::var_os("CI").is_none(),
                "CI must have a graphics adapter: {err}"
            );
            eprintln!("skipped: {err}");
            None
        }
        Err(err) => panic!("{err}"),
    }
}
