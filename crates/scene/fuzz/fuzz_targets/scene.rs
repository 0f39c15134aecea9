//! Fuzzes the scene-file parser: any bytes either fail with an error that names the file, or
//! give a scene that passed validation and reads back the same after writing it out as RON.
#![no_main]

use std::path::Path;

use kdcap_scene::{Scene, SceneError};

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let origin = Path::new("fuzz.ron");
    match Scene::parse(text, origin, Path::new("/nonexistent")) {
        Err(err) => {
            let message = err.to_string();
            assert!(
                message.starts_with("fuzz.ron") || matches!(err, SceneError::Character { .. }),
                "{message}"
            );
        }
        Ok(scene) => {
            let written = ron::to_string(&scene).expect("a parsed scene serialises");
            let again = Scene::parse(&written, origin, Path::new("/nonexistent"))
                .unwrap_or_else(|e| panic!("{written}\n{e}"));
            assert_eq!(again, scene, "{written}");
        }
    }
});
