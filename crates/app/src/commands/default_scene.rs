//! Finding the default scene at run time, so that the binary works wherever it is installed or
//! copied: `scenes/default.ron` next to the binary, then in an install prefix
//! (`BIN/../share/kdcap/scenes/`), then in the current folder; without any of them (e.g. after
//! `cargo install`, which installs the binary alone) the copy compiled into the binary. The
//! default scene names only built-in assets (the stand-in performer's script), so the built-in
//! copy runs the same as the file.

use std::path::{Path, PathBuf};

use kdcap_scene::{PathRule, Scene, SceneError};

/// The default scene's path relative to a data folder.
const DEFAULT_SCENE: &str = "scenes/default.ron";

/// The default scene's text, compiled in.
const BUILT_IN_DEFAULT_SCENE: &str = include_str!("../../../../scenes/default.ron");

/// Where a scene to open comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SceneSource {
    /// A scene file.
    File(PathBuf),
    /// The copy of the default scene compiled into the binary.
    BuiltIn,
}

impl SceneSource {
    /// The path that names the scene: its file, or `scenes/default.ron` for the built-in copy.
    pub fn path(&self) -> &Path {
        match self {
            Self::File(path) => path,
            Self::BuiltIn => Path::new(DEFAULT_SCENE),
        }
    }

    /// The scene's text when it is not read from [`SceneSource::path`].
    pub fn built_in_text(&self) -> Option<&'static str> {
        matches!(self, Self::BuiltIn).then_some(BUILT_IN_DEFAULT_SCENE)
    }

    /// Reads and checks the scene.
    pub fn load(&self, rule: PathRule) -> Result<Scene, SceneError> {
        match self {
            Self::File(path) => Scene::load_with(path, rule),
            Self::BuiltIn => Scene::parse_with(
                BUILT_IN_DEFAULT_SCENE,
                Path::new(DEFAULT_SCENE),
                Path::new("scenes"),
                rule,
            ),
        }
    }
}

/// The default scene: the first file of [`candidates`] that exists, else the built-in copy.
pub fn default_scene() -> SceneSource {
    let exe = std::env::current_exe().ok();
    candidates(exe.as_deref())
        .into_iter()
        .find(|path| path.is_file())
        .map_or(SceneSource::BuiltIn, SceneSource::File)
}

/// Where the default scene file is looked for, in order, for the binary at `exe`.
fn candidates(exe: Option<&Path>) -> Vec<PathBuf> {
    let mut found = Vec::new();
    if let Some(bin_dir) = exe.and_then(Path::parent) {
        found.push(bin_dir.join(DEFAULT_SCENE));
        found.push(bin_dir.join("../share/kdcap").join(DEFAULT_SCENE));
    }
    found.push(PathBuf::from(DEFAULT_SCENE));
    found
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn next_to_the_binary_then_the_prefix_then_here() {
        assert_eq!(
            candidates(Some(Path::new("/opt/kd/bin/kdcap"))),
            [
                PathBuf::from("/opt/kd/bin/scenes/default.ron"),
                PathBuf::from("/opt/kd/bin/../share/kdcap/scenes/default.ron"),
                PathBuf::from("scenes/default.ron"),
            ]
        );
    }

    #[test]
    fn the_built_in_copy_loads() {
        let scene = SceneSource::BuiltIn.load(PathRule::default()).unwrap();
        assert_eq!(scene.characters.len(), 1);
    }
}
