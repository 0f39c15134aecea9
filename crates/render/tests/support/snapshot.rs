//! Golden-image comparison: `tests/snapshots/<name>.png`, blessed on purpose with
//! `UPDATE_SNAPSHOTS=1`; a failing comparison writes `<name>.new.png` and `<name>.diff.png`
//! next to the golden (both gitignored).

use std::path::PathBuf;

use image::{Rgba, RgbaImage};

/// How different a render may be from its golden.
#[derive(Clone, Copy, Debug)]
pub struct Tolerance {
    /// Largest allowed mean over pixels of the per-pixel difference (0..255 levels).
    pub mean: f64,
    /// Largest allowed per-pixel difference (the largest channel difference of a pixel).
    pub max: u8,
}

/// The one blessed tolerance for render goldens: lavapipe renders identically from run to
/// run, so this only absorbs rounding differences between Mesa/LLVM versions.
///
/// The goldens are lavapipe renders and are meant to be compared on lavapipe: the tests ask for
/// the software adapter ([`kdcap_render::AdapterPreference::Software`]), which a machine with a
/// hardware GPU also has once `mesa-vulkan-drivers` is installed. Where no CPU adapter exists the
/// tests fall back to the GPU, whose rasterisation and blending differ from lavapipe's by more
/// than this tolerance at edges: a failure there is to be judged from the `.diff.png` it writes,
/// not taken as a regression.
pub const TOLERANCE: Tolerance = Tolerance { mean: 0.5, max: 48 };

/// Mean and max per-pixel difference of two equally sized images, plus a visual diff.
pub fn difference(a: &RgbaImage, b: &RgbaImage) -> (f64, u8, RgbaImage) {
    assert_eq!(a.dimensions(), b.dimensions());
    let mut total = 0_u64;
    let mut max = 0_u8;
    let diff = RgbaImage::from_fn(a.width(), a.height(), |x, y| {
        let (pa, pb) = (a.get_pixel(x, y), b.get_pixel(x, y));
        let d = (0..4).map(|c| pa[c].abs_diff(pb[c])).max().unwrap_or(0);
        total += u64::from(d);
        max = max.max(d);
        let shown = d.saturating_mul(4);
        Rgba([shown, shown, shown, 255])
    });
    (total as f64 / f64::from(a.width() * a.height()), max, diff)
}

fn snapshot_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots")
}

/// Compares `image` with the golden `name`, or blesses it when `UPDATE_SNAPSHOTS` is set.
pub fn assert_matches_golden(name: &str, image: &RgbaImage) {
    let dir = snapshot_dir();
    let golden_path = dir.join(format!("{name}.png"));
    let new_path = dir.join(format!("{name}.new.png"));
    let diff_path = dir.join(format!("{name}.diff.png"));
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        image.save(&golden_path).expect("write the golden");
        let _ = std::fs::remove_file(&new_path);
        let _ = std::fs::remove_file(&diff_path);
        eprintln!("blessed {}", golden_path.display());
        return;
    }
    let Ok(golden) = image::open(&golden_path) else {
        image.save(&new_path).expect("write the .new.png");
        panic!(
            "no golden {}: wrote {}; look at it, then bless with UPDATE_SNAPSHOTS=1",
            golden_path.display(),
            new_path.display()
        );
    };
    let golden = golden.to_rgba8();
    if golden.dimensions() != image.dimensions() {
        image.save(&new_path).expect("write the .new.png");
        panic!(
            "{name}: size {:?} differs from the golden's {:?}; wrote {}",
            image.dimensions(),
            golden.dimensions(),
            new_path.display()
        );
    }
    let (mean, max, diff) = difference(&golden, image);
    if mean > TOLERANCE.mean || max > TOLERANCE.max {
        image.save(&new_path).expect("write the .new.png");
        diff.save(&diff_path).expect("write the .diff.png");
        panic!(
            "{name}: differs from its golden (mean {mean:.3} > {} or max {max} > {}); wrote {} and {}. \
             If the change is intended, bless with UPDATE_SNAPSHOTS=1",
            TOLERANCE.mean,
            TOLERANCE.max,
            new_path.display(),
            diff_path.display()
        );
    }
}
