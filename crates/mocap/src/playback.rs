//! A [`Clip`] replayed as a live source, looping: [`ClipPlayback`] is driven by the clock it is
//! polled with (deterministic headless runs), [`WallClockPlayback`] by the process's monotonic
//! clock (the embedded default performer when no capture hardware is present).

use std::sync::Arc;

use crate::loop_seam::LoopSeam;
use crate::{Clip, LiveSource, SampleBuffer, Skeleton, monotonic_now_s};

/// Slack when turning a time into a frame index, in frames, so that polling exactly at a
/// frame's due time yields that frame despite rounding.
const FRAME_EPSILON: f64 = 1e-6;

/// Replays a clip at its frame rate on the clock `poll` is given.
///
/// Frame `k` (counted from the start, across loops) is due at `start_s + k × frame_time`; a
/// poll at `now_s` yields the newest due frame if it is newer than the last one yielded
/// (frames skipped by slow polling are skipped, as a live stream would be sampled). Its
/// sequence number is `k` and its capture time is its due time. Without looping, the clip
/// ends after its last frame and the source falls silent (conditioning holds the last pose).
/// Looping, every pass after the first is re-anchored where the last ended and eased in from
/// its last frame (see [`crate::loop_seam`]): a loop never teleports.
#[derive(Debug, Clone)]
pub struct ClipPlayback {
    name: String,
    clip: Arc<Clip>,
    seam: Option<LoopSeam>,
    looping: bool,
    start_s: f64,
    paused_at_s: Option<f64>,
    last_frame: Option<u64>,
}

impl ClipPlayback {
    /// Plays `clip` from its first frame at `start_s`.
    pub fn new(
        name: impl Into<String>,
        clip: impl Into<Arc<Clip>>,
        start_s: f64,
        looping: bool,
    ) -> Self {
        let clip: Arc<Clip> = clip.into();
        Self {
            name: name.into(),
            seam: (clip.frame_count() > 0).then(|| LoopSeam::new(&clip)),
            clip,
            looping,
            start_s,
            paused_at_s: None,
            last_frame: None,
        }
    }

    /// The clip being played.
    pub fn clip(&self) -> &Clip {
        &self.clip
    }

    /// Whether the clip restarts after its last frame.
    pub fn is_looping(&self) -> bool {
        self.looping
    }

    /// Turns looping on or off.
    pub fn set_looping(&mut self, looping: bool) {
        self.looping = looping;
    }

    /// Whether playback is paused.
    pub fn is_paused(&self) -> bool {
        self.paused_at_s.is_some()
    }

    /// Pauses at `now_s`: no frames until [`ClipPlayback::resume`].
    pub fn pause(&mut self, now_s: f64) {
        self.paused_at_s.get_or_insert(now_s);
    }

    /// Resumes at `now_s` from the frame where it paused.
    pub fn resume(&mut self, now_s: f64) {
        if let Some(paused_at_s) = self.paused_at_s.take() {
            // Later frames keep their numbers; only their due times move by the pause.
            self.start_s += (now_s - paused_at_s).max(0.0);
        }
    }

    /// Restarts from the first frame at `start_s`. Sequence numbers restart too.
    pub fn restart(&mut self, start_s: f64) {
        self.start_s = start_s;
        self.paused_at_s = None;
        self.last_frame = None;
    }

    /// The frame (counted across loops) due at `now_s`: `None` before the start, for an empty
    /// clip, and after the end when not looping.
    pub fn frame_at(&self, now_s: f64) -> Option<u64> {
        let frames = self.clip.frame_count() as u64;
        let elapsed_frames = (now_s - self.start_s) / self.clip.frame_time_s() + FRAME_EPSILON;
        if frames == 0 || !elapsed_frames.is_finite() || elapsed_frames < 0.0 {
            return None;
        }
        let k = elapsed_frames.floor() as u64;
        (self.looping || k < frames).then_some(k)
    }

    /// When frame `k` (counted across loops) is due.
    pub fn due_time_s(&self, k: u64) -> f64 {
        self.start_s + k as f64 * self.clip.frame_time_s()
    }
}

impl LiveSource for ClipPlayback {
    fn name(&self) -> &str {
        &self.name
    }

    fn skeleton(&self) -> &Skeleton {
        self.clip.skeleton()
    }

    fn poll(&mut self, now_s: f64, out: &mut SampleBuffer) {
        if self.paused_at_s.is_some() {
            return;
        }
        let Some(k) = self.frame_at(now_s) else {
            return;
        };
        if self.last_frame.is_some_and(|last| k <= last) {
            return;
        }
        self.last_frame = Some(k);
        let frames = self.clip.frame_count() as u64;
        let capture_time_s = self.due_time_s(k);
        let (clip, seam) = (&self.clip, &mut self.seam);
        out.push_with(|sample| {
            sample.sequence = k;
            sample.capture_time_s = capture_time_s;
            clip.pose_into((k % frames) as usize, &mut sample.pose);
            if let Some(seam) = seam {
                seam.bridge(k / frames, k % frames, &mut sample.pose);
            }
        });
    }

    fn loop_seams(&self) -> u64 {
        let frames = self.clip.frame_count() as u64;
        match self.last_frame {
            Some(k) if frames > 0 => k / frames,
            _ => 0,
        }
    }
}

/// A [`ClipPlayback`] on the wall clock: it starts when made and reads
/// [`monotonic_now_s`] itself on every poll, ignoring the `now_s` argument; its capture
/// times are on that clock, so condition it with `monotonic_now_s()` as `now`.
#[derive(Debug, Clone)]
pub struct WallClockPlayback {
    inner: ClipPlayback,
}

impl WallClockPlayback {
    /// Starts playing `clip` now.
    pub fn start(name: impl Into<String>, clip: impl Into<Arc<Clip>>, looping: bool) -> Self {
        Self {
            inner: ClipPlayback::new(name, clip, monotonic_now_s(), looping),
        }
    }

    /// The clock-driven playback inside, for transport controls (pause, resume, looping),
    /// which take `monotonic_now_s()` times.
    pub fn playback_mut(&mut self) -> &mut ClipPlayback {
        &mut self.inner
    }

    /// The clock-driven playback inside.
    pub fn playback(&self) -> &ClipPlayback {
        &self.inner
    }
}

impl LiveSource for WallClockPlayback {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn skeleton(&self) -> &Skeleton {
        self.inner.skeleton()
    }

    fn poll(&mut self, _now_s: f64, out: &mut SampleBuffer) {
        self.inner.poll(monotonic_now_s(), out);
    }

    fn loop_seams(&self) -> u64 {
        self.inner.loop_seams()
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::{Channel, Joint};

    /// A one-joint clip whose root X position is the frame number.
    fn clip(frames: usize, frame_time_s: f64) -> Clip {
        let skeleton = Skeleton {
            joints: vec![Joint {
                name: "Hips".into(),
                parent: None,
                offset: Vec3::ZERO,
                channels: vec![Channel::Xposition, Channel::Yposition, Channel::Zposition],
                end_site: None,
            }],
        };
        let values = (0..frames).flat_map(|f| [f as f64, 0.0, 0.0]).collect();
        Clip::new(skeleton, frame_time_s, values).unwrap()
    }

    fn poll(p: &mut ClipPlayback, now_s: f64) -> Vec<crate::Sample> {
        let mut out = SampleBuffer::new();
        p.poll(now_s, &mut out);
        out.to_vec()
    }

    #[test]
    fn frames_follow_the_driving_clock_and_loop() {
        let mut p = ClipPlayback::new("test", clip(4, 0.25), 10.0, true);
        assert!(poll(&mut p, 9.9).is_empty(), "before the start");
        let s = poll(&mut p, 10.0);
        assert_eq!((s[0].sequence, s[0].capture_time_s), (0, 10.0));
        assert!(poll(&mut p, 10.1).is_empty(), "frame 0 was already given");
        // Exactly at a frame's due time, despite 0.75 / 0.25 rounding.
        let s = poll(&mut p, 10.75);
        assert_eq!(s[0].sequence, 3);
        assert_eq!(s[0].pose.translations[0].x, 3.0);
        // Frame 5 is the clip's frame 1 on the second loop; frame 4 was skipped. The second
        // pass starts where the first ended (x = 3): its frame 1 stands at x = 4.
        let s = poll(&mut p, 11.3);
        assert_eq!((s[0].sequence, s[0].capture_time_s), (5, 11.25));
        assert_eq!(s[0].pose.translations[0].x, 4.0);
    }

    #[test]
    fn the_same_clock_gives_the_same_samples() {
        let run = || {
            let mut p = ClipPlayback::new("test", clip(7, 1.0 / 120.0), 0.0, true);
            let mut out = SampleBuffer::new();
            for step in 0..500 {
                p.poll(f64::from(step) / 480.0, &mut out);
            }
            out
        };
        let (a, b) = (run(), run());
        assert_eq!(a, b);
        assert_eq!(
            a.len(),
            125,
            "one sample per 120 Hz frame over 500 steps at 480 Hz"
        );
        assert!(a.windows(2).all(|w| w[1].sequence == w[0].sequence + 1));
    }

    #[test]
    fn without_looping_it_falls_silent_and_pause_holds_the_frame() {
        let mut p = ClipPlayback::new("test", clip(3, 0.5), 0.0, false);
        assert_eq!(poll(&mut p, 1.0)[0].sequence, 2);
        assert!(poll(&mut p, 1.6).is_empty());
        assert_eq!(p.frame_at(1.6), None);

        let mut p = ClipPlayback::new("test", clip(3, 0.5), 0.0, true);
        poll(&mut p, 0.0);
        p.pause(0.2);
        assert!(poll(&mut p, 5.0).is_empty());
        p.resume(5.0);
        // 0.2 s had played; frame 1 is due 0.3 s after resuming.
        assert!(poll(&mut p, 5.2).is_empty());
        assert_eq!(poll(&mut p, 5.3)[0].sequence, 1);
        assert_eq!(
            ClipPlayback::new("e", clip(0, 0.5), 0.0, true).frame_at(3.0),
            None
        );
    }

    #[test]
    fn wall_clock_playback_moves_with_time() {
        let mut p = WallClockPlayback::start("wall", clip(1000, 0.001), true);
        let mut out = SampleBuffer::new();
        p.poll(0.0, &mut out);
        std::thread::sleep(std::time::Duration::from_millis(20));
        p.poll(0.0, &mut out);
        let last = out.last().unwrap();
        assert!(last.sequence >= 15, "{}", last.sequence);
        assert!((monotonic_now_s() - last.capture_time_s).abs() < 1.0);
    }
}
