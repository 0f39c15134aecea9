//! A filmstrip PNG is produced for every shipped script, one stick figure per panel, with the
//! left side blue and the right side red.

mod common;

use image::Rgba;
use kdcap_performer::Performance;
use kdcap_performer::preview::{PreviewError, StripOptions, View, filmstrip};

#[test]
fn every_script_gets_a_filmstrip_with_a_figure_in_each_panel() {
    let dir = tempfile::tempdir().unwrap();
    for path in common::scripts() {
        let performance = Performance::from_file(&path, 1.75).unwrap();
        let poses = performance.sample(30.0);
        for view in [View::Front, View::Side, View::Top] {
            let options = StripOptions {
                frames: 6,
                view,
                ..StripOptions::default()
            };
            let image = filmstrip(performance.skeleton(), &poses, &options).unwrap();
            let out = dir.path().join(format!(
                "{}-{view:?}.png",
                path.file_stem().unwrap().to_string_lossy()
            ));
            image.save(&out).unwrap();
            let back = image::open(&out).unwrap().to_rgba8();
            assert_eq!(back.dimensions(), (6 * 160, 240));
            let (mut seen_blue, mut seen_red) = (false, false);
            for panel in 0..6 {
                let pixels =
                    || (panel * 160..(panel + 1) * 160).flat_map(|x| (0..240).map(move |y| (x, y)));
                let count = |c: [u8; 3]| {
                    pixels()
                        .filter(|&(x, y)| back.get_pixel(x, y) == &Rgba([c[0], c[1], c[2], 255]))
                        .count()
                };
                let (blue, red) = (count([40, 90, 220]), count([220, 50, 40]));
                // Seen side-on, the near side may hide the far one; the strip shows both.
                assert!(
                    blue + red > 150,
                    "{} {view:?} panel {panel}: blue {blue}, red {red}",
                    path.display()
                );
                seen_blue |= blue > 50;
                seen_red |= red > 50;
            }
            if view != View::Side {
                assert!(
                    seen_blue && seen_red,
                    "{} {view:?}: both sides drawn",
                    path.display()
                );
            }
        }
    }
}

#[test]
fn empty_clips_and_bad_sizes_are_errors() {
    let performance =
        Performance::from_ron("[(at: 0.0, action: Idle()), (at: 1.0, action: End)]", 1.75).unwrap();
    let options = StripOptions::default();
    assert!(matches!(
        filmstrip(performance.skeleton(), &[], &options),
        Err(PreviewError::NoFrames)
    ));
    let zero = StripOptions {
        frames: 0,
        ..options
    };
    let poses = performance.sample(10.0);
    assert!(matches!(
        filmstrip(performance.skeleton(), &poses, &zero),
        Err(PreviewError::BadSize { .. })
    ));
}
