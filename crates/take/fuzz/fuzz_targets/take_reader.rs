//! Fuzzes the take reader on the two files it parses: any bytes as an
//! `inputs/<character>.samples` file and, where they are UTF-8, as a `run.ron`. Each either
//! fails with an error that names the file, or reads back: the samples' records are whole and
//! never more than the bytes could hold, and a manifest has a known format, a length in range
//! and writes out as RON that reads back the same.
#![no_main]

use std::path::Path;

use kdcap_scene::limits::RUN_S;
use kdcap_take::{SamplesFile, TAKE_FORMAT, TakeManifest};

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let samples = Path::new("inputs/fuzz.samples");
    match SamplesFile::parse(data, samples) {
        Err(err) => {
            let message = err.to_string();
            assert!(
                message.starts_with("inputs/fuzz.samples: byte "),
                "{message}"
            );
        }
        Ok(file) => {
            // 13 bytes a poll record, 24 a sample without its pose.
            assert!(file.polls.len() * 13 + file.sample_count() * 24 <= data.len());
        }
    }
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let manifest = Path::new("run.ron");
    match TakeManifest::parse(text, manifest) {
        Err(err) => {
            let message = err.to_string();
            assert!(message.starts_with("run.ron: "), "{message}");
        }
        Ok(parsed) => {
            assert!((1..=TAKE_FORMAT).contains(&parsed.format));
            assert!(parsed.is_empty() || RUN_S.contains(parsed.seconds));
            let written = ron::to_string(&parsed).expect("a parsed manifest serialises");
            let again = TakeManifest::parse(&written, manifest)
                .unwrap_or_else(|e| panic!("{written}\n{e}"));
            assert_eq!(again, parsed, "{written}");
        }
    }
});
