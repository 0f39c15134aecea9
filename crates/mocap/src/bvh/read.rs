//! The BVH reader: `HIERARCHY` (parsed iteratively, bounded depth) then `MOTION` rows.

use glam::Vec3;

use super::error::{BvhError, describe};
use super::lexer::{Lexer, LineValue, Token, parse_number};
use crate::{Channel, Clip, Joint, Skeleton};

/// The deepest joint nesting the reader accepts (real skeletons are under 30 deep).
pub const MAX_NESTING_DEPTH: usize = 256;

/// The most joints a hierarchy may have (a body with every finger and toe has about 100).
pub const MAX_JOINTS: usize = 1024;

/// The most frames a clip may declare (2.3 hours at 120 Hz).
pub const MAX_FRAMES: usize = 1_000_000;

/// Parses BVH text into a [`Clip`].
pub fn parse_bvh(text: &str) -> Result<Clip, BvhError> {
    parse_bvh_bytes(text.as_bytes())
}

/// Parses BVH bytes into a [`Clip`]. Only joint names need to be UTF-8.
///
/// Never panics, and never allocates more than the input could hold whatever the header claims.
pub fn parse_bvh_bytes(bytes: &[u8]) -> Result<Clip, BvhError> {
    let mut lexer = Lexer::new(bytes);
    let skeleton = parse_hierarchy(&mut lexer)?;
    let (frames, frame_time_s, frames_at) = parse_motion_header(&mut lexer)?;
    let channel_count = skeleton.channel_count();
    if channel_count == 0 && frames > 0 {
        return Err(BvhError::FramesWithoutChannels {
            line: frames_at.0,
            col: frames_at.1,
            declared: frames,
        });
    }
    let values = parse_rows(&mut lexer, frames, channel_count)?;
    if let Some(token) = lexer.next() {
        return Err(BvhError::TrailingData {
            line: token.line,
            col: token.col,
            declared: frames,
            found: describe(token.text),
        });
    }
    // The reader only produces finite values, whole frames and a positive frame time.
    Clip::new(skeleton, frame_time_s, values).map_err(|_| BvhError::FrameTime {
        line: frames_at.0,
        col: frames_at.1,
        found: frame_time_s.to_string(),
    })
}

fn end_error(lexer: &Lexer<'_>, expected: &'static str) -> BvhError {
    let (line, col) = lexer.position();
    BvhError::UnexpectedEnd {
        line,
        col,
        expected,
    }
}

fn unexpected(token: Token<'_>, expected: &'static str) -> BvhError {
    BvhError::Unexpected {
        line: token.line,
        col: token.col,
        expected,
        found: describe(token.text),
    }
}

fn token<'a>(lexer: &mut Lexer<'a>, expected: &'static str) -> Result<Token<'a>, BvhError> {
    lexer.next().ok_or_else(|| end_error(lexer, expected))
}

fn keyword(lexer: &mut Lexer<'_>, word: &str, expected: &'static str) -> Result<(), BvhError> {
    let t = token(lexer, expected)?;
    if t.is(word) {
        Ok(())
    } else {
        Err(unexpected(t, expected))
    }
}

/// A finite number within `f32` range (poses and offsets are `f32`).
fn in_f32_range(text: &[u8]) -> Option<f64> {
    parse_number(text).filter(|v| v.abs() <= f64::from(f32::MAX))
}

fn number(lexer: &mut Lexer<'_>, expected: &'static str) -> Result<f64, BvhError> {
    let t = token(lexer, expected)?;
    in_f32_range(t.text).ok_or_else(|| BvhError::BadNumber {
        line: t.line,
        col: t.col,
        expected,
        found: describe(t.text),
    })
}

fn offset(lexer: &mut Lexer<'_>) -> Result<Vec3, BvhError> {
    keyword(lexer, "OFFSET", "`OFFSET`")?;
    let x = number(lexer, "the X offset")?;
    let y = number(lexer, "the Y offset")?;
    let z = number(lexer, "the Z offset")?;
    Ok(Vec3::new(x as f32, y as f32, z as f32))
}

fn channel(t: Token<'_>) -> Result<Channel, BvhError> {
    const NAMES: [(&str, Channel); 6] = [
        ("Xposition", Channel::Xposition),
        ("Yposition", Channel::Yposition),
        ("Zposition", Channel::Zposition),
        ("Xrotation", Channel::Xrotation),
        ("Yrotation", Channel::Yrotation),
        ("Zrotation", Channel::Zrotation),
    ];
    NAMES
        .iter()
        .find(|(name, _)| t.is(name))
        .map(|&(_, c)| c)
        .ok_or_else(|| BvhError::UnknownChannel {
            line: t.line,
            col: t.col,
            name: describe(t.text),
        })
}

/// `CHANNELS n name…` (the keyword already consumed).
fn channels(lexer: &mut Lexer<'_>) -> Result<Vec<Channel>, BvhError> {
    const EXPECTED_COUNT: &str = "a channel count from 0 to 6";
    let t = token(lexer, EXPECTED_COUNT)?;
    let count = std::str::from_utf8(t.text)
        .ok()
        .and_then(|s| s.parse::<usize>().ok())
        .filter(|&n| n <= 6)
        .ok_or_else(|| unexpected(t, EXPECTED_COUNT))?;
    (0..count)
        .map(|_| channel(token(lexer, "a channel name")?))
        .collect()
}

/// `NAME {` after `ROOT`/`JOINT`, then `OFFSET` and an optional `CHANNELS` line.
fn joint_head(lexer: &mut Lexer<'_>, parent: Option<usize>) -> Result<Joint, BvhError> {
    let t = token(lexer, "a joint name")?;
    let name = std::str::from_utf8(t.text)
        .map_err(|_| BvhError::InvalidUtf8 {
            line: t.line,
            col: t.col,
        })?
        .to_owned();
    keyword(lexer, "{", "`{`")?;
    let offset = offset(lexer)?;
    let mut joint = Joint {
        name,
        parent,
        offset,
        channels: Vec::new(),
        end_site: None,
    };
    let mut peek = *lexer;
    if peek.next().is_some_and(|t| t.is("CHANNELS")) {
        *lexer = peek;
        joint.channels = channels(lexer)?;
    }
    Ok(joint)
}

fn parse_hierarchy(lexer: &mut Lexer<'_>) -> Result<Skeleton, BvhError> {
    keyword(lexer, "HIERARCHY", "`HIERARCHY`")?;
    keyword(lexer, "ROOT", "`ROOT`")?;
    let mut joints = vec![joint_head(lexer, None)?];
    // Indices of the joints whose `{` is open, innermost last.
    let mut open = vec![0_usize];
    while let Some(&current) = open.last() {
        const BODY: &str = "`JOINT`, `End Site` or `}`";
        let t = token(lexer, BODY)?;
        if t.is("JOINT") {
            if joints.len() >= MAX_JOINTS {
                return Err(BvhError::TooManyJoints {
                    line: t.line,
                    col: t.col,
                    max_joints: MAX_JOINTS,
                });
            }
            if open.len() >= MAX_NESTING_DEPTH {
                return Err(BvhError::TooDeep {
                    line: t.line,
                    col: t.col,
                    max_depth: MAX_NESTING_DEPTH,
                });
            }
            joints.push(joint_head(lexer, Some(current))?);
            open.push(joints.len() - 1);
        } else if t.is("End") {
            keyword(lexer, "Site", "`Site` after `End`")?;
            keyword(lexer, "{", "`{`")?;
            let end = offset(lexer)?;
            keyword(lexer, "}", "`}` closing the End Site")?;
            if joints[current].end_site.replace(end).is_some() {
                return Err(unexpected(t, "one End Site per joint"));
            }
        } else if t.is("}") {
            open.pop();
        } else {
            return Err(unexpected(t, BODY));
        }
    }
    Ok(Skeleton { joints })
}

/// `MOTION`, `Frames: n`, `Frame Time: t`; returns the frame count, frame time and where the
/// count was.
fn parse_motion_header(lexer: &mut Lexer<'_>) -> Result<(usize, f64, (usize, usize)), BvhError> {
    keyword(lexer, "MOTION", "`MOTION` after the hierarchy")?;
    keyword(lexer, "Frames:", "`Frames:`")?;
    let t = token(lexer, "the frame count")?;
    let frames = std::str::from_utf8(t.text)
        .ok()
        .filter(|s| s.bytes().all(|b| b.is_ascii_digit()))
        .and_then(|s| s.parse::<usize>().ok())
        .ok_or_else(|| BvhError::FrameCount {
            line: t.line,
            col: t.col,
            found: describe(t.text),
        })?;
    if frames > MAX_FRAMES {
        return Err(BvhError::TooManyFrames {
            line: t.line,
            col: t.col,
            declared: frames,
            max_frames: MAX_FRAMES,
        });
    }
    let frames_at = (t.line, t.col);
    keyword(lexer, "Frame", "`Frame Time:`")?;
    keyword(lexer, "Time:", "`Time:` after `Frame`")?;
    let t = token(lexer, "the frame time")?;
    let frame_time_s =
        parse_number(t.text)
            .filter(|&s| s > 0.0)
            .ok_or_else(|| BvhError::FrameTime {
                line: t.line,
                col: t.col,
                found: describe(t.text),
            })?;
    Ok((frames, frame_time_s, frames_at))
}

/// `frames` rows of exactly `channel_count` numbers, one row per line (blank lines skipped).
fn parse_rows(
    lexer: &mut Lexer<'_>,
    frames: usize,
    channel_count: usize,
) -> Result<Vec<f64>, BvhError> {
    // Every value takes at least two bytes (a digit and a separator): never trust the header.
    let claimed = frames.saturating_mul(channel_count);
    let mut values = Vec::with_capacity(claimed.min(lexer.remaining() / 2 + 1));
    for frame in 0..frames {
        lexer.skip_space();
        if lexer.remaining() == 0 {
            let (line, col) = lexer.position();
            return Err(BvhError::MissingFrames {
                line,
                col,
                declared: frames,
                found: frame,
            });
        }
        for found in 0..channel_count {
            match lexer.next_number_on_line() {
                LineValue::Number(value) => values.push(value),
                LineValue::NotANumber(t) => {
                    return Err(BvhError::BadNumber {
                        line: t.line,
                        col: t.col,
                        expected: "a channel value",
                        found: describe(t.text),
                    });
                }
                LineValue::EndOfLine => {
                    let (line, col) = lexer.position();
                    return Err(BvhError::ValueCount {
                        line,
                        col,
                        frame,
                        expected: channel_count,
                        found,
                    });
                }
            }
        }
        if let Some(t) = lexer.next_on_line() {
            let mut found = channel_count + 1;
            while lexer.next_on_line().is_some() {
                found += 1;
            }
            return Err(BvhError::ValueCount {
                line: t.line,
                col: t.col,
                frame,
                expected: channel_count,
                found,
            });
        }
    }
    Ok(values)
}
