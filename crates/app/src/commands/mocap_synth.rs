//! `kdcap mocap synth SCRIPT.ron --out OUT.bvh [--rate HZ] [--height M]`: performs a
//! stand-in performer script on the built-in skeleton and writes the performance as BVH.

use std::path::PathBuf;

use anyhow::Context as _;
use clap::Args;
use kdcap_mocap::{Clip, write_bvh_file};
use kdcap_performer::{DEFAULT_HEIGHT_M, DEFAULT_RATE_HZ, Performance};

use super::number_args::parse_positive;
use crate::failure::InputResult as _;

/// Arguments of `kdcap mocap synth`.
#[derive(Args, Debug)]
pub struct SynthArgs {
    /// The performance script (RON: a list of `(at: seconds, action: …)`).
    pub script: PathBuf,
    /// The BVH file to write (metres, Y up).
    #[arg(long, value_name = "OUT.bvh")]
    pub out: PathBuf,
    /// Frames per second.
    #[arg(long, value_name = "HZ", default_value_t = DEFAULT_RATE_HZ, value_parser = parse_rate, allow_negative_numbers = true)]
    pub rate: f64,
    /// The performer's standing height, metres.
    #[arg(long, value_name = "M", default_value_t = f64::from(DEFAULT_HEIGHT_M), value_parser = parse_positive, allow_negative_numbers = true)]
    pub height: f64,
}

/// The highest `--rate` accepted, frames per second.
const MAX_RATE_HZ: f64 = 1000.0;

fn parse_rate(text: &str) -> Result<f64, String> {
    let rate = parse_positive(text)?;
    if rate > MAX_RATE_HZ {
        return Err(format!(
            "expected at most {MAX_RATE_HZ} frames per second, got `{text}`"
        ));
    }
    Ok(rate)
}

/// Runs `kdcap mocap synth`.
pub fn run(args: &SynthArgs) -> anyhow::Result<()> {
    let performance = Performance::from_file(&args.script, args.height as f32).bad_input()?;
    let poses = performance.sample(args.rate);
    let clip = Clip::from_poses(performance.skeleton().clone(), 1.0 / args.rate, &poses)
        .with_context(|| format!("{}: cannot build the clip", args.script.display()))?;
    write_bvh_file(&clip, &args.out)?;
    super::report_out::print(&format!(
        "{}: {} frames at {} Hz ({:.2} s) on the built-in {} m skeleton\n",
        args.out.display(),
        clip.frame_count(),
        args.rate,
        performance.duration_s(),
        args.height
    ))
}
