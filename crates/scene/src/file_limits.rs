//! Limits on untrusted scene files: their size and how deeply their values nest.

use std::io::Read as _;
use std::path::Path;

use crate::SceneError;

/// The largest scene file read, bytes (a scene is a few kilobytes).
pub const MAX_SCENE_BYTES: usize = 1 << 20;

/// RON's recursion limit for scene files: about two per level of brackets, so values may nest
/// some 30 levels deep (a scene needs fewer than ten).
pub const MAX_SCENE_DEPTH: usize = 64;

/// Reads the text of `path`, refusing files over [`MAX_SCENE_BYTES`] without reading them whole.
pub(crate) fn read_scene_text(path: &Path) -> Result<String, SceneError> {
    let io = |source| SceneError::Io {
        path: path.to_owned(),
        source,
    };
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    file.take(MAX_SCENE_BYTES as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    check_size(bytes.len(), path)?;
    String::from_utf8(bytes).map_err(|e| SceneError::Syntax {
        path: path.to_owned(),
        line: 1,
        col: 1,
        message: format!(
            "not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ),
    })
}

/// Refuses scene text of `len` bytes over [`MAX_SCENE_BYTES`].
pub(crate) fn check_size(len: usize, origin: &Path) -> Result<(), SceneError> {
    if len > MAX_SCENE_BYTES {
        return Err(SceneError::TooLarge {
            path: origin.to_owned(),
            limit_bytes: MAX_SCENE_BYTES,
        });
    }
    Ok(())
}

/// RON options for scene files: `Some` implicit, nesting limited to [`MAX_SCENE_DEPTH`].
pub(crate) fn ron_options() -> ron::Options {
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .with_recursion_limit(MAX_SCENE_DEPTH)
}

/// The message of a RON error, in the scene's terms where RON's own would confuse.
pub(crate) fn syntax_message(code: &ron::Error) -> String {
    match code {
        ron::Error::ExceededRecursionLimit => {
            format!("values nest too deeply (over RON's recursion limit of {MAX_SCENE_DEPTH})")
        }
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scene;

    #[test]
    fn deep_nesting_is_refused_with_its_position() {
        // The scene's own types bound the depth; the limit guards any value nesting freely.
        let deep = format!("{}{}", "[".repeat(40), "]".repeat(40));
        let err = ron_options().from_str::<ron::Value>(&deep).unwrap_err();
        assert_eq!(
            syntax_message(&err.code),
            "values nest too deeply (over RON's recursion limit of 64)"
        );
        assert!(
            ron_options()
                .from_str::<ron::Value>(&deep[20..deep.len() - 20])
                .is_ok()
        );
        // A hundred thousand brackets are a clean error, not a stack overflow.
        let text = format!("(characters: {})", "[".repeat(100_000));
        let err = Scene::parse(&text, Path::new("deep.ron"), Path::new(".")).unwrap_err();
        assert!(err.to_string().starts_with("deep.ron:1:"), "{err}");
    }

    #[test]
    fn oversized_files_are_refused_before_parsing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("huge.ron");
        let mut text = String::from("(characters: [(name: \"a\", source: Clip(\"x\"))])\n");
        text.push_str(&"// padding\n".repeat(MAX_SCENE_BYTES / 10));
        std::fs::write(&path, &text).unwrap();
        let err = Scene::load(&path).unwrap_err();
        assert!(matches!(err, SceneError::TooLarge { .. }), "{err}");
        assert!(err.to_string().contains("1048576"), "{err}");
        let err = Scene::parse(&text, &path, dir.path()).unwrap_err();
        assert!(matches!(err, SceneError::TooLarge { .. }), "{err}");
    }

    #[test]
    fn command_files_have_the_same_limits() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("commands.ron");
        std::fs::write(&path, " ".repeat(MAX_SCENE_BYTES + 1)).unwrap();
        let err = crate::CommandList::load(&path).unwrap_err();
        assert!(matches!(err, SceneError::TooLarge { .. }), "{err}");
        let deep = format!("[{}]", "(".repeat(100_000));
        let err = crate::CommandList::parse(&deep, Path::new("c.ron")).unwrap_err();
        assert!(err.to_string().starts_with("c.ron:1:"), "{err}");
    }

    #[test]
    fn binary_files_say_they_are_not_text() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bin.ron");
        std::fs::write(&path, [b'(', 0xff, 0xfe, b')']).unwrap();
        let err = Scene::load(&path).unwrap_err().to_string();
        assert!(
            err.contains("not UTF-8") && err.contains("offset 1"),
            "{err}"
        );
    }
}
