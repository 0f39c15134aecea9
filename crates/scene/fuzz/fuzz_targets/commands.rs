//! Fuzzes the command-file parser: any bytes either fail with an error that names the file, or
//! give a command list whose times passed validation and that writes out as RON, reads back and
//! writes out to the same text. (Object values are checked against the world the commands
//! apply to, before the run: a NaN box size parses here and is refused there. Text is compared,
//! not values, because NaN equals nothing.)
#![no_main]

use std::path::Path;

use kdcap_scene::CommandList;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let origin = Path::new("fuzz.ron");
    match CommandList::parse(text, origin) {
        Err(err) => {
            let message = err.to_string();
            assert!(message.starts_with("fuzz.ron"), "{message}");
        }
        Ok(list) => {
            for c in &list.commands {
                assert!(
                    kdcap_scene::limits::COMMAND_TIME_S.contains(c.at_s),
                    "{}",
                    c.at_s
                );
            }
            let written = ron::to_string(&list.commands).expect("parsed commands serialise");
            let again =
                CommandList::parse(&written, origin).unwrap_or_else(|e| panic!("{written}\n{e}"));
            let rewritten = ron::to_string(&again.commands).expect("parsed commands serialise");
            assert_eq!(rewritten, written);
        }
    }
});
