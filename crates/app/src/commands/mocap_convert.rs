//! `kdcap mocap convert IN.bvh OUT.bvh [--scale S] [--rate HZ]`: rewrite a BVH file, optionally
//! resampled to another frame rate and with every length scaled.

use std::path::PathBuf;

use clap::Args;
use kdcap_mocap::units::UnitScale;
use kdcap_mocap::{read_bvh_file, write_bvh_file};

use super::number_args::parse_positive;
use crate::failure::InputResult as _;

/// Arguments of `kdcap mocap convert`.
#[derive(Args, Debug)]
pub struct ConvertArgs {
    /// The BVH file to read.
    pub input: PathBuf,
    /// The BVH file to write.
    pub output: PathBuf,
    /// Multiply every length (offsets, end sites, position channels) by S; `metres` converts
    /// from the detected unit to metres.
    #[arg(long, value_name = "S", value_parser = parse_scale, allow_negative_numbers = true)]
    pub scale: Option<Scale>,
    /// Resample to HZ frames per second (slerp between frames, same time span).
    #[arg(long, value_name = "HZ", value_parser = parse_positive, allow_negative_numbers = true)]
    pub rate: Option<f64>,
}

/// The `--scale` value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scale {
    /// A factor.
    Factor(f64),
    /// The detected metres per unit.
    ToMetres,
}

fn parse_scale(text: &str) -> Result<Scale, String> {
    if text == "metres" {
        Ok(Scale::ToMetres)
    } else {
        parse_positive(text).map(Scale::Factor)
    }
}

/// Runs `kdcap mocap convert`.
pub fn run(args: &ConvertArgs) -> anyhow::Result<()> {
    let mut clip = read_bvh_file(&args.input).bad_input()?;
    if let Some(rate_hz) = args.rate {
        clip = clip
            .resampled(rate_hz)
            .map_err(|e| anyhow::anyhow!("{}: {e}", args.input.display()))
            .bad_input()?;
    }
    if let Some(scale) = args.scale {
        let factor = match scale {
            Scale::Factor(f) => f,
            Scale::ToMetres => UnitScale::detect(clip.skeleton()).metres_per_unit,
        };
        clip = clip
            .scaled(factor)
            .map_err(|e| anyhow::anyhow!("{}: --scale {factor}: {e}", args.input.display()))
            .bad_input()?;
    }
    write_bvh_file(&clip, &args.output)?;
    Ok(())
}
