//! `kdcap mocap stream FILE --to HOST:PORT [--format kdcap|vmc] [--loop] [--rate HZ]`: replay a
//! BVH file as a live stream at its frame rate on the wall clock — kdcap packets (see
//! `crates/mocap/PROTOCOL.md`) or VMC over OSC.

use std::net::{SocketAddr, ToSocketAddrs};
use std::path::PathBuf;
use std::time::Duration;

use anyhow::Context;
use clap::{Args, ValueEnum};
use kdcap_mocap::udp::UdpSender;
use kdcap_mocap::units::UnitScale;
use kdcap_mocap::vmc::{VmcAxes, VmcConfig, VmcSender};
use kdcap_mocap::{ClipPlayback, LiveSource, Sample, SampleBuffer, monotonic_now_s, read_bvh_file};

use super::mocap_units::{UnitsArg, parse_units};
use super::number_args::parse_positive;
use super::progress;
use crate::failure::{InputResult as _, bad_input};

/// Arguments of `kdcap mocap stream`.
#[derive(Args, Debug)]
pub struct StreamArgs {
    /// The BVH file to stream.
    pub file: PathBuf,
    /// Where to send the stream.
    #[arg(long, value_name = "HOST:PORT", value_parser = parse_address)]
    pub to: SocketAddr,
    /// What to send: kdcap pose packets, or VMC (OSC) bone messages.
    #[arg(long, value_enum, default_value_t = StreamFormat::Kdcap)]
    pub format: StreamFormat,
    /// Start over after the last frame, until interrupted.
    #[arg(long = "loop")]
    pub looping: bool,
    /// Send HZ frames per second (the clip is resampled) instead of the file's rate.
    #[arg(long, value_name = "HZ", value_parser = parse_positive, allow_negative_numbers = true)]
    pub rate: Option<f64>,
    /// VMC only: the file's length unit (m, cm, mm, in, cmu, or metres per unit), for VMC's
    /// metres; detected from the skeleton's height when absent.
    #[arg(long, value_name = "UNIT", value_parser = parse_units)]
    pub units: Option<UnitsArg>,
    /// VMC only: the conversion to VMC's (Unity's left-handed) axes.
    #[arg(long, value_enum, default_value_t = AxesArg::MirrorX)]
    pub vmc_axes: AxesArg,
}

/// The wire format of `kdcap mocap stream`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum StreamFormat {
    /// kdcap pose packets (`crates/mocap/PROTOCOL.md`), in file units.
    Kdcap,
    /// VMC: OSC bundles of `/VMC/Ext/Root/Pos`, `/VMC/Ext/Bone/Pos`, `/VMC/Ext/OK`, in metres.
    Vmc,
}

/// `--vmc-axes`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AxesArg {
    /// Mirror X (the performer keeps facing +Z).
    MirrorX,
    /// Mirror Z.
    MirrorZ,
    /// No conversion.
    AsIs,
}

impl From<AxesArg> for VmcAxes {
    fn from(axes: AxesArg) -> Self {
        match axes {
            AxesArg::MirrorX => Self::MirrorX,
            AxesArg::MirrorZ => Self::MirrorZ,
            AxesArg::AsIs => Self::AsIs,
        }
    }
}

fn parse_address(text: &str) -> Result<SocketAddr, String> {
    text.to_socket_addrs()
        .map_err(|e| format!("expected HOST:PORT, got `{text}`: {e}"))?
        .next()
        .ok_or_else(|| format!("`{text}` resolves to no address"))
}

/// Either sender, behind one call.
enum Sender {
    Kdcap(UdpSender),
    Vmc(VmcSender),
}

impl Sender {
    fn send(&mut self, sample: &Sample) -> anyhow::Result<()> {
        match self {
            Self::Kdcap(s) => {
                s.send_with_sequence(sample.sequence, sample.capture_time_s, &sample.pose)?;
            }
            Self::Vmc(s) => s.send_pose(sample.capture_time_s, &sample.pose)?,
        }
        Ok(())
    }
}

/// Runs `kdcap mocap stream`.
pub fn run(args: &StreamArgs) -> anyhow::Result<()> {
    let mut clip = read_bvh_file(&args.file).bad_input()?;
    if let Some(rate_hz) = args.rate {
        clip = clip
            .resampled(rate_hz)
            .map_err(|e| anyhow::anyhow!("{}: --rate {rate_hz}: {e}", args.file.display()))
            .bad_input()?;
    }
    if clip.frame_count() == 0 {
        return Err(bad_input(format!(
            "{}: the clip has no frames to stream",
            args.file.display()
        )));
    }
    let mut sender = match args.format {
        StreamFormat::Kdcap => Sender::Kdcap(UdpSender::connect(args.to, clip.skeleton())?),
        StreamFormat::Vmc => {
            let scale = args
                .units
                .map_or_else(|| UnitScale::detect(clip.skeleton()), UnitsArg::scale);
            let config = VmcConfig {
                axes: args.vmc_axes.into(),
                skeleton_units_per_metre: (1.0 / scale.metres_per_unit) as f32,
            };
            Sender::Vmc(VmcSender::connect(args.to, clip.skeleton(), config)?)
        }
    };
    let frames = clip.frame_count() as u64;
    let name = args.file.display().to_string();
    let mut playback = ClipPlayback::new(name, clip, monotonic_now_s(), args.looping);
    tracing::info!(frames, to = %args.to, format = ?args.format, "streaming");
    let bar = if args.looping {
        progress::spinner(&format!("streaming to {} (looping)", args.to))
    } else {
        progress::bar(&format!("streaming to {}", args.to), frames, "frames")
    };
    let mut due = SampleBuffer::new();
    let mut tally = FrameTally::default();
    loop {
        due.clear();
        playback.poll(monotonic_now_s(), &mut due);
        for sample in &due {
            sender
                .send(sample)
                .with_context(|| format!("sending frame {} to {}", sample.sequence, args.to))?;
            tally.sent(sample.sequence);
        }
        bar.set_position(tally.next);
        if !args.looping && tally.next >= frames {
            break;
        }
        let now_s = monotonic_now_s();
        if !args.looping && now_s >= playback.due_time_s(frames) {
            // Woken after the clip's end: its last frames were never due while awake.
            tally.ended(frames);
            break;
        }
        let wait_s = playback.due_time_s(tally.next) - now_s;
        if wait_s > 0.0 {
            std::thread::sleep(Duration::from_secs_f64(wait_s));
        }
    }
    bar.finish_and_clear();
    if tally.skipped > 0 {
        #[expect(clippy::print_stderr, reason = "the sender says it fell behind")]
        {
            eprintln!(
                "fell behind: {} of {} frames not sent (they were due while the sender was still busy or asleep)",
                tally.skipped,
                tally.sent + tally.skipped
            );
        }
    }
    super::report_out::print(&format!("sent {} frames to {}\n", tally.sent, args.to))
}

/// Frames sent and frames passed over (due while the sender was late: the playback yields only
/// the newest due frame, as a live stream is sampled).
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
struct FrameTally {
    /// Frames sent.
    sent: u64,
    /// Frames not sent.
    skipped: u64,
    /// The frame expected next (counted across loops).
    next: u64,
}

impl FrameTally {
    /// Frame `sequence` was sent; frames between the last one and it were not.
    fn sent(&mut self, sequence: u64) {
        self.skipped += sequence.saturating_sub(self.next);
        self.sent += 1;
        self.next = sequence + 1;
    }

    /// The clip of `frames` frames ended: frames from the next one on were not sent.
    fn ended(&mut self, frames: u64) {
        self.skipped += frames.saturating_sub(self.next);
        self.next = self.next.max(frames);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_passed_over_are_counted() {
        let mut tally = FrameTally::default();
        for sequence in [0, 1, 4, 5] {
            tally.sent(sequence);
        }
        tally.ended(8);
        assert_eq!(
            tally,
            FrameTally {
                sent: 4,
                skipped: 4,
                next: 8
            }
        );
    }
}
