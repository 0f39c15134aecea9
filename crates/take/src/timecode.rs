//! SMPTE timecode `HH:MM:SS:FF` at a whole frame rate: a time of day counted in frames.
//!
//! Non-drop-frame only: a take's rate is its source's (120 Hz for the stand-in and the CMU
//! clips), and the frames field counts `0..fps` (three digits above 100 fps). The time of
//! day a recording starts at is UTC ([`Timecode::now_utc`]): the standard library knows no
//! local time zone, and one clock for every machine of a networked session lines their takes
//! up.

use std::fmt;
use std::time::SystemTime;

use serde::{Deserialize, Serialize};

/// Seconds in a day: a timecode wraps at 24:00:00:00.
const DAY_S: u64 = 86_400;
/// The highest frame rate a timecode takes (frames fit three digits).
pub const MAX_TIMECODE_FPS: u32 = 999;

/// How far below a frame boundary a time still counts as that frame, in frames: more than the
/// rounding of `frame / fps * fps` in f64, far less than a frame.
const FRAME_TOLERANCE: f64 = 1e-6;

/// The whole frame rate of a frame interval (`1/120` s → 120), if it is one timecode takes.
pub fn timecode_fps(frame_time_s: f64) -> Option<u32> {
    let fps = (1.0 / frame_time_s).round();
    (fps.is_finite() && (1.0..=f64::from(MAX_TIMECODE_FPS)).contains(&fps)).then_some(fps as u32)
}

/// UTC seconds since midnight at `time`, in `[0, 86400)`; a clock before 1970 reads as
/// midnight.
pub fn utc_seconds_of_day(time: SystemTime) -> f64 {
    let since_epoch = time
        .duration_since(SystemTime::UNIX_EPOCH)
        .unwrap_or_default();
    (since_epoch.as_secs() % DAY_S) as f64 + f64::from(since_epoch.subsec_nanos()) * 1e-9
}

/// A time of day in whole frames at `fps` frames per second, shown as `HH:MM:SS:FF`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "TimecodeRecord", into = "TimecodeRecord")]
pub struct Timecode {
    /// Frames since midnight, below one day's frames.
    frame_of_day: u64,
    /// Frames per second, 1 to [`MAX_TIMECODE_FPS`].
    fps: u32,
}

/// Why a timecode can't be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TimecodeError {
    /// The frame rate is 0 or above [`MAX_TIMECODE_FPS`].
    #[error("timecode frame rate {0} fps: must be 1 to {MAX_TIMECODE_FPS}")]
    Rate(u32),
    /// A time of day outside `[0, 86400)` seconds or not finite.
    #[error("time of day {0} s: must be in [0, 86400)")]
    TimeOfDay(f64),
    /// Text that is not `HH:MM:SS:FF` within range at the rate.
    #[error("timecode `{text}`: {reason}")]
    Parse {
        /// The text given.
        text: String,
        /// What is wrong with it.
        reason: String,
    },
}

impl Timecode {
    /// The timecode of `seconds` since midnight at `fps`: the frame that is showing then
    /// (rounded down, less a millionth of a frame, so the start of a frame read back from
    /// [`Timecode::seconds_of_day`] is that frame again).
    pub fn from_seconds_of_day(seconds: f64, fps: u32) -> Result<Self, TimecodeError> {
        check_rate(fps)?;
        if !(0.0..DAY_S as f64).contains(&seconds) {
            return Err(TimecodeError::TimeOfDay(seconds));
        }
        let frames = (seconds * f64::from(fps) + FRAME_TOLERANCE).floor() as u64;
        let frame_of_day = frames.min(day_frames(fps) - 1);
        Ok(Self { frame_of_day, fps })
    }

    /// The UTC time of day of `time` at `fps`; a clock before 1970 reads as midnight.
    pub fn at_utc(time: SystemTime, fps: u32) -> Result<Self, TimecodeError> {
        Self::from_seconds_of_day(utc_seconds_of_day(time), fps)
    }

    /// The UTC time of day now, at `fps`.
    pub fn now_utc(fps: u32) -> Result<Self, TimecodeError> {
        Self::at_utc(SystemTime::now(), fps)
    }

    /// Reads `HH:MM:SS:FF` at `fps` (hours below 24, minutes and seconds below 60, frames
    /// below `fps`).
    pub fn parse(text: &str, fps: u32) -> Result<Self, TimecodeError> {
        check_rate(fps)?;
        let fail = |reason: String| TimecodeError::Parse {
            text: text.to_owned(),
            reason,
        };
        let fields: Vec<&str> = text.split(':').collect();
        if fields.len() != 4 {
            return Err(fail(
                "expected HH:MM:SS:FF, four fields separated by `:` (drop-frame `;` is not \
                 supported)"
                    .into(),
            ));
        }
        let mut values = [0_u64; 4];
        for (i, (field, name)) in fields
            .iter()
            .zip(["hours", "minutes", "seconds", "frames"])
            .enumerate()
        {
            if field.is_empty() || !field.bytes().all(|b| b.is_ascii_digit()) || field.len() > 3 {
                return Err(fail(format!("{name} `{field}` is not a number")));
            }
            values[i] = field
                .parse()
                .map_err(|_| fail(format!("{name} `{field}` is not a number")))?;
        }
        let [h, m, s, f] = values;
        for (value, limit, name) in [
            (h, 24, "hours"),
            (m, 60, "minutes"),
            (s, 60, "seconds"),
            (f, u64::from(fps), "frames"),
        ] {
            if value >= limit {
                return Err(fail(format!("{name} {value} must be below {limit}")));
            }
        }
        Ok(Self {
            frame_of_day: ((h * 60 + m) * 60 + s) * u64::from(fps) + f,
            fps,
        })
    }

    /// Frames per second.
    pub fn fps(self) -> u32 {
        self.fps
    }

    /// Frames since midnight.
    pub fn frame_of_day(self) -> u64 {
        self.frame_of_day
    }

    /// Seconds since midnight at the start of this frame.
    pub fn seconds_of_day(self) -> f64 {
        self.frame_of_day as f64 / f64::from(self.fps)
    }

    /// Hours, minutes, seconds and frames.
    pub fn fields(self) -> (u32, u32, u32, u32) {
        let fps = u64::from(self.fps);
        let seconds = self.frame_of_day / fps;
        (
            (seconds / 3600) as u32,
            (seconds / 60 % 60) as u32,
            (seconds % 60) as u32,
            (self.frame_of_day % fps) as u32,
        )
    }

    /// The timecode `seconds` (≥ 0; others count as 0) after this one, wrapping past midnight:
    /// a take's current timecode is its start's after the elapsed time.
    #[must_use]
    pub fn after_seconds(self, seconds: f64) -> Self {
        let frames = if seconds.is_finite() && seconds > 0.0 {
            (seconds * f64::from(self.fps)).floor() as u64
        } else {
            0
        };
        Self {
            frame_of_day: (self.frame_of_day + frames % day_frames(self.fps))
                % day_frames(self.fps),
            fps: self.fps,
        }
    }
}

impl fmt::Display for Timecode {
    /// `HH:MM:SS:FF`; the frames take three digits above 100 fps.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (h, m, s, frames) = self.fields();
        let width = if self.fps > 100 { 3 } else { 2 };
        write!(f, "{h:02}:{m:02}:{s:02}:{frames:0width$}")
    }
}

fn check_rate(fps: u32) -> Result<(), TimecodeError> {
    if (1..=MAX_TIMECODE_FPS).contains(&fps) {
        Ok(())
    } else {
        Err(TimecodeError::Rate(fps))
    }
}

fn day_frames(fps: u32) -> u64 {
    DAY_S * u64::from(fps)
}

/// How a [`Timecode`] is stored (RON, JSON): its text and its rate.
#[derive(Serialize, Deserialize)]
struct TimecodeRecord {
    timecode: String,
    fps: u32,
}

impl From<Timecode> for TimecodeRecord {
    fn from(t: Timecode) -> Self {
        Self {
            timecode: t.to_string(),
            fps: t.fps,
        }
    }
}

impl TryFrom<TimecodeRecord> for Timecode {
    type Error = TimecodeError;

    fn try_from(r: TimecodeRecord) -> Result<Self, Self::Error> {
        Self::parse(&r.timecode, r.fps)
    }
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use super::*;

    #[test]
    fn formats_parses_and_round_trips() {
        let t = Timecode::parse("10:02:03:04", 25).unwrap();
        assert_eq!(t.fields(), (10, 2, 3, 4));
        assert_eq!(t.to_string(), "10:02:03:04");
        assert_eq!(t.frame_of_day(), (10 * 3600 + 2 * 60 + 3) * 25 + 4);
        assert_eq!(Timecode::parse(&t.to_string(), 25), Ok(t));
        // At 120 fps the frames take three digits.
        let t = Timecode::parse("23:59:59:119", 120).unwrap();
        assert_eq!(t.to_string(), "23:59:59:119");
        assert_eq!(
            Timecode::parse("00:00:00:07", 120).unwrap().to_string(),
            "00:00:00:007"
        );
    }

    #[test]
    fn from_time_of_day_takes_the_frame_showing() {
        let t = Timecode::from_seconds_of_day(3661.5, 30).unwrap();
        assert_eq!(t.to_string(), "01:01:01:15");
        // Just before a frame boundary is still the earlier frame.
        let t = Timecode::from_seconds_of_day(1.0 - 1e-5, 24).unwrap();
        assert_eq!(t.to_string(), "00:00:00:23");
        assert_eq!(t.seconds_of_day(), 23.0 / 24.0);
        // Every frame's start reads back as that frame, at any rate.
        for fps in [24, 25, 30, 60, 120, 999] {
            for frame in [0, 1, 7, 12_345, 86_399 * u64::from(fps) + 3] {
                let t = Timecode::parse(
                    &Timecode::from_seconds_of_day(0.0, fps)
                        .unwrap()
                        .after_seconds(frame as f64 / f64::from(fps) + 1e-9)
                        .to_string(),
                    fps,
                )
                .unwrap();
                assert_eq!(
                    Timecode::from_seconds_of_day(t.seconds_of_day(), fps),
                    Ok(t)
                );
            }
        }
        assert_eq!(timecode_fps(1.0 / 120.0), Some(120));
        assert_eq!(timecode_fps(0.0333), Some(30));
        assert_eq!(timecode_fps(0.0), None);
        assert_eq!(timecode_fps(10.0), None);
        let last = Timecode::from_seconds_of_day(86_400.0 - 1e-6, 120).unwrap();
        assert_eq!(last.to_string(), "23:59:59:119");
        let noon = SystemTime::UNIX_EPOCH + Duration::from_millis(3 * 86_400_000 + 43_200_250);
        assert_eq!(
            Timecode::at_utc(noon, 120).unwrap().to_string(),
            "12:00:00:030"
        );
    }

    #[test]
    fn counts_on_and_wraps_at_midnight() {
        let t = Timecode::parse("23:59:59:29", 30).unwrap();
        assert_eq!(
            t.after_seconds(1.0 / 30.0 + 1e-9).to_string(),
            "00:00:00:00"
        );
        assert_eq!(t.after_seconds(0.0), t);
        assert_eq!(t.after_seconds(f64::NAN), t);
        assert_eq!(t.after_seconds(-3.0), t);
        let t = Timecode::parse("10:00:00:00", 120).unwrap();
        assert_eq!(t.after_seconds(90.5).to_string(), "10:01:30:060");
        assert_eq!(t.after_seconds(86_400.0 * 3.0), t);
    }

    #[test]
    fn bad_input_says_what_is_wrong() {
        let reason = |text: &str, fps| Timecode::parse(text, fps).unwrap_err().to_string();
        assert!(reason("24:00:00:00", 30).contains("hours 24 must be below 24"));
        assert!(reason("10:60:00:00", 30).contains("minutes 60"));
        assert!(reason("10:00:00:30", 30).contains("frames 30 must be below 30"));
        assert!(reason("10:00:00;00", 30).contains("drop-frame"));
        assert!(reason("10:0a:00:00", 30).contains("minutes `0a` is not a number"));
        assert!(reason("10::00:00", 30).contains("minutes `` is not a number"));
        assert!(reason("+1:00:00:00", 30).contains("not a number"));
        assert_eq!(
            Timecode::parse("00:00:00:00", 0),
            Err(TimecodeError::Rate(0))
        );
        assert_eq!(
            Timecode::from_seconds_of_day(86_400.0, 30),
            Err(TimecodeError::TimeOfDay(86_400.0))
        );
        assert!(Timecode::from_seconds_of_day(-0.1, 30).is_err());
        assert!(Timecode::from_seconds_of_day(f64::NAN, 30).is_err());
        assert_eq!(
            Timecode::from_seconds_of_day(0.0, 1000),
            Err(TimecodeError::Rate(1000))
        );
    }

    #[test]
    fn stored_as_text_and_rate_and_checked_when_read() {
        let t = Timecode::parse("14:03:27:101", 120).unwrap();
        let text = ron::to_string(&t).unwrap();
        assert_eq!(text, r#"(timecode:"14:03:27:101",fps:120)"#);
        assert_eq!(ron::from_str::<Timecode>(&text).unwrap(), t);
        let err = ron::from_str::<Timecode>(r#"(timecode:"14:03:27:121",fps:120)"#).unwrap_err();
        assert!(
            err.to_string().contains("frames 121 must be below 120"),
            "{err}"
        );
    }
}
