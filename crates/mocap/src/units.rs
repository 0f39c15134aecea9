//! Length units of motion files: detect metres-per-unit from the skeleton's standing height.
//!
//! BVH has no unit field. Files come in metres, centimetres, millimetres, inches, or the CMU
//! database's own unit (about 0.0565 m). The skeleton's rest-pose height in file units,
//! compared with an assumed human height, tells them apart: the candidates are 2.2× or more
//! apart, so a performer between 1.2 m and 2.2 m tall is classified correctly.

use glam::Vec3;

use crate::{Pose, Skeleton};

/// The human height the detection assumes, metres.
pub const ASSUMED_HEIGHT_M: f64 = 1.7;

/// Heights (metres) that are plausible for a person, so a file whose height in units falls here
/// is taken to be in metres.
const PLAUSIBLE_METRES: std::ops::RangeInclusive<f64> = 0.8..=2.5;

/// A length unit a motion file may be written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum LengthUnit {
    /// Metres (e.g. the `scaled_` CMU files).
    Metres,
    /// Centimetres (`MotionBuilder`, Mixamo, most BVH exports).
    Centimetres,
    /// Millimetres (optical systems' raw exports).
    Millimetres,
    /// Inches (older Biovision files).
    Inches,
    /// The CMU database's unscaled unit, about 0.0565 m (1/0.45 inch, roughly).
    CmuUnits,
}

impl LengthUnit {
    /// Every unit, in detection preference order after metres.
    pub const ALL: [Self; 5] = [
        Self::Metres,
        Self::Centimetres,
        Self::Millimetres,
        Self::Inches,
        Self::CmuUnits,
    ];

    /// Metres per one unit.
    pub fn metres_per_unit(self) -> f64 {
        match self {
            Self::Metres => 1.0,
            Self::Centimetres => 0.01,
            Self::Millimetres => 0.001,
            Self::Inches => 0.0254,
            Self::CmuUnits => 0.0565,
        }
    }

    /// The short name used in output and on the command line (`m`, `cm`, `mm`, `in`, `cmu`).
    pub fn short_name(self) -> &'static str {
        match self {
            Self::Metres => "m",
            Self::Centimetres => "cm",
            Self::Millimetres => "mm",
            Self::Inches => "in",
            Self::CmuUnits => "cmu",
        }
    }

    /// The unit called `name` (a [`LengthUnit::short_name`]), if any.
    pub fn from_short_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|u| u.short_name() == name)
    }
}

/// How a clip's file units map to metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitScale {
    /// Metres per file unit.
    pub metres_per_unit: f64,
    /// The unit recognised, or `None` for an explicit scale that matches no known unit.
    pub unit: Option<LengthUnit>,
    /// Whether the scale was detected (rather than given).
    pub detected: bool,
}

impl UnitScale {
    /// The scale detected from `skeleton`'s standing height ([`standing_height_units`]).
    ///
    /// A height already plausible in metres (0.8–2.5) means metres; otherwise the unit that
    /// makes the height closest to [`ASSUMED_HEIGHT_M`] (in ratio) wins. A degenerate skeleton
    /// (zero height) is taken to be in metres.
    pub fn detect(skeleton: &Skeleton) -> Self {
        let height = standing_height_units(skeleton);
        let unit = if height <= 0.0 || PLAUSIBLE_METRES.contains(&height) {
            LengthUnit::Metres
        } else {
            let misfit =
                |u: LengthUnit| (height * u.metres_per_unit() / ASSUMED_HEIGHT_M).ln().abs();
            LengthUnit::ALL
                .into_iter()
                .skip(1)
                .min_by(|a, b| misfit(*a).total_cmp(&misfit(*b)))
                .unwrap_or(LengthUnit::Metres)
        };
        Self::from_unit(unit, true)
    }

    /// The scale of a known unit.
    pub fn from_unit(unit: LengthUnit, detected: bool) -> Self {
        Self {
            metres_per_unit: unit.metres_per_unit(),
            unit: Some(unit),
            detected,
        }
    }

    /// An explicit override of `metres_per_unit` (recognised as a unit when it is one exactly).
    pub fn explicit(metres_per_unit: f64) -> Self {
        Self {
            metres_per_unit,
            unit: LengthUnit::ALL
                .into_iter()
                .find(|u| u.metres_per_unit() == metres_per_unit),
            detected: false,
        }
    }
}

/// The skeleton's standing height in file units: the rest pose's extent along its up axis, end
/// sites included. The up axis is Y unless the rest pose is clearly taller along Z (Z-up files).
pub fn standing_height_units(skeleton: &Skeleton) -> f64 {
    let world = Pose::rest(skeleton).forward_kinematics(skeleton);
    let mut min = Vec3::INFINITY;
    let mut max = Vec3::NEG_INFINITY;
    for (j, joint) in skeleton.joints.iter().enumerate() {
        let p = world.positions[j];
        min = min.min(p);
        max = max.max(p);
        if let Some(end) = joint.end_site {
            let e = p + world.rotations[j] * end;
            min = min.min(e);
            max = max.max(e);
        }
    }
    if skeleton.joints.is_empty() {
        return 0.0;
    }
    let extent = (max - min).as_dvec3();
    if extent.z > 1.5 * extent.y {
        extent.z
    } else {
        extent.y
    }
}

/// The skeleton's standing height in metres under `scale`.
pub fn standing_height_m(skeleton: &Skeleton, scale: UnitScale) -> f64 {
    standing_height_units(skeleton) * scale.metres_per_unit
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Joint;

    /// A stick figure `height` units tall: a root, a head above it and a foot below.
    fn stick(height: f32) -> Skeleton {
        let joint = |name: &str, parent, y: f32| Joint {
            name: name.into(),
            parent,
            offset: Vec3::new(0.0, y, 0.0),
            channels: vec![],
            end_site: None,
        };
        let mut head = joint("Head", Some(0), 0.4 * height);
        head.end_site = Some(Vec3::new(0.0, 0.1 * height, 0.0));
        Skeleton {
            joints: vec![
                joint("Hips", None, 0.0),
                head,
                joint("Foot", Some(0), -0.5 * height),
            ],
        }
    }

    #[test]
    fn height_includes_end_sites() {
        assert!((standing_height_units(&stick(30.0)) - 30.0).abs() < 1e-4);
    }

    #[test]
    fn each_unit_is_recognised_for_plausible_people() {
        for unit in LengthUnit::ALL {
            for height_m in [1.3, 1.7, 2.0] {
                let skeleton = stick((height_m / unit.metres_per_unit()) as f32);
                let scale = UnitScale::detect(&skeleton);
                assert_eq!(scale.unit, Some(unit), "{height_m} m in {unit:?}");
                assert!(scale.detected);
                assert!((standing_height_m(&skeleton, scale) - height_m).abs() < 1e-3);
            }
        }
    }

    #[test]
    fn explicit_scale_overrides_and_names_known_units() {
        assert_eq!(
            UnitScale::explicit(0.01).unit,
            Some(LengthUnit::Centimetres)
        );
        let odd = UnitScale::explicit(0.5);
        assert_eq!(
            (odd.unit, odd.detected, odd.metres_per_unit),
            (None, false, 0.5)
        );
        assert_eq!(
            LengthUnit::from_short_name("cmu"),
            Some(LengthUnit::CmuUnits)
        );
        assert_eq!(LengthUnit::from_short_name("furlong"), None);
    }

    #[test]
    fn empty_skeleton_is_metres() {
        let scale = UnitScale::detect(&Skeleton { joints: vec![] });
        assert_eq!(scale.unit, Some(LengthUnit::Metres));
    }
}
