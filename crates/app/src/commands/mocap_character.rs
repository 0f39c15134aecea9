//! `kdcap mocap character FILE [--mass KG] [--scale S] [--units U] [--mapping MAP.ron] [--json]`:
//! the simulated character built from FILE's skeleton — segments with their driving and merged
//! joints, mass, bone length and capsule radius, and the totals. A skeleton that can't be built
//! fails (exit 2) with the missing segments named.

use std::path::PathBuf;

use anyhow::Context as _;
use clap::Args;
use kdcap_mocap::read_bvh_file;
use kdcap_mocap::units::UnitScale;
use kdcap_physics::{BuildOptions, CharacterSpec, SegmentMapping};

use super::mocap_units::{UnitsArg, parse_units};
use super::number_args::parse_positive;
use crate::failure::InputResult as _;

/// Arguments of `kdcap mocap character`.
#[derive(Args, Debug)]
pub struct CharacterArgs {
    /// The BVH file.
    pub file: PathBuf,
    /// Total body mass at scale 1, kilograms.
    #[arg(long, default_value_t = 70.0, value_parser = parse_positive, allow_negative_numbers = true)]
    pub mass: f64,
    /// Character scale: lengths × S, mass × S³.
    #[arg(long, default_value_t = 1.0, value_parser = parse_positive, allow_negative_numbers = true)]
    pub scale: f64,
    /// File units instead of detecting them: m, cm, mm, in, cmu, or metres per unit.
    #[arg(long, value_parser = parse_units)]
    pub units: Option<UnitsArg>,
    /// A RON file naming the start joint of some or all segments.
    #[arg(long)]
    pub mapping: Option<PathBuf>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Runs `kdcap mocap character`.
pub fn run(args: &CharacterArgs) -> anyhow::Result<()> {
    let clip = read_bvh_file(&args.file).bad_input()?;
    let units = args
        .units
        .map_or_else(|| UnitScale::detect(clip.skeleton()), UnitsArg::scale);
    let mapping = args
        .mapping
        .as_deref()
        .map(SegmentMapping::from_ron_file)
        .transpose()
        .bad_input()?;
    let options = BuildOptions {
        total_mass_kg: args.mass,
        scale: args.scale as f32,
        mapping,
        ..BuildOptions::default()
    };
    let spec =
        CharacterSpec::from_skeleton(clip.skeleton(), units.metres_per_unit as f32, &options)
            .with_context(|| format!("{}: can't build a character", args.file.display()))
            .bad_input()?;
    let report = if args.json {
        serde_json::to_string_pretty(&json_report(&spec)).context("formatting the JSON report")?
    } else {
        text_report(&spec)
    };
    super::report_out::print(&format!("{report}\n"))
}

fn joint_names(spec: &CharacterSpec, joints: &[usize]) -> Vec<String> {
    joints
        .iter()
        .map(|j| spec.skeleton.joints[*j].name.clone())
        .collect()
}

fn json_report(spec: &CharacterSpec) -> serde_json::Value {
    let segments: Vec<serde_json::Value> = spec
        .segments
        .iter()
        .map(|s| {
            serde_json::json!({
                "name": s.kind.name(),
                "parent": s.parent.map(|p| spec.segments[p].kind.name()),
                "start_joint": spec.skeleton.joints[s.start_joint].name,
                "driving_joints": joint_names(spec, &s.driving_joints),
                "merged_joints": joint_names(spec, &s.merged_joints),
                "mass_kg": s.mass_kg,
                "length_m": s.length_m,
                "radius_m": s.radius_m,
            })
        })
        .collect();
    serde_json::json!({
        "segments": segments,
        "total_mass_kg": spec.total_mass_kg,
        "segment_count": spec.segment_count(),
        "joint_count": spec.joint_count(),
        "scale": spec.scale,
        "metres_per_unit": spec.metres_per_unit,
        "height_m": spec.height_m,
    })
}

fn text_report(spec: &CharacterSpec) -> String {
    let mut lines = vec![format!(
        "{:<16} {:>8} {:>8} {:>8}  driving joints (merged)",
        "segment", "mass kg", "len m", "radius m"
    )];
    for s in &spec.segments {
        lines.push(format!(
            "{:<16} {:>8.3} {:>8.3} {:>8.3}  {} ({})",
            s.kind.name(),
            s.mass_kg,
            s.length_m,
            s.radius_m,
            joint_names(spec, &s.driving_joints).join(" · "),
            joint_names(spec, &s.merged_joints).join(", "),
        ));
    }
    lines.push(format!(
        "total: {:.3} kg, {} segments, {} joints, height {:.3} m",
        spec.total_mass_kg,
        spec.segment_count(),
        spec.joint_count(),
        spec.height_m
    ));
    lines.join("\n")
}
