//! Writes a stand-in performance as BVH on another convention's skeleton (see
//! `kdcap_performer::RenamedSkeleton`), for trying the character on every naming:
//!
//! ```text
//! cargo run -p kdcap-performer --example on_skeleton -- turn_in_place mixamo 30 out.bvh
//! ```
//!
//! The script is a built-in name (`assets/performances/`) or a RON file; the convention one of
//! `cmu cgspeed mixamo mocapbank unity blender`; the rate in frames per second.

use std::path::Path;

use kdcap_mocap::naming::Convention;
use kdcap_performer::{DEFAULT_HEIGHT_M, Performance};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [script, convention, rate, out] = args.as_slice() else {
        return Err("usage: on_skeleton SCRIPT CONVENTION RATE_HZ OUT.bvh".into());
    };
    let performance = if Path::new(script).is_file() {
        Performance::from_file(Path::new(script), DEFAULT_HEIGHT_M)?
    } else {
        Performance::builtin(script, DEFAULT_HEIGHT_M)?
    };
    let convention = Convention::from_name(convention)
        .ok_or_else(|| format!("unknown convention `{convention}`"))?;
    let rate: f64 = rate.parse()?;
    if !(rate.is_finite() && rate > 0.0 && rate <= 1000.0) {
        return Err(format!("rate {rate} must be within (0, 1000] Hz").into());
    }
    let clip = performance.clip_on(convention, rate)?;
    kdcap_mocap::write_bvh_file(&clip, Path::new(out))?;
    Ok(())
}
