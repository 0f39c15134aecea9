//! The stand-in scripts shipped in `assets/performances/`, compiled into the binary so a scene
//! can name one (`StandIn("tetherball")`) without a path.

use crate::{Performance, ScriptError};

/// Name and RON text of every built-in script, sorted by name.
const SCRIPTS: &[(&str, &str)] = &[
    (
        "balloon",
        include_str!("../../../assets/performances/balloon.ron"),
    ),
    (
        "default",
        include_str!("../../../assets/performances/default.ron"),
    ),
    (
        "giant",
        include_str!("../../../assets/performances/giant.ron"),
    ),
    (
        "glider",
        include_str!("../../../assets/performances/glider.ron"),
    ),
    (
        "squat",
        include_str!("../../../assets/performances/squat.ron"),
    ),
    (
        "stapler",
        include_str!("../../../assets/performances/stapler.ron"),
    ),
    (
        "stroll",
        include_str!("../../../assets/performances/stroll.ron"),
    ),
    (
        "tetherball",
        include_str!("../../../assets/performances/tetherball.ron"),
    ),
    (
        "tug_of_war",
        include_str!("../../../assets/performances/tug_of_war.ron"),
    ),
    (
        "turn_in_place",
        include_str!("../../../assets/performances/turn_in_place.ron"),
    ),
];

/// The names of the built-in scripts (`assets/performances/<name>.ron`), sorted.
pub fn builtin_names() -> impl Iterator<Item = &'static str> {
    SCRIPTS.iter().map(|(name, _)| *name)
}

/// The RON text of the built-in script `name`, if there is one.
pub fn builtin_script(name: &str) -> Option<&'static str> {
    SCRIPTS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
}

impl Performance {
    /// Plans the built-in script `name` (see [`builtin_names`]) for a performer `height_m`
    /// tall; an unknown name is an error that lists the known ones.
    pub fn builtin(name: &str, height_m: f32) -> Result<Self, ScriptError> {
        let text = builtin_script(name).ok_or_else(|| ScriptError::UnknownBuiltin {
            name: name.to_owned(),
            known: builtin_names().collect::<Vec<_>>().join(", "),
        })?;
        Self::from_ron(text, height_m).map_err(|err| ScriptError::InFile {
            path: format!("assets/performances/{name}.ron").into(),
            error: Box::new(err),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shipped_script_is_built_in_and_plans() {
        let dir =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/performances");
        let mut shipped: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "ron"))
            .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
            .collect();
        shipped.sort();
        assert_eq!(builtin_names().collect::<Vec<_>>(), shipped);
        for name in builtin_names() {
            let p = Performance::builtin(name, crate::DEFAULT_HEIGHT_M).unwrap();
            assert!(p.duration_s() > 1.0, "{name}");
        }
    }

    #[test]
    fn unknown_name_lists_the_known_ones() {
        let err = Performance::builtin("tetherbal", 1.75)
            .unwrap_err()
            .to_string();
        assert!(err.contains("`tetherbal`"), "{err}");
        assert!(
            err.contains("tetherball") && err.contains("default"),
            "{err}"
        );
    }
}
