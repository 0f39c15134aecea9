//! Slalom gates: a gate is passed the first time the watched object's centre of mass is
//! inside the gate's shape.

use glam::{Quat, Vec3};

use super::metrics::GateReport;
use super::spec::{GateSpec, ShapeSpec};

/// A gate's watch and when it was passed.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct GateState {
    pub(crate) watch: String,
    passed_at_s: Option<f64>,
}

impl GateState {
    pub(crate) fn new(spec: &GateSpec) -> Self {
        Self {
            watch: spec.watch.clone(),
            passed_at_s: None,
        }
    }

    /// Notes a pass at `now_s` if `point` (world) is inside `shape` posed at
    /// (`position`, `rotation`).
    pub(crate) fn observe(
        &mut self,
        shape: &ShapeSpec,
        (position, rotation): (Vec3, Quat),
        point: Vec3,
        now_s: f64,
    ) {
        if self.passed_at_s.is_none() && contains(shape, rotation.inverse() * (point - position)) {
            self.passed_at_s = Some(now_s);
        }
    }

    pub(crate) fn report(&self) -> GateReport {
        GateReport {
            watch: self.watch.clone(),
            passed: self.passed_at_s.is_some(),
            passed_at_s: self.passed_at_s,
        }
    }
}

/// Whether `p` (in the shape's frame) is inside `shape`; a mesh counts by its bounding
/// sphere's stand-in, a unit sphere times its scale.
fn contains(shape: &ShapeSpec, p: Vec3) -> bool {
    match shape {
        ShapeSpec::Box { half_extents_m } => p.abs().cmple(*half_extents_m).all(),
        ShapeSpec::Sphere { radius_m } => p.length() <= *radius_m,
        ShapeSpec::Capsule {
            half_height_m,
            radius_m,
        } => {
            p.with_y(p.y.clamp(-half_height_m, *half_height_m))
                .distance(p)
                <= *radius_m
        }
        ShapeSpec::Mesh { scale, .. } => p.length() <= *scale,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_gate_is_passed_once_when_the_point_enters_it() {
        let shape = ShapeSpec::Box {
            half_extents_m: Vec3::new(1.0, 1.0, 0.1),
        };
        let mut gate = GateState::new(&GateSpec {
            watch: "glider".into(),
        });
        let pose = (Vec3::new(0.0, 1.0, 5.0), Quat::from_rotation_y(0.3));
        gate.observe(&shape, pose, Vec3::new(0.0, 1.0, 4.0), 1.0);
        assert!(!gate.report().passed);
        gate.observe(&shape, pose, Vec3::new(0.2, 1.5, 5.0), 2.0);
        gate.observe(&shape, pose, Vec3::new(0.0, 1.0, 5.0), 3.0);
        assert_eq!(gate.report().passed_at_s, Some(2.0));
        assert!(contains(
            &ShapeSpec::Capsule {
                half_height_m: 1.0,
                radius_m: 0.5
            },
            Vec3::new(0.4, 1.2, 0.0)
        ));
    }
}
