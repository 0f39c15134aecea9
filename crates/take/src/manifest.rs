//! `run.ron` (how the take was run) and `commands.ron` (every command applied, with its step).

use std::path::{Path, PathBuf};

use kdcap_kd::{DampingMode, GainPreset, ServoMode};
use kdcap_scene::{Command, CommandList, PathRule, RunOptions, TimedCommand};
use serde::{Deserialize, Serialize};

use crate::integrity::FileDigest;
use crate::{TakeError, Timecode};

/// The version of the take layout this crate writes and reads (3: `run.ron` gives the start
/// timecode and the glTF is `take.gltf` with the characters; 2, without a timecode, reads the
/// same, its start timecode unknown; 2 and 3 list the SHA-256 of every file a replay reads;
/// 1, without them, is read only with [`crate::Integrity::Trust`]).
pub const TAKE_FORMAT: u32 = 3;

/// `run.ron`: everything besides the scene file and the inputs that a replay needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TakeManifest {
    /// [`TAKE_FORMAT`] of the writer.
    pub format: u32,
    /// The scene file the take was recorded from (its copy is `scene.ron`).
    pub scene_file: PathBuf,
    /// The folder the scene's relative paths resolve against.
    pub base_dir: PathBuf,
    /// Simulated seconds recorded so far (rewritten at each flush: a killed take's is up to
    /// its last flush; a replay runs this long).
    pub seconds: f64,
    /// The run options in effect.
    pub options: RecordedOptions,
    /// The characters in scene order, with the file stem of their inputs and outputs.
    pub characters: Vec<TakeCharacter>,
    /// The SHA-256 of every file a replay reads (`scene.ron`, `commands.ron`, the samples),
    /// as of the last flush; none in a format 1 take.
    #[serde(default)]
    pub files: Vec<FileDigest>,
    /// The UTC time of day the recording started at, SMPTE at the take's frame rate (its
    /// first character's BVH rate); written once that rate is known, so a take killed before
    /// has none, and none in takes of format 1 and 2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_timecode: Option<Timecode>,
    /// The length unit of the take's BVH files (written only when not the default).
    #[serde(default, skip_serializing_if = "BvhUnits::is_source")]
    pub bvh_units: BvhUnits,
}

/// The length unit of a take's BVH files.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum BvhUnits {
    /// The input skeleton's own unit (metres for the stand-in, CMU's inch-based unit…).
    #[default]
    Source,
    /// Centimetres, as MotionBuilder reads BVH: the input skeleton's lengths × its metres per
    /// unit × 100.
    Centimetres,
}

impl BvhUnits {
    /// Whether it is the default, [`BvhUnits::Source`].
    pub fn is_source(&self) -> bool {
        *self == Self::Source
    }

    /// The factor from skeleton units of `metres_per_unit` metres to these units.
    pub fn factor(self, metres_per_unit: f32) -> f64 {
        match self {
            Self::Source => 1.0,
            Self::Centimetres => f64::from(metres_per_unit) * 100.0,
        }
    }
}

/// Just the format number of a `run.ron`, read before the rest (whose fields depend on it).
#[derive(Deserialize)]
struct FormatOnly {
    format: u32,
}

impl TakeManifest {
    /// Parses `run.ron`'s text (read from `path`): its format number first, then the fields of
    /// that format, then the length.
    pub fn parse(text: &str, path: &Path) -> Result<Self, TakeError> {
        let FormatOnly { format } = parse_ron(text, path)?;
        if !(1..=TAKE_FORMAT).contains(&format) {
            return Err(TakeError::UnknownFormat {
                path: path.to_owned(),
                found: format,
            });
        }
        let manifest: Self = parse_ron(text, path)?;
        if manifest.seconds != 0.0 {
            kdcap_scene::limits::RUN_S
                .check(manifest.seconds)
                .map_err(|reason| TakeError::format(path, format!("seconds: {reason}")))?;
        }
        Ok(manifest)
    }

    /// Whether nothing was recorded (the take was killed before its first flush).
    pub fn is_empty(&self) -> bool {
        self.seconds == 0.0
    }

    /// `inputs/<stem>.samples` of `character`, a path inside the take.
    pub fn samples_file(character: &TakeCharacter) -> String {
        format!("inputs/{}.samples", character.file_stem)
    }
}

/// One character of a take.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TakeCharacter {
    /// The name in the scene.
    pub name: String,
    /// `inputs/<stem>.samples` and `<stem>.bvh`.
    pub file_stem: String,
}

/// The [`RunOptions`] of a take, as written in `run.ron`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordedOptions {
    /// Clips that replaced the scene's sources (for reference: a replay uses the samples).
    pub clips: Vec<PathBuf>,
    /// A preset for every character.
    pub preset: Option<GainPreset>,
    /// Gain overrides for every character.
    pub set: Option<String>,
    /// Physics step, seconds.
    pub dt_s: Option<f64>,
    /// Servo integration.
    pub servo: Option<ServoMode>,
    /// Damping mode.
    pub damping: Option<DampingMode>,
    /// Whether the scene may name paths outside its folder (`--allow-outside-paths`).
    #[serde(default)]
    pub allow_outside_paths: bool,
}

impl RecordedOptions {
    /// The options of a run.
    pub fn from_run(options: &RunOptions) -> Self {
        Self {
            clips: options.clips.clone(),
            preset: options.preset,
            set: options.set.clone(),
            dt_s: options.dt_s,
            servo: options.servo,
            damping: options.damping,
            allow_outside_paths: options.path_rule == PathRule::AllowOutside,
        }
    }

    /// The path rule the scene was loaded with.
    pub fn path_rule(&self) -> PathRule {
        if self.allow_outside_paths {
            PathRule::AllowOutside
        } else {
            PathRule::InsideSceneFolder
        }
    }

    /// Run options for `seconds` (clips are left out: a replay's sources are its samples).
    pub fn to_run(&self, seconds: f64) -> RunOptions {
        RunOptions {
            clips: Vec::new(),
            sources: Vec::new(),
            seconds: Some(seconds),
            preset: self.preset,
            set: self.set.clone(),
            dt_s: self.dt_s,
            servo: self.servo,
            damping: self.damping,
            path_rule: self.path_rule(),
            // A replay's sources are its recorded samples: no receiver opens.
            receivers: kdcap_mocap::ReceiverAccess::default(),
        }
    }
}

/// One command as applied: the step boundary it was applied at (steps taken before it) and
/// that boundary's simulated time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordedCommand {
    /// Physics steps taken when it was applied.
    pub step: u64,
    /// Simulated time then, seconds.
    pub at_s: f64,
    /// The character's name.
    pub character: String,
    /// What it did.
    pub command: Command,
}

impl RecordedCommand {
    /// The commands as a list a run applies at the same step boundaries.
    pub fn to_command_list(commands: &[Self]) -> CommandList {
        let mut list = CommandList::default();
        list.commands = commands
            .iter()
            .map(|c| TimedCommand {
                at_s: c.at_s,
                character: c.character.clone(),
                command: c.command.clone(),
            })
            .collect();
        list
    }
}

/// Pretty RON of `value`.
pub(crate) fn to_ron<T: Serialize>(value: &T, path: &Path) -> Result<String, TakeError> {
    ron::ser::to_string_pretty(value, ron::ser::PrettyConfig::default())
        .map(|mut s| {
            s.push('\n');
            s
        })
        .map_err(|e| TakeError::format(path, e.to_string()))
}

/// Parses RON `text` (of the file `path`) into a `T`.
pub(crate) fn parse_ron<T: for<'de> Deserialize<'de>>(
    text: &str,
    path: &Path,
) -> Result<T, TakeError> {
    ron::from_str(text).map_err(|e| {
        TakeError::format(
            path,
            format!("{}:{}: {}", e.position.line, e.position.col, e.code),
        )
    })
}

/// Writes `text` to `path` through a temporary file and a rename, so the file is always
/// either the old or the new whole text.
pub(crate) fn write_atomically(path: &Path, text: &str) -> Result<(), TakeError> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text).map_err(|e| TakeError::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| TakeError::io(path, e))
}

/// A file stem for `name`: ASCII letters, digits, `-` and `_` kept, the rest `_`; `index`
/// is appended where that leaves it empty or equal to one of `taken`.
pub(crate) fn file_stem(name: &str, index: usize, taken: &[TakeCharacter]) -> String {
    let stem: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if stem.is_empty() || taken.iter().any(|t| t.file_stem == stem) {
        format!("{stem}_{index}")
    } else {
        stem
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_and_commands_round_trip_through_ron() {
        let manifest = TakeManifest {
            format: TAKE_FORMAT,
            scene_file: "scenes/default.ron".into(),
            base_dir: "/x/scenes".into(),
            seconds: 1.0 / 3.0,
            options: RecordedOptions {
                preset: Some(GainPreset::Giant),
                set: Some("kp=1".into()),
                dt_s: Some(1.0 / 960.0),
                servo: Some(ServoMode::Explicit),
                ..RecordedOptions::default()
            },
            characters: vec![TakeCharacter {
                name: "a b".into(),
                file_stem: "a_b".into(),
            }],
            files: vec![FileDigest::of("scene.ron", b"()")],
            start_timecode: Some(Timecode::parse("09:59:58:119", 120).unwrap()),
            bvh_units: BvhUnits::Centimetres,
        };
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.ron");
        write_atomically(&path, &to_ron(&manifest, &path).unwrap()).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let back = TakeManifest::parse(&text, &path).unwrap();
        assert_eq!(back, manifest);
        assert_eq!(back.seconds.to_bits(), (1.0_f64 / 3.0).to_bits());

        let commands = vec![RecordedCommand {
            step: 240,
            at_s: 240.0 * f64::from(1.0_f32 / 480.0),
            character: "a".into(),
            command: Command::Gains("kp=3".parse().unwrap()),
        }];
        let text = to_ron(&commands, &path).unwrap();
        assert!(text.contains(r#"Gains("kp=3")"#), "{text}");
        let back: Vec<RecordedCommand> = ron::from_str(&text).unwrap();
        assert_eq!(back, commands);
        assert_eq!(
            RecordedCommand::to_command_list(&back).commands[0].at_s,
            commands[0].at_s
        );
    }

    #[test]
    fn file_stems_are_safe_and_unique() {
        let taken = vec![TakeCharacter {
            name: "a/b".into(),
            file_stem: "a_b".into(),
        }];
        assert_eq!(file_stem("actor", 0, &[]), "actor");
        assert_eq!(file_stem("a b", 1, &taken), "a_b_1");
        assert_eq!(file_stem("", 2, &[]), "_2");
    }
}
