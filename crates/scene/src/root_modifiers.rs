//! Root modifiers of a character's source, declared in the scene (`root: (…)`): a yaw, an
//! offset, a time shift and a mirror, applied to every sample so one clip can serve two
//! characters facing each other, or a change of facing.
//!
//! Order: mirror, then yaw (about the vertical axis through the source's origin), then offset;
//! the time shift delays the performance (the character does at `t` what the source does at
//! `t − time_shift_s`; before `time_shift_s` it holds the first pose).
//!
//! **Mirror rule.** Each joint takes the motion of its partner: the joint whose name has its
//! side swapped in the same spelling, by the conventions of [`kdcap_mocap::naming`]
//! (`Left` ↔ `Right` anywhere, `mixamorig:LeftHand`, `LHipJoint` ↔ `RHipJoint`, `L_Knee`,
//! `thigh.L` ↔ `thigh.R`, `Hip_L`, CMU's `lfemur` ↔ `rfemur`). A joint without a partner in the
//! skeleton is its own. Motion is reflected across the
//! skeleton's sagittal plane: the vertical plane through the root's rest position whose
//! normal is the rest-pose direction from the right joints to their left partners (X when the
//! skeleton has no pairs). Rotations `R` become `M R M`; translations keep each joint's own
//! rest offset plus the reflected deviation of its partner's.

use glam::{Quat, Vec3};
use kdcap_mocap::naming;
use kdcap_mocap::{LiveSource, Pose, SampleBuffer, Skeleton};
use serde::{Deserialize, Serialize};

/// The largest time shift a scene may declare, seconds.
const MAX_TIME_SHIFT_S: f64 = 3600.0;

/// Why a character's root modifiers are refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RootModifierError {
    /// The yaw is not finite or more than ten turns.
    #[error("yaw_deg {0} must be finite, within ±3600°")]
    Yaw(f32),
    /// A component of the offset is out of range.
    #[error("offset_m {0}")]
    Offset(crate::limits::RangeError),
    /// The time shift is not finite or longer than an hour.
    #[error("time_shift_s {0} must be finite, within ±{MAX_TIME_SHIFT_S} s")]
    TimeShift(f64),
}

/// The root modifiers of one character (all optional; the default changes nothing).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RootModifiers {
    /// Turn about the vertical axis through the source's origin, degrees (positive turns +Z
    /// toward +X).
    pub yaw_deg: f32,
    /// Added to the root's position after the turn, metres `(x, y, z)`.
    pub offset_m: Vec3,
    /// Delay of the performance, seconds (negative: ahead).
    pub time_shift_s: f64,
    /// Swap left and right and reflect across the sagittal plane (see the module doc).
    pub mirror: bool,
}

impl RootModifiers {
    /// Whether these modifiers change nothing.
    pub fn is_identity(&self) -> bool {
        *self == Self::default()
    }

    /// Checks the values: finite, the time shift within an hour.
    pub fn validate(&self) -> Result<(), RootModifierError> {
        if !self.yaw_deg.is_finite() || self.yaw_deg.abs() > 3600.0 {
            return Err(RootModifierError::Yaw(self.yaw_deg));
        }
        crate::limits::POSITION_M
            .check_vec3(self.offset_m)
            .map_err(RootModifierError::Offset)?;
        if !(self.time_shift_s.is_finite() && self.time_shift_s.abs() <= MAX_TIME_SHIFT_S) {
            return Err(RootModifierError::TimeShift(self.time_shift_s));
        }
        Ok(())
    }

    /// `source` with these modifiers applied to its samples (`source` itself when they change
    /// nothing); `metres_per_unit` converts the offset into the source's units.
    pub fn wrap(&self, source: Box<dyn LiveSource>, metres_per_unit: f32) -> Box<dyn LiveSource> {
        if self.is_identity() {
            return source;
        }
        Box::new(ModifiedSource::new(source, *self, metres_per_unit))
    }
}

/// The partner of joint name `name` under the mirror rule (the swapped name, which may not
/// exist in the skeleton) and whether `name` is the left one.
fn partner_name(name: &str) -> Option<(String, bool)> {
    let side = naming::name_side(name)?;
    Some((naming::mirrored_name(name)?, side == naming::Side::Left))
}

/// The mirror of one skeleton: each joint's partner and the reflection.
#[derive(Debug, Clone)]
struct Mirror {
    partner: Vec<usize>,
    offsets: Vec<Vec3>,
    /// Unit normal of the sagittal plane (horizontal).
    normal: Vec3,
}

impl Mirror {
    fn new(skeleton: &Skeleton) -> Self {
        let mut lateral = Vec3::ZERO;
        let offsets: Vec<Vec3> = skeleton.joints.iter().map(|j| j.offset).collect();
        let rest = Pose {
            translations: offsets.clone(),
            rotations: vec![Quat::IDENTITY; offsets.len()],
        }
        .forward_kinematics(skeleton);
        let partner: Vec<usize> = (0..skeleton.joints.len())
            .map(|j| {
                let Some((name, is_left)) = partner_name(&skeleton.joints[j].name) else {
                    return j;
                };
                let Some(p) = skeleton.find(&name) else {
                    return j;
                };
                if is_left {
                    lateral += rest.positions[j] - rest.positions[p];
                }
                p
            })
            .collect();
        lateral.y = 0.0;
        let normal = lateral.try_normalize().unwrap_or(Vec3::X);
        Self {
            partner,
            offsets,
            normal,
        }
    }

    fn reflect(&self, v: Vec3) -> Vec3 {
        v - 2.0 * v.dot(self.normal) * self.normal
    }

    /// `M R M` for the reflection `M`: the axis becomes `−M·axis`, the angle stays.
    fn reflect_rotation(&self, q: Quat) -> Quat {
        let v = -self.reflect(Vec3::new(q.x, q.y, q.z));
        Quat::from_xyzw(v.x, v.y, v.z, q.w)
    }

    fn apply(&self, pose: &Pose, out: &mut Pose) {
        out.translations.clear();
        out.rotations.clear();
        for (j, &p) in self.partner.iter().enumerate() {
            let (Some(t), Some(q), Some(off_j), Some(off_p)) = (
                pose.translations.get(p),
                pose.rotations.get(p),
                self.offsets.get(j),
                self.offsets.get(p),
            ) else {
                continue;
            };
            out.translations.push(*off_j + self.reflect(*t - *off_p));
            out.rotations.push(self.reflect_rotation(*q));
        }
    }
}

/// The time to poll a source delayed by `shift_s` at `now_s`: `now_s − shift_s`, never
/// before 0 for a delay (before the shifted start the source is held at its first sample).
pub(crate) fn shifted_time(now_s: f64, shift_s: f64) -> f64 {
    let inner_now = now_s - shift_s;
    if shift_s > 0.0 {
        inner_now.max(0.0)
    } else {
        inner_now
    }
}

/// A live source with [`RootModifiers`] applied to its samples.
pub struct ModifiedSource {
    inner: Box<dyn LiveSource>,
    modifiers: RootModifiers,
    turn: Quat,
    offset: Vec3,
    mirror: Option<Mirror>,
    scratch: Pose,
}

impl ModifiedSource {
    /// Wraps `inner`; `metres_per_unit` converts the offset into its units.
    pub fn new(inner: Box<dyn LiveSource>, modifiers: RootModifiers, metres_per_unit: f32) -> Self {
        let mirror = modifiers.mirror.then(|| Mirror::new(inner.skeleton()));
        let scratch = Pose::rest(inner.skeleton());
        let unit = if metres_per_unit.is_finite() && metres_per_unit > 0.0 {
            metres_per_unit
        } else {
            1.0
        };
        Self {
            inner,
            modifiers,
            turn: Quat::from_rotation_y(modifiers.yaw_deg.to_radians()),
            offset: modifiers.offset_m / unit,
            mirror,
            scratch,
        }
    }

    fn modify(&mut self, pose: &mut Pose) {
        if let Some(mirror) = &self.mirror {
            mirror.apply(pose, &mut self.scratch);
            std::mem::swap(pose, &mut self.scratch);
        }
        if let (Some(t), Some(q)) = (pose.translations.first_mut(), pose.rotations.first_mut()) {
            *t = self.turn * *t + self.offset;
            *q = self.turn * *q;
        }
    }
}

impl LiveSource for ModifiedSource {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn skeleton(&self) -> &Skeleton {
        self.inner.skeleton()
    }

    fn source_counters(&self) -> kdcap_mocap::SourceCounters {
        self.inner.source_counters()
    }

    fn condition_counters(&self) -> Option<kdcap_mocap::ConditionCounters> {
        self.inner.condition_counters()
    }

    fn loop_seams(&self) -> u64 {
        self.inner.loop_seams()
    }

    fn poll(&mut self, now_s: f64, out: &mut SampleBuffer) {
        let shift = self.modifiers.time_shift_s;
        let inner_now = shifted_time(now_s, shift);
        let start = out.len();
        self.inner.poll(inner_now, out);
        for sample in &mut out[start..] {
            sample.capture_time_s += shift;
            self.modify(&mut sample.pose);
        }
    }
}

#[cfg(test)]
mod tests {
    use kdcap_performer::{DEFAULT_HEIGHT_M, Performance, Performer, joint};

    use super::*;

    const SCRIPT: &str = "[(at: 0.0, action: Idle()), (at: 0.6, action: Walk(speed_m_s: 1.0, \
        heading_deg: 30)), (at: 4.0, action: Reach(hands: Right, target: (-0.4, 1.4, 2.0))), \
        (at: 5.0, action: End)]";

    fn performer() -> Box<dyn LiveSource> {
        let performance = Performance::from_ron(SCRIPT, DEFAULT_HEIGHT_M).unwrap();
        Box::new(Performer::new("p", performance, 120.0))
    }

    /// Every sample of `source` polled every 1/120 s for 5 s.
    fn samples(mut source: Box<dyn LiveSource>) -> SampleBuffer {
        let mut out = SampleBuffer::new();
        for k in 0..=600 {
            source.poll(f64::from(k) / 120.0, &mut out);
        }
        out
    }

    fn world(skeleton: &Skeleton, pose: &Pose) -> Vec<Vec3> {
        pose.forward_kinematics(skeleton).positions
    }

    #[test]
    fn yaw_180_turns_the_root_path() {
        let skeleton = performer().skeleton().clone();
        let plain = samples(performer());
        let turned = samples(
            RootModifiers {
                yaw_deg: 180.0,
                ..RootModifiers::default()
            }
            .wrap(performer(), 1.0),
        );
        assert_eq!(plain.len(), turned.len());
        let travelled = plain[480].pose.translations[0] - plain[0].pose.translations[0];
        assert!(travelled.length() > 0.5, "{travelled}");
        for (a, b) in plain.iter().zip(&turned) {
            let (pa, pb) = (world(&skeleton, &a.pose), world(&skeleton, &b.pose));
            for (x, y) in pa.iter().zip(&pb) {
                let expected = Vec3::new(-x.x, x.y, -x.z);
                assert!(expected.distance(*y) < 1e-4, "{expected} vs {y}");
            }
        }
    }

    #[test]
    fn offset_shifts_every_joint_in_metres() {
        let skeleton = performer().skeleton().clone();
        let offset = Vec3::new(0.5, 0.0, 2.0);
        // A source in centimetres: the offset is converted into its units.
        let moved = samples(
            RootModifiers {
                offset_m: offset,
                ..RootModifiers::default()
            }
            .wrap(performer(), 0.5),
        );
        for (a, b) in samples(performer()).iter().zip(&moved) {
            let (pa, pb) = (world(&skeleton, &a.pose), world(&skeleton, &b.pose));
            for (x, y) in pa.iter().zip(&pb) {
                assert!((*x + offset / 0.5).distance(*y) < 1e-4);
            }
        }
    }

    #[test]
    fn mirror_twice_is_the_identity_and_once_swaps_the_hands() {
        let skeleton = performer().skeleton().clone();
        let mirror = Mirror::new(&skeleton);
        assert!(mirror.normal.distance(Vec3::X) < 1e-5, "{}", mirror.normal);
        assert_eq!(mirror.partner[joint::HAND[0]], joint::HAND[1]);
        assert_eq!(mirror.partner[joint::HEAD], joint::HEAD);
        for sample in samples(performer()).iter().step_by(40) {
            let (mut once, mut twice) = (Pose::rest(&skeleton), Pose::rest(&skeleton));
            mirror.apply(&sample.pose, &mut once);
            mirror.apply(&once, &mut twice);
            for (a, b) in sample.pose.translations.iter().zip(&twice.translations) {
                assert!(a.distance(*b) < 1e-5);
            }
            for (a, b) in sample.pose.rotations.iter().zip(&twice.rotations) {
                assert!(a.dot(*b).abs() > 1.0 - 1e-6);
            }
            // Once: the left hand goes where the right hand was, reflected (x → −x).
            let (p, m) = (world(&skeleton, &sample.pose), world(&skeleton, &once));
            let right = p[joint::HAND[1]];
            let expected = Vec3::new(-right.x, right.y, right.z);
            assert!(
                m[joint::HAND[0]].distance(expected) < 1e-4,
                "{expected} vs {}",
                m[joint::HAND[0]]
            );
        }
    }

    #[test]
    fn partner_names() {
        for (a, b) in [
            ("LeftUpLeg", "RightUpLeg"),
            ("RightHandIndex1", "LeftHandIndex1"),
            ("LHipJoint", "RHipJoint"),
            ("R_Knee", "L_Knee"),
            ("hand.L", "hand.R"),
            ("thigh_R", "thigh_L"),
            ("upperarm_left", "upperarm_right"),
            ("mixamorig:LeftToe_End", "mixamorig:RightToe_End"),
            ("lfemur", "rfemur"),
            ("Wrist_L", "Wrist_R"),
        ] {
            assert_eq!(partner_name(a).map(|p| p.0).as_deref(), Some(b), "{a}");
        }
        for solo in ["LowerBack", "Hips", "Neck1", "Root"] {
            assert_eq!(partner_name(solo), None, "{solo}");
        }
    }

    #[test]
    fn time_shift_delays_and_holds_the_first_pose() {
        let shift = 0.75;
        let delayed = samples(
            RootModifiers {
                time_shift_s: shift,
                ..RootModifiers::default()
            }
            .wrap(performer(), 1.0),
        );
        let performance = Performance::from_ron(SCRIPT, DEFAULT_HEIGHT_M).unwrap();
        let first = &delayed[0];
        assert!((first.capture_time_s - shift).abs() < 1e-9);
        for s in &delayed {
            let expected = performance.pose_at(s.capture_time_s - shift);
            assert_eq!(s.pose, expected, "at {}", s.capture_time_s);
            assert!(s.capture_time_s <= 5.0 + 1e-9);
        }
        assert!(delayed.len() < samples(performer()).len());
    }

    #[test]
    fn bad_values_are_refused() {
        for bad in [
            RootModifiers {
                yaw_deg: f32::NAN,
                ..RootModifiers::default()
            },
            RootModifiers {
                offset_m: Vec3::new(0.0, f32::INFINITY, 0.0),
                ..RootModifiers::default()
            },
            RootModifiers {
                time_shift_s: 1e9,
                ..RootModifiers::default()
            },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
        let far = RootModifiers {
            offset_m: Vec3::new(0.0, 1e5, 0.0),
            ..RootModifiers::default()
        };
        assert!(matches!(far.validate(), Err(RootModifierError::Offset(_))));
        assert_eq!(
            far.validate().unwrap_err().to_string(),
            "offset_m y: 100000 is outside [-10000, 10000] m"
        );
    }
}
