//! The scene file (RON): ground and characters, each with its source, gains and body.
//!
//! ```ron
//! (
//!     ground: (friction: 1.0),
//!     characters: [
//!         (
//!             name: "actor",
//!             source: StandIn("default"),   // or Performance("my_script.ron"), Clip("take.bvh")
//!             preset: "default",
//!             gains: (kq: 500),          // optional, on top of the preset
//!             multipliers: (feet: 125),  // optional, on top of the paper's table
//!             mass_kg: 70.0,
//!             scale: 1.0,
//!             root: (yaw_deg: 180, offset_m: (0, 0, 2)), // optional: yaw, offset, time shift, mirror
//!             reactions: (impact_blend: true, support_aware: false, honest_support: true), // optional
//!         ),
//!     ],
//! )
//! ```
//!
//! Paths are relative to the scene file's folder and must stay inside it (see [`crate::paths`]).
//! Every struct denies unknown fields; errors say `FILE:LINE:COL: …` (syntax, unknown or missing
//! fields) or name the field (`characters[0].mass_kg`).

use std::path::{Path, PathBuf};

use kdcap_kd::{ClassMultipliers, GainOverrides, GainPreset, Gains};
use serde::{Deserialize, Serialize};

use crate::paths::PathRule;
use crate::{RootModifiers, SceneError, limits};

/// The default physics step, seconds.
pub const DEFAULT_PHYSICS_DT_S: f64 = 1.0 / 480.0;

/// A parsed scene file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// The ground plane.
    #[serde(default)]
    pub ground: Ground,
    /// Physics step, seconds (default 1/480).
    #[serde(default = "default_dt")]
    pub physics_dt_s: f64,
    /// The characters, in order (`--clip` replaces their sources in this order).
    pub characters: Vec<CharacterSpec>,
    /// The scene objects, in order (see [`crate::objects`]).
    #[serde(default)]
    pub objects: Vec<crate::objects::ObjectSpec>,
    /// Timed commands the scene runs by itself (as in `--commands`), applied at step boundaries.
    #[serde(default)]
    pub commands: Vec<crate::TimedCommand>,
    /// The folder relative paths are resolved against (the scene file's folder).
    #[serde(skip)]
    pub base_dir: PathBuf,
    /// The file (or name) the scene was parsed from, for errors found later.
    #[serde(skip)]
    pub origin: PathBuf,
}

fn default_dt() -> f64 {
    DEFAULT_PHYSICS_DT_S
}

/// The ground plane y = 0 (Y up).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Ground {
    /// Coulomb friction coefficient.
    pub friction: f32,
}

impl Default for Ground {
    fn default() -> Self {
        Self { friction: 1.0 }
    }
}

/// Where a character's performance comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum SourceSpec {
    /// A built-in stand-in script by name (`assets/performances/<name>.ron`, compiled in).
    StandIn(String),
    /// A stand-in performer script (RON), path relative to the scene folder.
    Performance(PathBuf),
    /// A BVH clip replayed as a live source on the simulation clock, looping.
    Clip(PathBuf),
    /// A live kdcap UDP pose stream received on `port` (all interfaces), for the skeleton of
    /// the BVH file `skeleton` (what the sender streams, e.g. `kdcap mocap stream FILE.bvh`).
    /// For real-time runs (the GUI); the character holds the file's first frame until the
    /// first good sample arrives.
    Udp {
        /// The UDP port.
        port: u16,
        /// The BVH file whose skeleton the stream is on, relative to the scene folder.
        skeleton: PathBuf,
    },
    /// A live VMC (OSC) stream received on `port`: Unity humanoid bone names mapped onto the
    /// humanoid skeleton (the stand-in's, on Unity's names), positions in metres. For
    /// real-time runs; the character holds the stand-in's first pose until the first good
    /// sample arrives.
    Vmc {
        /// The UDP port.
        port: u16,
    },
}

impl SourceSpec {
    /// Whether the source is a live stream from another program (`Udp`, `Vmc`): a run with
    /// one follows the wall clock.
    pub fn is_live(&self) -> bool {
        matches!(self, Self::Udp { .. } | Self::Vmc { .. })
    }
}

impl SourceSpec {
    /// The same source with its path resolved against `base`.
    #[must_use]
    pub fn resolved(&self, base: &Path) -> Self {
        match self {
            Self::Performance(p) => Self::Performance(base.join(p)),
            Self::Clip(p) => Self::Clip(base.join(p)),
            Self::StandIn(name) => Self::StandIn(name.clone()),
            Self::Vmc { port } => Self::Vmc { port: *port },
            Self::Udp { port, skeleton } => Self::Udp {
                port: *port,
                skeleton: base.join(skeleton),
            },
        }
    }
}

/// One simulated character.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CharacterSpec {
    /// Name in reports and the UI; unique within the scene.
    pub name: String,
    /// The performance that drives it.
    pub source: SourceSpec,
    /// The gain preset's name (default `"default"`; see [`GainPreset`]).
    #[serde(default = "default_preset")]
    pub preset: String,
    /// Gains on top of the preset.
    #[serde(default)]
    pub gains: GainOverrides,
    /// Kinematic multipliers per limb class (default: the paper's 125/25/5/1).
    #[serde(default)]
    pub multipliers: ClassMultipliers,
    /// Total mass, kg (default 70).
    #[serde(default = "default_mass")]
    pub mass_kg: f32,
    /// Size factor (mass grows with scale³ on top of `mass_kg`), default 1.
    #[serde(default = "default_scale")]
    pub scale: f32,
    /// Metres per file unit of a clip source; detected from the skeleton when absent.
    #[serde(default)]
    pub unit_scale: Option<f32>,
    /// Yaw, offset, time shift and mirror applied to the source's samples (kept when
    /// `--clip` replaces the source).
    #[serde(default, skip_serializing_if = "RootModifiers::is_identity")]
    pub root: RootModifiers,
    /// Whether a foot standing still at the floor has its target turned sole-flat on it
    /// (default false; see the grounding in ARCHITECTURE.md).
    #[serde(default)]
    pub plant_feet: bool,
    /// A skinned glTF/GLB to draw the character with, relative to the scene file's folder;
    /// its joints are mapped onto the segments by name (default: the generated mannequin).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh: Option<PathBuf>,
    /// Contact-driven blending, support-aware multipliers and honest support on or off (see
    /// [`crate::reactions`]).
    #[serde(default, skip_serializing_if = "crate::Reactions::is_default")]
    pub reactions: crate::Reactions,
    /// Where the targets live: `World` (default), `Root`, `Object("name")` (see
    /// [`crate::target_frame`]).
    #[serde(default, skip_serializing_if = "crate::TargetFrame::is_world")]
    pub frame: crate::TargetFrame,
}

fn default_preset() -> String {
    GainPreset::Default.name().to_owned()
}

fn default_mass() -> f32 {
    70.0
}

fn default_scale() -> f32 {
    1.0
}

impl CharacterSpec {
    /// The gains: preset, then overrides (an unknown preset falls back to `default`; loading
    /// a scene rejects unknown presets).
    pub fn gains(&self) -> Gains {
        let preset = self.preset.parse().unwrap_or(GainPreset::Default);
        self.gains.apply(preset.gains())
    }
}

impl Scene {
    /// Reads and checks a scene file; relative paths resolve against its folder and must stay
    /// inside it.
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        Self::load_with(path, PathRule::default())
    }

    /// [`Scene::load`] with the path rule `rule` (`kdcap run --allow-outside-paths`).
    pub fn load_with(path: &Path, rule: PathRule) -> Result<Self, SceneError> {
        let text = crate::file_limits::read_scene_text(path)?;
        let base = path.parent().map(Path::to_owned).unwrap_or_default();
        Self::parse_with(&text, path, &base, rule)
    }

    /// Parses scene text; `origin` names it in errors, `base_dir` resolves relative paths
    /// (which must stay inside it).
    pub fn parse(text: &str, origin: &Path, base_dir: &Path) -> Result<Self, SceneError> {
        Self::parse_with(text, origin, base_dir, PathRule::default())
    }

    /// [`Scene::parse`] with the path rule `rule`.
    pub fn parse_with(
        text: &str,
        origin: &Path,
        base_dir: &Path,
        rule: PathRule,
    ) -> Result<Self, SceneError> {
        crate::file_limits::check_size(text.len(), origin)?;
        let options = crate::file_limits::ron_options();
        let mut scene: Self = options.from_str(text).map_err(|e| SceneError::Syntax {
            path: origin.to_owned(),
            line: e.position.line,
            col: e.position.col,
            message: crate::file_limits::syntax_message(&e.code),
        })?;
        base_dir.clone_into(&mut scene.base_dir);
        origin.clone_into(&mut scene.origin);
        scene
            .validate()
            .map_err(|(field, reason)| SceneError::Invalid {
                path: origin.to_owned(),
                field,
                reason,
            })?;
        scene.check_paths(text, origin, rule)?;
        Ok(scene)
    }

    /// Checks values serde can't: ranges, finiteness, unique names.
    fn validate(&self) -> Result<(), (String, String)> {
        limits::PHYSICS_DT_S
            .check(self.physics_dt_s)
            .map_err(|e| ("physics_dt_s".to_owned(), e.to_string()))?;
        if !(self.ground.friction.is_finite() && self.ground.friction >= 0.0) {
            return Err(("ground.friction".into(), "must be finite and ≥ 0".into()));
        }
        if self.characters.is_empty() {
            return Err(("characters".into(), "the scene has no character".into()));
        }
        for (i, c) in self.characters.iter().enumerate() {
            let at = |f: &str| format!("characters[{i}].{f}");
            limits::check_name(&c.name).map_err(|e| (at("name"), e.to_string()))?;
            if self.characters[..i].iter().any(|o| o.name == c.name) {
                return Err((at("name"), format!("`{}` is used twice", c.name)));
            }
            limits::CHARACTER_MASS_KG
                .check(c.mass_kg)
                .map_err(|e| (at("mass_kg"), e.to_string()))?;
            limits::CHARACTER_SCALE
                .check(c.scale)
                .map_err(|e| (at("scale"), e.to_string()))?;
            if let SourceSpec::Udp { port, .. } | SourceSpec::Vmc { port } = c.source {
                limits::check_port(port).map_err(|e| (at("source.port"), e.to_string()))?;
            }
            if let Some(u) = c.unit_scale
                && !(u.is_finite() && u > 0.0)
            {
                return Err((at("unit_scale"), format!("{u} must be > 0")));
            }
            if let Err(e) = self.characters[i].preset.parse::<GainPreset>() {
                return Err((at("preset"), e.to_string()));
            }
            if let Err(e) = c.gains().validate() {
                return Err((at("gains"), e.to_string()));
            }
            if let Err(e) = c.multipliers.validate() {
                return Err((at("multipliers"), e.to_string()));
            }
            if let Err(e) = c.root.validate() {
                return Err((at("root"), e.to_string()));
            }
        }
        crate::objects::validate_scene_objects(&self.objects, &self.characters)
            .map_err(|e| (e.field, e.reason))?;
        crate::commands::validate_times(&self.commands, "commands")
    }

    /// The source of character `index` with its path resolved against the scene folder.
    pub fn resolved_source(&self, index: usize) -> Option<SourceSpec> {
        self.characters
            .get(index)
            .map(|c| c.source.resolved(&self.base_dir))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Scene, SceneError> {
        Scene::parse(text, Path::new("t.ron"), Path::new("/base"))
    }

    const MINIMAL: &str = r#"(characters: [(name: "a", source: Performance("p.ron"))])"#;

    #[test]
    fn minimal_scene_gets_the_defaults() {
        let s = parse(MINIMAL).unwrap();
        assert_eq!(s.physics_dt_s, DEFAULT_PHYSICS_DT_S);
        assert_eq!(s.ground, Ground::default());
        let c = &s.characters[0];
        assert_eq!(c.gains(), Gains::default());
        assert_eq!(c.multipliers, ClassMultipliers::default());
        assert_eq!((c.mass_kg, c.scale), (70.0, 1.0));
        assert_eq!(
            s.resolved_source(0).unwrap(),
            SourceSpec::Performance(PathBuf::from("/base/p.ron"))
        );
    }

    #[test]
    fn preset_and_partial_overrides() {
        let s = parse(
            r#"(characters: [(name: "g", source: Clip("x.bvh"), preset: "giant",
                gains: (dq: 20), multipliers: (feet: 50, scope: kp_only), scale: 2.0)])"#,
        )
        .unwrap();
        let c = &s.characters[0];
        assert_eq!(
            c.gains(),
            Gains {
                kp: 420.0,
                dp: 50.0,
                kq: 1200.0,
                dq: 20.0
            }
        );
        assert_eq!(c.multipliers.feet, 50.0);
        assert_eq!(c.multipliers.lower_legs, 25.0);
    }

    #[test]
    fn unknown_and_missing_fields_are_named_with_position() {
        let err = parse(r#"(characters: [(name: "a", source: Clip("x"), masss_kg: 3)])"#)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("masss_kg") && err.starts_with("t.ron:1:"),
            "{err}"
        );
        let err = parse(r#"(characters: [(source: Clip("x"))])"#)
            .unwrap_err()
            .to_string();
        assert!(err.contains("name"), "{err}");
    }

    #[test]
    fn bad_values_name_the_field_and_why() {
        let cases = [
            (
                r#"(physics_dt_s: 0.0, characters: [(name: "a", source: Clip("x"))])"#,
                "physics_dt_s",
            ),
            ("(characters: [])", "characters"),
            (
                r#"(characters: [(name: "a", source: Clip("x"), mass_kg: -1)])"#,
                "characters[0].mass_kg",
            ),
            (
                r#"(characters: [(name: "a", source: Clip("x"), preset: "moon")])"#,
                "characters[0].preset",
            ),
            (
                r#"(characters: [(name: "a", source: Clip("x"), scale: 0)])"#,
                "characters[0].scale",
            ),
            (
                r#"(characters: [(name: "a", source: Clip("x"), gains: (kp: -5))])"#,
                "characters[0].gains",
            ),
            (
                r#"(characters: [(name: "a", source: Clip("x"), multipliers: (feet: -5))])"#,
                "characters[0].multipliers",
            ),
            (
                r#"(characters: [(name: "a", source: Clip("x")), (name: "a", source: Clip("y"))])"#,
                "characters[1].name",
            ),
        ];
        for (text, field) in cases {
            let err = parse(text).unwrap_err();
            let SceneError::Invalid { field: f, .. } = &err else {
                panic!("{text}: {err}");
            };
            assert_eq!(f, field, "{err}");
        }
    }
}
