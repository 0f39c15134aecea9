//! The BVH writer. Numbers are written in Rust's shortest round-trip form, so reading the text
//! back gives the same `f32` offsets and `f64` values bit for bit.

use std::fmt::{self, Write as _};

use glam::Vec3;

use crate::{Clip, Skeleton};

/// The clip as BVH text (tab-indented hierarchy, LF line endings).
pub fn to_bvh_string(clip: &Clip) -> String {
    let mut text = String::with_capacity(clip.values().len() * 10 + 4096);
    // Formatting into a String cannot fail.
    let _ = write_bvh_text(clip, &mut text);
    text
}

/// Writes the clip as BVH text to `out`.
pub fn write_bvh(clip: &Clip, mut out: impl std::io::Write) -> std::io::Result<()> {
    out.write_all(to_bvh_string(clip).as_bytes())?;
    out.flush()
}

fn write_bvh_text(clip: &Clip, out: &mut String) -> fmt::Result {
    writeln!(out, "HIERARCHY")?;
    write_hierarchy(clip.skeleton(), out)?;
    writeln!(out, "MOTION")?;
    writeln!(out, "Frames: {}", clip.frame_count())?;
    writeln!(out, "Frame Time: {}", clip.frame_time_s())?;
    if clip.channel_count() > 0 {
        for row in clip.values().chunks_exact(clip.channel_count()) {
            let mut separator = "";
            for value in row {
                write!(out, "{separator}{value}")?;
                separator = " ";
            }
            out.push('\n');
        }
    }
    Ok(())
}

fn indent(out: &mut String, depth: usize) {
    out.extend(std::iter::repeat_n('\t', depth));
}

fn write_offset(out: &mut String, depth: usize, offset: Vec3) -> fmt::Result {
    indent(out, depth);
    writeln!(out, "OFFSET {} {} {}", offset.x, offset.y, offset.z)
}

/// Writes the joints depth-first; `open` holds the joints whose block is not closed yet.
fn write_hierarchy(skeleton: &Skeleton, out: &mut String) -> fmt::Result {
    let mut open: Vec<usize> = Vec::new();
    for (j, joint) in skeleton.joints.iter().enumerate() {
        while let Some(&top) = open.last() {
            if Some(top) == joint.parent {
                break;
            }
            open.pop();
            close_joint(skeleton, top, open.len(), out)?;
        }
        let depth = open.len();
        indent(out, depth);
        let keyword = if j == 0 { "ROOT" } else { "JOINT" };
        writeln!(out, "{keyword} {}", joint.name)?;
        indent(out, depth);
        out.push_str("{\n");
        write_offset(out, depth + 1, joint.offset)?;
        if !joint.channels.is_empty() {
            indent(out, depth + 1);
            write!(out, "CHANNELS {}", joint.channels.len())?;
            for channel in &joint.channels {
                write!(out, " {}", channel.bvh_name())?;
            }
            out.push('\n');
        }
        open.push(j);
    }
    while let Some(top) = open.pop() {
        close_joint(skeleton, top, open.len(), out)?;
    }
    Ok(())
}

/// Writes joint `j`'s End Site (if any) and its closing brace at `depth`.
fn close_joint(skeleton: &Skeleton, j: usize, depth: usize, out: &mut String) -> fmt::Result {
    if let Some(end) = skeleton.joints[j].end_site {
        indent(out, depth + 1);
        out.push_str("End Site\n");
        indent(out, depth + 1);
        out.push_str("{\n");
        write_offset(out, depth + 2, end)?;
        indent(out, depth + 1);
        out.push_str("}\n");
    }
    indent(out, depth);
    out.push_str("}\n");
    Ok(())
}
