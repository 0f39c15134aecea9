//! `kdcap mocap export FILE --positions OUT.csv`: world joint positions of every frame as
//! `frame,joint,x,y,z` (file units, joints in file order, end sites excluded, six decimals) —
//! the layout of the golden FK files.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use crate::failure::InputResult as _;
use anyhow::Context as _;
use clap::Args;
use kdcap_mocap::{Clip, Pose, WorldPose, read_bvh_file};

/// Arguments of `kdcap mocap export`.
#[derive(Args, Debug)]
pub struct ExportArgs {
    /// The BVH file.
    pub file: PathBuf,
    /// Where to write the world joint positions (CSV).
    #[arg(long, value_name = "OUT.csv")]
    pub positions: PathBuf,
}

/// Runs `kdcap mocap export`.
pub fn run(args: &ExportArgs) -> anyhow::Result<()> {
    let clip = read_bvh_file(&args.file).bad_input()?;
    write_positions_csv(&clip, &args.positions)
        .with_context(|| format!("{}: cannot write", args.positions.display()))
}

fn write_positions_csv(clip: &Clip, path: &Path) -> std::io::Result<()> {
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(out, "frame,joint,x,y,z")?;
    let skeleton = clip.skeleton();
    let mut pose = Pose::rest(skeleton);
    let mut world = WorldPose::default();
    for frame in 0..clip.frame_count() {
        clip.pose_into(frame, &mut pose);
        pose.forward_kinematics_into(skeleton, &mut world);
        for (joint, p) in skeleton.joints.iter().zip(&world.positions) {
            writeln!(
                out,
                "{frame},{},{:.6},{:.6},{:.6}",
                joint.name, p.x, p.y, p.z
            )?;
        }
    }
    out.flush()
}
