//! Opening the GUI: `kdcap` with no command (the default scene with the stand-in performer)
//! and `kdcap run SCENE` without `--headless`.

use std::path::{Path, PathBuf};

use anyhow::Context as _;
use kdcap::sim::{SceneSim, SimHandle, SimOptions, TakeConfig};
use kdcap::ui::app::run_gui;
use kdcap::ui::gui_args::GuiArgs;
use kdcap_scene::{RunOptions, Scene, World};

/// The scene `kdcap` opens without arguments.
const DEFAULT_SCENE: &str = "scenes/default.ron";

/// `scenes/default.ron` from the working directory, else from the source tree the binary
/// was built from.
pub fn default_scene_path() -> PathBuf {
    let here = PathBuf::from(DEFAULT_SCENE);
    if here.exists() {
        return here;
    }
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(DEFAULT_SCENE)
}

/// Opens the GUI on `scene_path` with `options`; returns when the window closes.
pub fn open(scene_path: &Path, options: &RunOptions, gui: &GuiArgs) -> anyhow::Result<()> {
    let unattended = gui.unattended().map_err(anyhow::Error::msg)?;
    let scene = Scene::load_with(scene_path, options.path_rule)?;
    let world = World::from_scene(&scene, options)?;
    let name = scene_path
        .file_stem()
        .map_or_else(|| "scene".to_owned(), |s| s.to_string_lossy().into_owned());
    let sim = SceneSim::new(world, &name).with_takes(TakeConfig {
        scene_file: scene_path.to_owned(),
        options: options.clone(),
        takes_dir: PathBuf::from("takes"),
    });
    let handle =
        SimHandle::spawn(sim, SimOptions::default()).context("starting the simulation thread")?;
    run_gui(handle, &format!("kdcap — {name}"), unattended).context("the GUI failed")
}
