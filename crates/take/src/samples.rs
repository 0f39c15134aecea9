//! `inputs/<character>.samples`: every sample a character's source delivered, poll by poll,
//! in a compact little-endian binary format (see `FORMAT.md`), and [`RecordedSource`], the
//! live source that delivers them again.

use std::fs::File;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use glam::{Quat, Vec3};
use kdcap_mocap::{
    Clip, LiveSource, Pose, Sample, SampleBuffer, Skeleton, parse_bvh, to_bvh_string,
};

use crate::TakeError;
use crate::integrity::{FileDigest, RunningDigest};

/// The first bytes of a samples file.
pub const SAMPLES_MAGIC: &[u8; 8] = b"KDCAPSMP";
/// The format version this crate writes and reads.
pub const SAMPLES_VERSION: u32 = 1;
/// The tag byte that starts every poll record.
const POLL_TAG: u8 = b'P';
/// Bytes of a sample without its pose vectors: sequence, capture time, two counts.
const SAMPLE_FIXED_BYTES: usize = 8 + 8 + 4 + 4;

/// What a character's source is, as recorded in the header of its samples file.
#[derive(Debug, Clone, PartialEq)]
pub struct SourceHeader {
    /// The source's name (`default.ron`, `udp:9763`).
    pub name: String,
    /// Metres per skeleton unit the character was built with (before its scale).
    pub metres_per_unit: f32,
    /// One pass through the performance, seconds (the default run length).
    pub duration_s: f64,
    /// The skeleton every sample is on.
    pub skeleton: Skeleton,
}

/// One poll that delivered samples: the poll's time on the simulation clock and the samples.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedPoll {
    /// When the poll happened, seconds of simulated time.
    pub time_s: f64,
    /// The samples, as delivered (bad ones included).
    pub samples: Vec<Sample>,
}

/// A samples file read back.
#[derive(Debug, Clone, PartialEq)]
pub struct SamplesFile {
    /// The header.
    pub header: SourceHeader,
    /// Every poll with samples, in order.
    pub polls: Vec<RecordedPoll>,
    /// Whether the file ended inside a record (a take cut short by a crash): the incomplete
    /// record is left out.
    pub truncated: bool,
}

impl SamplesFile {
    /// Reads the samples file at `path` (at most [`crate::MAX_SAMPLES_BYTES`]).
    pub fn read(path: &Path) -> Result<Self, TakeError> {
        let bytes = crate::integrity::read_limited(path, crate::MAX_SAMPLES_BYTES)?;
        Self::parse(&bytes, path)
    }

    /// Parses samples-file `bytes`; `origin` names the file in errors.
    pub fn parse(bytes: &[u8], origin: &Path) -> Result<Self, TakeError> {
        let mut r = Reader { bytes, at: 0 };
        let bad = |at: usize, what: &str| TakeError::format(origin, format!("byte {at}: {what}"));
        if r.take(8) != Some(SAMPLES_MAGIC.as_slice()) {
            return Err(bad(0, "not a kdcap samples file (no KDCAPSMP magic)"));
        }
        let version = r.u32().ok_or_else(|| bad(r.at, "truncated header"))?;
        if version != SAMPLES_VERSION {
            return Err(bad(
                8,
                &format!("format version {version}, expected {SAMPLES_VERSION}"),
            ));
        }
        let header = (|| {
            let metres_per_unit = f32::from_bits(r.u32()?);
            let duration_s = f64::from_bits(r.u64()?);
            let name = r.string()?;
            let skeleton_text = r.string()?;
            Some((metres_per_unit, duration_s, name, skeleton_text))
        })();
        let (metres_per_unit, duration_s, name, skeleton_text) =
            header.ok_or_else(|| bad(r.at, "truncated or non-UTF-8 header"))?;
        let skeleton = parse_bvh(&skeleton_text)
            .map_err(|e| bad(r.at, &format!("skeleton: {e}")))?
            .skeleton()
            .clone();
        let mut polls = Vec::new();
        let mut truncated = false;
        while r.at < bytes.len() {
            let start = r.at;
            match r.poll() {
                Ok(Some(poll)) => polls.push(poll),
                Ok(None) => {
                    truncated = true;
                    break;
                }
                Err(what) => return Err(bad(start, what)),
            }
        }
        Ok(Self {
            header: SourceHeader {
                name,
                metres_per_unit,
                duration_s,
                skeleton,
            },
            polls,
            truncated,
        })
    }

    /// The number of samples in all polls.
    pub fn sample_count(&self) -> usize {
        self.polls.iter().map(|p| p.samples.len()).sum()
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let end = self.at.checked_add(n)?;
        let slice = self.bytes.get(self.at..end)?;
        self.at = end;
        Some(slice)
    }

    fn remaining(&self) -> usize {
        self.bytes.len() - self.at
    }

    fn u32(&mut self) -> Option<u32> {
        self.take(4)?.try_into().ok().map(u32::from_le_bytes)
    }

    fn u64(&mut self) -> Option<u64> {
        self.take(8)?.try_into().ok().map(u64::from_le_bytes)
    }

    fn f32(&mut self) -> Option<f32> {
        self.u32().map(f32::from_bits)
    }

    fn string(&mut self) -> Option<String> {
        let n = self.u32()? as usize;
        String::from_utf8(self.take(n)?.to_vec()).ok()
    }

    /// One poll record: `Ok(None)` where the bytes end inside it, `Err` where it is malformed.
    fn poll(&mut self) -> Result<Option<RecordedPoll>, &'static str> {
        let Some(tag) = self.take(1) else {
            return Ok(None);
        };
        if tag != [POLL_TAG] {
            return Err("expected a poll record (tag `P`)");
        }
        let (Some(time), Some(count)) = (self.u64(), self.u32()) else {
            return Ok(None);
        };
        // Never allocate from a count the bytes can't hold.
        let count = count as usize;
        let mut samples = Vec::with_capacity(count.min(self.remaining() / SAMPLE_FIXED_BYTES));
        for _ in 0..count {
            match self.sample() {
                Some(s) => samples.push(s),
                None => return Ok(None),
            }
        }
        Ok(Some(RecordedPoll {
            time_s: f64::from_bits(time),
            samples,
        }))
    }

    fn sample(&mut self) -> Option<Sample> {
        let sequence = self.u64()?;
        let capture_time_s = f64::from_bits(self.u64()?);
        let nt = self.u32()? as usize;
        let nr = self.u32()? as usize;
        if nt.checked_mul(12)?.checked_add(nr.checked_mul(16)?)? > self.remaining() {
            return None;
        }
        let mut translations = Vec::with_capacity(nt);
        for _ in 0..nt {
            translations.push(Vec3::new(self.f32()?, self.f32()?, self.f32()?));
        }
        let mut rotations = Vec::with_capacity(nr);
        for _ in 0..nr {
            rotations.push(Quat::from_xyzw(
                self.f32()?,
                self.f32()?,
                self.f32()?,
                self.f32()?,
            ));
        }
        Some(Sample {
            sequence,
            capture_time_s,
            pose: Pose {
                translations,
                rotations,
            },
        })
    }
}

/// Appends polls to a samples file; bytes wait in memory until [`SamplesWriter::flush`].
#[derive(Debug)]
pub struct SamplesWriter {
    path: PathBuf,
    file: File,
    pending: Vec<u8>,
    bytes_written: u64,
    digest: RunningDigest,
}

impl SamplesWriter {
    /// Creates (truncates) the file at `path` and writes the header at once.
    pub fn create(path: &Path, header: &SourceHeader) -> Result<Self, TakeError> {
        let file = File::create(path).map_err(|e| TakeError::io(path, e))?;
        let mut pending = Vec::with_capacity(64 * 1024);
        pending.extend_from_slice(SAMPLES_MAGIC);
        pending.extend_from_slice(&SAMPLES_VERSION.to_le_bytes());
        pending.extend_from_slice(&header.metres_per_unit.to_bits().to_le_bytes());
        pending.extend_from_slice(&header.duration_s.to_bits().to_le_bytes());
        put_string(&mut pending, &header.name);
        // A clip without frames writes just the hierarchy; it reads back bit for bit.
        let skeleton_text = Clip::new(header.skeleton.clone(), 1.0, Vec::new())
            .map(|c| to_bvh_string(&c))
            .map_err(|e| TakeError::format(path, format!("skeleton: {e}")))?;
        put_string(&mut pending, &skeleton_text);
        let mut writer = Self {
            path: path.to_owned(),
            file,
            pending,
            bytes_written: 0,
            digest: RunningDigest::default(),
        };
        writer.flush()?;
        Ok(writer)
    }

    /// Queues one poll (nothing for a poll without samples).
    pub fn record_poll(&mut self, time_s: f64, samples: &[Sample]) {
        if samples.is_empty() {
            return;
        }
        let out = &mut self.pending;
        out.push(POLL_TAG);
        out.extend_from_slice(&time_s.to_bits().to_le_bytes());
        out.extend_from_slice(&(samples.len() as u32).to_le_bytes());
        for s in samples {
            out.extend_from_slice(&s.sequence.to_le_bytes());
            out.extend_from_slice(&s.capture_time_s.to_bits().to_le_bytes());
            out.extend_from_slice(&(s.pose.translations.len() as u32).to_le_bytes());
            out.extend_from_slice(&(s.pose.rotations.len() as u32).to_le_bytes());
            for t in &s.pose.translations {
                for v in t.to_array() {
                    out.extend_from_slice(&v.to_bits().to_le_bytes());
                }
            }
            for q in &s.pose.rotations {
                for v in q.to_array() {
                    out.extend_from_slice(&v.to_bits().to_le_bytes());
                }
            }
        }
    }

    /// Writes the queued polls to the file.
    pub fn flush(&mut self) -> Result<(), TakeError> {
        self.file
            .write_all(&self.pending)
            .map_err(|e| TakeError::io(&self.path, e))?;
        self.bytes_written += self.pending.len() as u64;
        self.digest.update(&self.pending);
        self.pending.clear();
        Ok(())
    }

    /// Bytes written to the file so far.
    pub fn bytes_written(&self) -> u64 {
        self.bytes_written
    }

    /// The SHA-256 of what was written so far, for the take's file `name`.
    pub(crate) fn digest(&self, name: &str) -> FileDigest {
        self.digest.digest(name)
    }
}

fn put_string(out: &mut Vec<u8>, s: &str) {
    out.extend_from_slice(&(s.len() as u32).to_le_bytes());
    out.extend_from_slice(s.as_bytes());
}

/// A live source that delivers a samples file again: each poll at `now_s` delivers every
/// recorded poll at or before `now_s` not yet delivered. Polled at the recorded times (a
/// replay with the same physics step), it delivers exactly what the recording saw.
#[derive(Debug, Clone)]
pub struct RecordedSource {
    name: String,
    skeleton: Skeleton,
    polls: Vec<RecordedPoll>,
    next: usize,
}

impl RecordedSource {
    /// The source of a samples file read back.
    pub fn new(file: SamplesFile) -> Self {
        Self {
            name: file.header.name,
            skeleton: file.header.skeleton,
            polls: file.polls,
            next: 0,
        }
    }
}

impl LiveSource for RecordedSource {
    fn name(&self) -> &str {
        &self.name
    }

    fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    fn poll(&mut self, now_s: f64, out: &mut SampleBuffer) {
        while let Some(poll) = self.polls.get(self.next) {
            if poll.time_s > now_s {
                break;
            }
            for sample in &poll.samples {
                out.push_copy(sample);
            }
            self.next += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use kdcap_mocap::{Channel, Joint};

    use super::*;

    fn header() -> SourceHeader {
        SourceHeader {
            name: "test".into(),
            metres_per_unit: 0.056_444,
            duration_s: 1.0 / 3.0,
            skeleton: Skeleton {
                joints: vec![
                    Joint {
                        name: "Hips".into(),
                        parent: None,
                        offset: Vec3::new(0.1, 0.2, 0.3),
                        channels: vec![Channel::Xposition, Channel::Zrotation],
                        end_site: None,
                    },
                    Joint {
                        name: "Head".into(),
                        parent: Some(0),
                        offset: Vec3::new(0.0, 1.0 / 3.0, 0.0),
                        channels: vec![Channel::Xrotation],
                        end_site: Some(Vec3::Y),
                    },
                ],
            },
        }
    }

    fn sample(k: u64) -> Sample {
        let x = k as f32 / 7.0;
        Sample {
            sequence: k,
            capture_time_s: k as f64 / 120.0,
            pose: Pose {
                translations: vec![Vec3::new(x, 1.0, -x), Vec3::new(0.0, 1.0 / 3.0, 0.0)],
                rotations: vec![
                    Quat::from_rotation_y(x),
                    Quat::from_xyzw(f32::NAN, 0.0, 0.0, 1.0),
                ],
            },
        }
    }

    #[test]
    fn polls_read_back_bit_for_bit_and_a_cut_file_keeps_whole_records() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.samples");
        let mut w = SamplesWriter::create(&path, &header()).unwrap();
        w.record_poll(0.0, &[sample(0)]);
        w.record_poll(0.1, &[]);
        w.record_poll(1.0 / 480.0, &[sample(1), sample(2)]);
        w.flush().unwrap();
        let back = SamplesFile::read(&path).unwrap();
        assert_eq!(back.header.name, "test");
        assert_eq!(
            back.header.metres_per_unit.to_bits(),
            0.056_444_f32.to_bits()
        );
        assert_eq!(back.header.skeleton, header().skeleton);
        assert_eq!(back.polls.len(), 2, "the empty poll is not stored");
        assert!(!back.truncated);
        let got = &back.polls[1];
        assert_eq!(got.time_s.to_bits(), (1.0_f64 / 480.0).to_bits());
        assert_eq!(got.samples.len(), 2);
        // NaN compares unequal: compare bit patterns.
        let bits = |s: &Sample| {
            s.pose
                .rotations
                .iter()
                .flat_map(|q| q.to_array().map(f32::to_bits))
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&got.samples[1]), bits(&sample(2)));
        assert_eq!(
            got.samples[1].pose.translations,
            sample(2).pose.translations
        );

        let bytes = std::fs::read(&path).unwrap();
        let cut = SamplesFile::parse(&bytes[..bytes.len() - 5], &path).unwrap();
        assert!(cut.truncated);
        assert_eq!(cut.polls.len(), 1);
        let err = SamplesFile::parse(b"KDCAPSMX", &path)
            .unwrap_err()
            .to_string();
        assert!(err.contains("a.samples") && err.contains("magic"), "{err}");
    }

    #[test]
    fn recorded_source_delivers_each_poll_once_at_its_time() {
        let polls = vec![
            RecordedPoll {
                time_s: 0.0,
                samples: vec![sample(0)],
            },
            RecordedPoll {
                time_s: 0.5,
                samples: vec![sample(1), sample(2)],
            },
            RecordedPoll {
                time_s: 1.0,
                samples: vec![sample(3)],
            },
        ];
        let mut source = RecordedSource::new(SamplesFile {
            header: header(),
            polls,
            truncated: false,
        });
        let mut out = SampleBuffer::new();
        source.poll(0.0, &mut out);
        assert_eq!(out.len(), 1);
        source.poll(0.4, &mut out);
        assert_eq!(out.len(), 1);
        source.poll(2.0, &mut out);
        assert_eq!(
            out.iter().map(|s| s.sequence).collect::<Vec<_>>(),
            [0, 1, 2, 3]
        );
        source.poll(3.0, &mut out);
        assert_eq!(out.len(), 4);
    }
}
