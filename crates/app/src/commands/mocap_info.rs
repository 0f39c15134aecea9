//! `kdcap mocap info FILE [--json] [--units U]`: what a BVH file holds — joints, frames, frame
//! time, the detected unit scale and the standing height in metres.

use std::path::PathBuf;

use anyhow::Context as _;
use clap::Args;
use kdcap_mocap::units::{LengthUnit, UnitScale, standing_height_m, standing_height_units};
use kdcap_mocap::{Clip, read_bvh_file};

use super::mocap_units::{UnitsArg, parse_units};
use crate::failure::InputResult as _;

/// Arguments of `kdcap mocap info`.
#[derive(Args, Debug)]
pub struct InfoArgs {
    /// The BVH file.
    pub file: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// File units instead of detecting them: m, cm, mm, in, cmu, or metres per unit.
    #[arg(long, value_parser = parse_units)]
    pub units: Option<UnitsArg>,
}

/// Runs `kdcap mocap info`.
pub fn run(args: &InfoArgs) -> anyhow::Result<()> {
    let clip = read_bvh_file(&args.file).bad_input()?;
    let scale = args
        .units
        .map_or_else(|| UnitScale::detect(clip.skeleton()), UnitsArg::scale);
    let report = if args.json {
        json_report(&clip, scale)?
    } else {
        text_report(&clip, scale)
    };
    super::report_out::print(&format!("{report}\n"))
}

fn scale_description(scale: UnitScale) -> String {
    let unit = scale.unit.map_or("custom", |u| u.short_name());
    let how = if scale.detected { "detected" } else { "given" };
    format!("{} m per unit ({unit}, {how})", scale.metres_per_unit)
}

fn text_report(clip: &Clip, scale: UnitScale) -> String {
    let skeleton = clip.skeleton();
    let names: Vec<&str> = skeleton.joints.iter().map(|j| j.name.as_str()).collect();
    let height_units = standing_height_units(skeleton);
    [
        format!("joints: {} ({})", skeleton.joint_count(), names.join(", ")),
        format!("channels: {}", skeleton.channel_count()),
        format!("frames: {}", clip.frame_count()),
        format!(
            "frame time: {} s ({:.3} Hz)",
            clip.frame_time_s(),
            clip.frame_rate_hz()
        ),
        format!("duration: {:.3} s", clip.duration_s()),
        format!("unit scale: {}", scale_description(scale)),
        format!(
            "standing height: {:.3} m ({height_units:.3} units)",
            standing_height_m(skeleton, scale)
        ),
    ]
    .join("\n")
}

fn json_report(clip: &Clip, scale: UnitScale) -> anyhow::Result<String> {
    let skeleton = clip.skeleton();
    let joints: Vec<serde_json::Value> = skeleton
        .joints
        .iter()
        .map(|j| {
            serde_json::json!({
                "name": j.name,
                "parent": j.parent.map(|p| skeleton.joints[p].name.as_str()),
                "channels": j.channels.iter().map(|c| c.bvh_name()).collect::<Vec<_>>(),
            })
        })
        .collect();
    let report = serde_json::json!({
        "joints": joints,
        "joint_count": skeleton.joint_count(),
        "channel_count": skeleton.channel_count(),
        "frames": clip.frame_count(),
        "frame_time_s": clip.frame_time_s(),
        "frame_rate_hz": clip.frame_rate_hz(),
        "duration_s": clip.duration_s(),
        "unit_scale": {
            "metres_per_unit": scale.metres_per_unit,
            "unit": scale.unit.map(LengthUnit::short_name),
            "detected": scale.detected,
        },
        "standing_height_units": standing_height_units(skeleton),
        "standing_height_m": standing_height_m(skeleton, scale),
    });
    serde_json::to_string_pretty(&report).context("formatting the JSON report")
}
