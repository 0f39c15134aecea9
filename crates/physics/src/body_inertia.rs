//! Segment inertias cached for the per-step servos: the body-frame tensor and its inverse,
//! and for capsules (two equal transverse moments) the axial form that turns into world axes
//! without matrix products: `I = t·E + (a − t)·u·uᵀ` with `u` the capsule's world axis.

use glam::{DMat3, DVec3, Mat3, Quat, Vec3};

use crate::SegmentSpec;

/// One segment's inertia about its COM.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CachedInertia {
    /// Body frame, kg·m².
    pub body: DMat3,
    /// Its inverse, 1/(kg·m²).
    pub inverse_body: DMat3,
    /// The symmetry axis in the body frame with the (transverse, axial) moments, where the
    /// two transverse moments are equal.
    axial: Option<(Vec3, f64, f64)>,
}

impl CachedInertia {
    pub fn new(segment: &SegmentSpec) -> Self {
        let body = segment.inertia_in_body_kg_m2();
        let moments = segment.principal_inertia_kg_m2;
        let axial = (moments.x == moments.z && moments.x > 0.0 && moments.y > 0.0).then(|| {
            (
                (segment.shape_in_body() * Vec3::Y).normalize(),
                f64::from(moments.x),
                f64::from(moments.y),
            )
        });
        Self {
            body,
            inverse_body: body.inverse(),
            axial,
        }
    }

    /// World inertia of the body at `rotation`, kg·m².
    pub fn world(&self, rotation: Quat) -> DMat3 {
        if let Some((axis, transverse, axial)) = self.axial {
            let u = (rotation * axis).as_dvec3();
            DMat3::from_diagonal(DVec3::splat(transverse)) + outer(u, u) * (axial - transverse)
        } else {
            let r = DMat3::from_quat(rotation.as_dquat());
            r * self.body * r.transpose()
        }
    }

    /// World inverse inertia of the body at `rotation`, f32, 1/(kg·m²).
    pub fn world_inverse(&self, rotation: Quat) -> Mat3 {
        if let Some((axis, transverse, axial)) = self.axial {
            let u = rotation * axis;
            let (t, a) = ((1.0 / transverse) as f32, (1.0 / axial) as f32);
            Mat3::from_diagonal(Vec3::splat(t))
                + Mat3::from_cols(u * u.x, u * u.y, u * u.z) * (a - t)
        } else {
            let r = Mat3::from_quat(rotation);
            r * self.inverse_body.as_mat3() * r.transpose()
        }
    }
}

fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn capsule_like(general: bool) -> CachedInertia {
        let rotation = Quat::from_rotation_arc(Vec3::Y, Vec3::new(0.3, 0.8, -0.5).normalize());
        let r = DMat3::from_quat(rotation.as_dquat());
        let body = r * DMat3::from_diagonal(DVec3::new(0.02, 0.005, 0.02)) * r.transpose();
        CachedInertia {
            body,
            inverse_body: body.inverse(),
            axial: (!general).then(|| (rotation * Vec3::Y, 0.02, 0.005)),
        }
    }

    #[test]
    fn the_axial_form_is_the_rotated_tensor() {
        let q = Quat::from_euler(glam::EulerRot::YXZ, 0.7, -1.1, 2.3);
        let (fast, general) = (capsule_like(false), capsule_like(true));
        let difference = fast.world(q) - general.world(q);
        let worst = difference
            .abs()
            .to_cols_array()
            .into_iter()
            .fold(0.0, f64::max);
        // The axis is rotated in f32: agreement to f32 precision of the 0.02 kg·m² moment.
        assert!(worst < 0.02 * 1e-6, "{worst}");
        let inverse = fast.world_inverse(q) - general.world_inverse(q);
        assert!(
            inverse.abs().to_cols_array().iter().all(|d| *d < 1e-2),
            "{inverse}"
        );
        let identity = fast.world_inverse(q) * fast.world(q).as_mat3();
        assert!(identity.abs_diff_eq(Mat3::IDENTITY, 1e-4), "{identity}");
    }
}
