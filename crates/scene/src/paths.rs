//! The path rule of scene files: asset paths are relative to the scene's folder; absolute paths
//! and `..` escapes are refused (the error names the file, the line and the field path, e.g.
//! `characters[0].source`) unless the run allows them ([`PathRule::AllowOutside`],
//! `kdcap run --allow-outside-paths`).
//!
//! Every path field of the scene format goes through [`check_asset_path`]; scene-level checks
//! live in `Scene::check_paths` here.

use std::collections::HashMap;
use std::path::{Component, Path};

use crate::{Scene, SceneError, SourceSpec};

/// Which asset paths a scene file may name.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum PathRule {
    /// Only relative paths that stay inside the scene's folder (the default).
    #[default]
    InsideSceneFolder,
    /// Any path: absolute ones, and `..` above the scene's folder.
    AllowOutside,
}

/// Why `path` leaves the scene's folder, or `None` when it stays inside (judged on the
/// text alone: `a/../b` stays inside, `../b` and `/b` do not).
pub fn outside_reason(path: &Path) -> Option<String> {
    if path.as_os_str().is_empty() {
        return Some("is empty".into());
    }
    let mut depth: usize = 0;
    for component in path.components() {
        match component {
            Component::Prefix(_) | Component::RootDir => {
                return Some(format!(
                    "`{}` is absolute; asset paths are relative to the scene's folder",
                    path.display()
                ));
            }
            Component::CurDir => {}
            Component::Normal(_) => depth += 1,
            Component::ParentDir => {
                if depth == 0 {
                    return Some(format!(
                        "`{}` leaves the scene's folder (`..`); asset paths stay inside it",
                        path.display()
                    ));
                }
                depth -= 1;
            }
        }
    }
    None
}

/// Finds the line of each string literal in a scene file's text, in the order the fields are
/// checked: the `n`-th check of the same value after the same key (`Clip(`, `StandIn(`,
/// `mesh:`) finds its `n`-th occurrence there.
#[derive(Debug)]
pub struct LiteralLines<'a> {
    text: &'a str,
    seen: HashMap<String, usize>,
}

impl<'a> LiteralLines<'a> {
    /// A locator over `text`.
    pub fn new(text: &'a str) -> Self {
        Self {
            text,
            seen: HashMap::new(),
        }
    }

    /// The line (from 1) of the next occurrence of the RON string literal of `value` written
    /// right after `key` (a variant name with its `(`, or a field name with its `:`; spaces
    /// between them allowed), if written plainly (no escapes, no raw string).
    pub fn next_line(&mut self, key: &str, value: &str) -> Option<usize> {
        let needle = format!("\"{value}\"");
        let nth = self.seen.entry(format!("{key}{needle}")).or_insert(0);
        let (offset, _) = self
            .text
            .match_indices(&needle)
            .filter(|(at, _)| {
                let before = self.text[..*at].trim_end();
                let before = before
                    .strip_suffix('(')
                    .or_else(|| before.strip_suffix(':'))
                    .unwrap_or(before);
                before.trim_end().ends_with(key)
            })
            .nth(*nth)?;
        *nth += 1;
        Some(self.text[..offset].matches('\n').count() + 1)
    }
}

/// Checks one asset path field against `rule`: `field` is its path in the file's structure
/// (`characters[0].source`, `objects[2].mesh`), `key` what precedes the path in the text
/// (`Clip`, `mesh`; see [`LiteralLines::next_line`]), `origin` the scene file, `lines` its text.
pub fn check_asset_path(
    rule: PathRule,
    lines: &mut LiteralLines<'_>,
    origin: &Path,
    (field, key): (&str, &str),
    path: &Path,
) -> Result<(), SceneError> {
    let line = lines.next_line(key, &path.to_string_lossy());
    if rule == PathRule::AllowOutside {
        return Ok(());
    }
    match outside_reason(path) {
        None => Ok(()),
        Some(reason) => Err(SceneError::Field {
            path: origin.to_owned(),
            line,
            field: field.to_owned(),
            reason: if path.as_os_str().is_empty() {
                reason
            } else {
                format!("{reason} (or run with --allow-outside-paths)")
            },
        }),
    }
}

impl Scene {
    /// Checks every path field of the scene against `rule`, and every stand-in name against
    /// the built-in scripts; `text` is the file's text (for the lines), `origin` its name.
    pub(crate) fn check_paths(
        &self,
        text: &str,
        origin: &Path,
        rule: PathRule,
    ) -> Result<(), SceneError> {
        let mut lines = LiteralLines::new(text);
        for (i, c) in self.characters.iter().enumerate() {
            let field = format!("characters[{i}].source");
            match &c.source {
                SourceSpec::Performance(p) => {
                    check_asset_path(rule, &mut lines, origin, (&field, "Performance"), p)?;
                }
                SourceSpec::Clip(p) => {
                    check_asset_path(rule, &mut lines, origin, (&field, "Clip"), p)?;
                }
                SourceSpec::Udp { skeleton, .. } => {
                    check_asset_path(rule, &mut lines, origin, (&field, "skeleton"), skeleton)?;
                }
                SourceSpec::Vmc { .. } => {}
                SourceSpec::StandIn(name) => {
                    let line = lines.next_line("StandIn", name);
                    if kdcap_performer::builtin_script(name).is_none() {
                        return Err(SceneError::Field {
                            path: origin.to_owned(),
                            line,
                            field,
                            reason: format!(
                                "no built-in stand-in script `{name}` (known: {})",
                                kdcap_performer::builtin_names()
                                    .collect::<Vec<_>>()
                                    .join(", ")
                            ),
                        });
                    }
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inside_outside_and_absolute() {
        for inside in [
            "a.ron",
            "./a.ron",
            "sub/a.bvh",
            "sub/../a.bvh",
            "a/b/../../c",
        ] {
            assert_eq!(outside_reason(Path::new(inside)), None, "{inside}");
        }
        for (outside, word) in [
            ("../a.ron", "`..`"),
            ("sub/../../a.ron", "`..`"),
            ("./../x", "`..`"),
            ("/etc/passwd", "absolute"),
            ("", "empty"),
        ] {
            let reason = outside_reason(Path::new(outside)).unwrap();
            assert!(reason.contains(word), "{outside}: {reason}");
        }
    }

    #[test]
    fn lines_follow_the_order_of_checks_and_the_key() {
        let text = "(\n name: \"x\",\n a: Clip(\"x\"),\n b: StandIn( \"y\" ),\n c: Clip (\"x\"),\n mesh :\n \"x\",\n)";
        let mut lines = LiteralLines::new(text);
        assert_eq!(lines.next_line("Clip", "x"), Some(3));
        assert_eq!(lines.next_line("StandIn", "y"), Some(4));
        assert_eq!(lines.next_line("Clip", "x"), Some(5));
        assert_eq!(lines.next_line("Clip", "x"), None);
        assert_eq!(lines.next_line("mesh", "x"), Some(7));
        assert_eq!(lines.next_line("name", "x"), Some(2));
    }

    fn parse(text: &str, rule: PathRule) -> Result<Scene, SceneError> {
        Scene::parse_with(text, Path::new("s/t.ron"), Path::new("s"), rule)
    }

    #[test]
    fn escapes_are_refused_with_file_line_and_field() {
        let text = "(characters: [\n  (name: \"a\", source: StandIn(\"default\")),\n  (name: \"b\", source: Clip(\"../x.bvh\")),\n])";
        let err = parse(text, PathRule::InsideSceneFolder).unwrap_err();
        let message = err.to_string();
        assert!(
            message.starts_with("s/t.ron:3: characters[1].source: `../x.bvh` leaves"),
            "{message}"
        );
        assert!(message.contains("--allow-outside-paths"), "{message}");
        let scene = parse(text, PathRule::AllowOutside).unwrap();
        assert_eq!(
            scene.resolved_source(1),
            Some(SourceSpec::Clip("s/../x.bvh".into()))
        );
        let err = parse(
            "(characters: [(name: \"a\", source: Performance(\"/abs/p.ron\"))])",
            PathRule::InsideSceneFolder,
        )
        .unwrap_err()
        .to_string();
        assert!(
            err.starts_with("s/t.ron:1: characters[0].source: `/abs/p.ron` is absolute"),
            "{err}"
        );
    }

    #[test]
    fn unknown_stand_in_lists_the_known_scripts() {
        let err = parse(
            "(characters: [\n(name: \"a\", source: StandIn(\"tetherbal\"))])",
            PathRule::AllowOutside,
        )
        .unwrap_err()
        .to_string();
        assert!(
            err.starts_with(
                "s/t.ron:2: characters[0].source: no built-in stand-in script `tetherbal`"
            ),
            "{err}"
        );
        assert!(
            err.contains("tetherball") && err.contains("tug_of_war"),
            "{err}"
        );
        // The line is the source's, not that of the same string written earlier.
        let err = parse(
            "(characters: [(\n  name: \"giant2\",\n  source: StandIn(\"giant2\"))])",
            PathRule::AllowOutside,
        )
        .unwrap_err()
        .to_string();
        assert!(err.starts_with("s/t.ron:3: characters[0].source:"), "{err}");
    }
}
