//! A BVH file written while a take runs: the header as soon as the frame time is known, then
//! rows at every flush, with the `Frames:` count (a fixed-width, zero-padded field) patched
//! after each flush, so the file on disk is a complete BVH after every flush.

use std::fmt::Write as _;
use std::fs::File;
use std::io::{Seek as _, SeekFrom, Write as _};
use std::path::{Path, PathBuf};

use kdcap_mocap::{Clip, Pose, Skeleton, to_bvh_string};

use crate::TakeError;

/// Digits of the zero-padded `Frames:` field (room for ten billion frames).
pub const FRAMES_FIELD_DIGITS: usize = 10;

/// An incrementally written BVH file on a fixed skeleton.
#[derive(Debug)]
pub struct BvhStream {
    path: PathBuf,
    file: File,
    skeleton: Skeleton,
    frame_time_s: Option<f64>,
    pending: Vec<Pose>,
    last_good: Option<Pose>,
    frames_written: u64,
    frames_field_at: Option<u64>,
    text: String,
    start_of_day_s: Option<f64>,
    /// Every length is written multiplied by this (1: the skeleton's own units).
    length_scale: f64,
}

impl BvhStream {
    /// Creates (truncates) the file at `path`; nothing is written before the first flush
    /// that knows the frame time.
    pub fn create(path: &Path, skeleton: &Skeleton) -> Result<Self, TakeError> {
        let file = File::create(path).map_err(|e| TakeError::io(path, e))?;
        Ok(Self {
            path: path.to_owned(),
            file,
            skeleton: skeleton.clone(),
            frame_time_s: None,
            pending: Vec::new(),
            last_good: None,
            frames_written: 0,
            frames_field_at: None,
            text: String::new(),
            start_of_day_s: None,
            length_scale: 1.0,
        })
    }

    /// Sets the frame time (the first call wins).
    pub fn set_frame_time(&mut self, frame_time_s: f64) {
        if frame_time_s.is_finite() && frame_time_s > 0.0 {
            self.frame_time_s.get_or_insert(frame_time_s);
        }
    }

    /// Names the take's start in the header, a comment line after `HIERARCHY`: UTC `seconds`
    /// since midnight as a SMPTE timecode at the file's frame rate (set before the header is
    /// written, at the first flush that knows the frame time).
    pub fn set_start_of_day(&mut self, seconds: f64) {
        self.start_of_day_s = Some(seconds);
    }

    /// Writes every length (offsets, end sites, position channels) multiplied by `scale`
    /// (set before the first flush): `100` turns a metre skeleton's BVH into centimetres.
    pub fn set_length_scale(&mut self, scale: f64) {
        self.length_scale = scale;
    }

    /// The frame time, once set.
    pub fn frame_time_s(&self) -> Option<f64> {
        self.frame_time_s
    }

    /// Whether the frame time is set.
    pub fn has_frame_time(&self) -> bool {
        self.frame_time_s.is_some()
    }

    /// Queues one frame. A pose that is not finite or not one value per joint repeats the
    /// previous frame (the count of frames stays the count of samples).
    pub fn push(&mut self, pose: &Pose) {
        let n = self.skeleton.joint_count();
        let fits = pose.is_finite() && pose.translations.len() == n && pose.rotations.len() == n;
        if fits {
            self.last_good = Some(pose.clone());
        }
        let frame = self
            .last_good
            .clone()
            .unwrap_or_else(|| Pose::rest(&self.skeleton));
        self.pending.push(frame);
    }

    /// Frames on disk.
    pub fn frames_written(&self) -> u64 {
        self.frames_written
    }

    /// Writes the queued frames and patches the frame count. Before the frame time is known
    /// nothing is written unless `closing`, where `fallback_frame_time_s` is used.
    pub fn flush(&mut self, closing: bool, fallback_frame_time_s: f64) -> Result<(), TakeError> {
        self.flush_with(closing, fallback_frame_time_s, |_, _| {})
    }

    /// [`BvhStream::flush`], handing `written` the frames it writes and their frame time
    /// before writing them (the take's glTF keys the same frames).
    pub fn flush_with(
        &mut self,
        closing: bool,
        fallback_frame_time_s: f64,
        written: impl FnOnce(&[Pose], f64),
    ) -> Result<(), TakeError> {
        if self.frames_field_at.is_none() {
            let frame_time_s = match (self.frame_time_s, closing) {
                (Some(t), _) => t,
                (None, true) => fallback_frame_time_s,
                (None, false) => return Ok(()),
            };
            self.write_header(frame_time_s)?;
        }
        if self.pending.is_empty() {
            return Ok(());
        }
        let frame_time_s = self.frame_time_s.unwrap_or(fallback_frame_time_s);
        written(&self.pending, frame_time_s);
        let clip = Clip::from_poses(self.skeleton.clone(), frame_time_s, &self.pending)
            .and_then(|clip| self.scaled(clip))
            .map_err(|e| TakeError::format(&self.path, e.to_string()))?;
        self.text.clear();
        if clip.channel_count() > 0 {
            for row in clip.values().chunks_exact(clip.channel_count()) {
                let mut separator = "";
                for value in row {
                    // Formatting into a String cannot fail.
                    let _ = write!(self.text, "{separator}{value}");
                    separator = " ";
                }
                self.text.push('\n');
            }
        }
        let frames = self.frames_written + self.pending.len() as u64;
        let io = |e| TakeError::io(&self.path, e);
        self.file.write_all(self.text.as_bytes()).map_err(io)?;
        let at = self.frames_field_at.unwrap_or_default();
        self.file.seek(SeekFrom::Start(at)).map_err(io)?;
        let width = FRAMES_FIELD_DIGITS;
        let field = format!("{frames:0width$}");
        self.file.write_all(field.as_bytes()).map_err(io)?;
        self.file.seek(SeekFrom::End(0)).map_err(io)?;
        self.frames_written = frames;
        self.pending.clear();
        Ok(())
    }

    /// `clip` in the file's units.
    fn scaled(&self, clip: Clip) -> Result<Clip, kdcap_mocap::ClipError> {
        if self.length_scale == 1.0 {
            Ok(clip)
        } else {
            clip.scaled(self.length_scale)
        }
    }

    fn write_header(&mut self, frame_time_s: f64) -> Result<(), TakeError> {
        self.frame_time_s = Some(frame_time_s);
        let empty = Clip::new(self.skeleton.clone(), frame_time_s, Vec::new())
            .and_then(|clip| self.scaled(clip))
            .map_err(|e| TakeError::format(&self.path, e.to_string()))?;
        let text = to_bvh_string(&empty);
        let hierarchy_end = text.rfind("MOTION\n").map_or(text.len(), |i| i + 7);
        let mut header = text[..hierarchy_end].to_owned();
        let timecode = self.start_of_day_s.and_then(|s| {
            crate::timecode_fps(frame_time_s)
                .and_then(|fps| crate::Timecode::from_seconds_of_day(s, fps).ok())
        });
        if let Some(t) = timecode
            && let Some(after) = header.find("HIERARCHY\n").map(|i| i + 10)
        {
            header.insert_str(
                after,
                &format!(
                    "# kdcap take start timecode {t} at {} fps (UTC time of day)\n",
                    t.fps()
                ),
            );
        }
        header.push_str("Frames: ");
        let field_at = header.len() as u64;
        let _ = writeln!(
            header,
            "{:0width$}\nFrame Time: {frame_time_s}",
            0,
            width = FRAMES_FIELD_DIGITS
        );
        self.file
            .write_all(header.as_bytes())
            .map_err(|e| TakeError::io(&self.path, e))?;
        self.frames_field_at = Some(field_at);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use glam::{Quat, Vec3};
    use kdcap_mocap::read_bvh_file;

    use super::*;

    #[test]
    fn the_file_is_a_whole_bvh_after_every_flush() {
        let skeleton = kdcap_performer::humanoid_skeleton(1.75);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.bvh");
        let mut stream = BvhStream::create(&path, &skeleton).unwrap();
        let mut pose = Pose::rest(&skeleton);
        stream.push(&pose);
        stream.flush(false, 0.01).unwrap();
        assert_eq!(std::fs::read(&path).unwrap().len(), 0, "no frame time yet");
        stream.set_frame_time(1.0 / 120.0);
        stream.flush(false, 0.01).unwrap();
        let clip = read_bvh_file(&path).unwrap();
        assert_eq!((clip.frame_count(), clip.frame_time_s()), (1, 1.0 / 120.0));
        for k in 1..=25 {
            pose.translations[0] = Vec3::new(k as f32 * 0.01, 1.0, 0.0);
            pose.rotations[3] = Quat::from_rotation_x(k as f32 * 0.02);
            stream.push(&pose);
            if k % 10 == 0 {
                stream.flush(false, 0.01).unwrap();
                assert_eq!(read_bvh_file(&path).unwrap().frame_count(), k + 1);
            }
        }
        // A broken pose repeats the previous frame.
        pose.rotations[2] = Quat::from_xyzw(f32::NAN, 0.0, 0.0, 1.0);
        stream.push(&pose);
        stream.flush(true, 0.01).unwrap();
        let clip = read_bvh_file(&path).unwrap();
        assert_eq!(clip.frame_count(), 27);
        assert_eq!(clip.frame_values(26), clip.frame_values(25));
        let last = clip.pose(25);
        assert!((last.translations[0].x - 0.25).abs() < 1e-6);
        assert!(last.rotations[3].dot(Quat::from_rotation_x(0.5)).abs() > 1.0 - 1e-6);
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.contains("Frames: 0000000027\n"),
            "{}",
            &text[text.len().min(text.find("Frames").unwrap())..][..30]
        );
    }
}
