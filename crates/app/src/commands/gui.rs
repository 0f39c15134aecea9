//! Opening the GUI: `kdcap` with no command (the default scene with the stand-in performer)
//! and `kdcap run SCENE` without `--headless`.

use std::path::PathBuf;

use anyhow::Context as _;
use kdcap::sim::{SceneSim, SimHandle, SimOptions, TakeConfig};
use kdcap::ui::app::{GuiError, run_gui};
use kdcap::ui::gui_args::GuiArgs;
use kdcap::ui::tune_section::TuneContext;
use kdcap_scene::{RunOptions, World};

use super::default_scene::SceneSource;

use crate::failure::{InputResult as _, as_bad_input, bad_input};

/// Opens the GUI on `scene` with `options`; returns when the window closes.
pub fn open(scene: &SceneSource, options: &RunOptions, gui: &GuiArgs) -> anyhow::Result<()> {
    let unattended = gui.unattended().map_err(bad_input)?;
    let scene_path = scene.path();
    let loaded = scene.load(options.path_rule).bad_input()?;
    let world = World::from_scene(&loaded, options).bad_input()?;
    let tune = TuneContext {
        scene: loaded,
        options: options.clone(),
    };
    let name = scene_path
        .file_stem()
        .map_or_else(|| "scene".to_owned(), |s| s.to_string_lossy().into_owned());
    let sim = SceneSim::new(world, &name).with_takes(TakeConfig {
        scene_file: scene_path.to_owned(),
        scene_text: scene.built_in_text().map(str::to_owned),
        options: options.clone(),
        takes_dir: PathBuf::from("takes"),
    });
    let handle =
        SimHandle::spawn(sim, SimOptions::default()).context("starting the simulation thread")?;
    run_gui(handle, &format!("kdcap — {name}"), unattended, Some(tune)).map_err(|e| match e {
        GuiError::NoDisplay(_) => as_bad_input(e),
        e => anyhow::Error::new(e).context("the GUI failed"),
    })
}
