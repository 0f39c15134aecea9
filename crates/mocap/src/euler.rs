//! Conversion between a joint's BVH channel values and its local translation and rotation.
//!
//! Rotation channels compose in file order: `Zrotation Yrotation Xrotation` means
//! `R = Rz · Ry · Rx` (each about the joint's current local axis, angles in degrees in the file).
//! Each position channel replaces that component of the joint's OFFSET, for the root and for
//! non-root joints alike (the `MotionBuilder` convention for 6-channel joints).

use glam::{DMat3, DQuat, DVec3, Quat, Vec3};

use crate::Joint;

/// The rotation by `degrees` about `axis` (0 = X, 1 = Y, 2 = Z).
fn axis_rotation(axis: usize, degrees: f64) -> DQuat {
    let radians = degrees.to_radians();
    match axis {
        0 => DQuat::from_rotation_x(radians),
        1 => DQuat::from_rotation_y(radians),
        _ => DQuat::from_rotation_z(radians),
    }
}

/// The local translation and rotation of `joint` given its channel `values` (file order, file
/// units and degrees). `values` must hold one value per channel.
pub(crate) fn joint_local_from_values(joint: &Joint, values: &[f64]) -> (Vec3, Quat) {
    let mut translation = joint.offset.as_dvec3();
    let mut rotation = DQuat::IDENTITY;
    for (&channel, &value) in joint.channels.iter().zip(values) {
        if channel.is_position() {
            translation[channel.axis()] = value;
        } else {
            rotation *= axis_rotation(channel.axis(), value);
        }
    }
    (translation.as_vec3(), rotation.normalize().as_quat())
}

/// Why a rotation cannot be written in a joint's channel layout.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct UnsupportedRotationChannels;

/// Writes `translation` and `rotation` into `out` (one value per channel of `joint`, file
/// order), inverting [`joint_local_from_values`]. Joints with one rotation channel get the twist
/// about that axis; two distinct axes get the first two angles of the three-axis decomposition
/// (lossy by nature); repeated rotation axes are not supported.
pub(crate) fn joint_values_from_local(
    joint: &Joint,
    translation: Vec3,
    rotation: Quat,
    out: &mut [f64],
) -> Result<(), UnsupportedRotationChannels> {
    let mut axes = [0_usize; 3];
    let mut axis_count = 0;
    for channel in joint.channels.iter().filter(|c| !c.is_position()) {
        if axis_count == 3 || axes[..axis_count].contains(&channel.axis()) {
            return Err(UnsupportedRotationChannels);
        }
        axes[axis_count] = channel.axis();
        axis_count += 1;
    }
    let rotation = rotation.as_dquat().normalize();
    let angles = match axis_count {
        0 => [0.0; 3],
        1 => [twist_angle(rotation, axes[0]), 0.0, 0.0],
        2 => tait_bryan_angles(rotation, [axes[0], axes[1], 3 - axes[0] - axes[1]]),
        _ => tait_bryan_angles(rotation, axes),
    };
    let translation = translation.as_dvec3();
    let mut next_angle = 0;
    for (&channel, value) in joint.channels.iter().zip(out.iter_mut()) {
        *value = if channel.is_position() {
            translation[channel.axis()]
        } else {
            next_angle += 1;
            angles[next_angle - 1].to_degrees()
        };
    }
    Ok(())
}

/// The angle (radians) of the twist of `q` about `axis`.
fn twist_angle(q: DQuat, axis: usize) -> f64 {
    let component = DVec3::new(q.x, q.y, q.z)[axis];
    2.0 * component.atan2(q.w)
}

/// Angles `[a, b, c]` (radians) with `q = R_axes[0](a) · R_axes[1](b) · R_axes[2](c)`, for three
/// distinct axes.
fn tait_bryan_angles(q: DQuat, axes: [usize; 3]) -> [f64; 3] {
    let [i, j, k] = axes;
    let m = DMat3::from_quat(q);
    let at = |row: usize, col: usize| m.col(col)[row];
    // +1 for cyclic orders (XYZ, YZX, ZXY), −1 for the others.
    let sign = if (j + 3 - i) % 3 == 1 { 1.0 } else { -1.0 };
    let sin_b = (sign * at(i, k)).clamp(-1.0, 1.0);
    let b = sin_b.asin();
    if sin_b.abs() < 1.0 - 1e-12 {
        let a = (-sign * at(j, k)).atan2(at(k, k));
        let c = (-sign * at(i, j)).atan2(at(i, i));
        [a, b, c]
    } else {
        // Gimbal lock: only a ± c is determined; put it all in the first angle.
        let a = (sign * at(k, j)).atan2(at(j, j));
        [a, b, 0.0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Channel;
    use Channel::{Xposition, Xrotation, Yposition, Yrotation, Zposition, Zrotation};

    fn joint(channels: Vec<Channel>) -> Joint {
        Joint {
            name: "J".into(),
            parent: None,
            offset: Vec3::new(1.0, 2.0, 3.0),
            channels,
            end_site: None,
        }
    }

    fn same_rotation(a: Quat, b: Quat) -> bool {
        a.dot(b).abs() > 1.0 - 1e-6
    }

    #[test]
    fn zyx_channels_compose_in_file_order() {
        let j = joint(vec![Zrotation, Yrotation, Xrotation]);
        let (_, q) = joint_local_from_values(&j, &[30.0, 40.0, 50.0]);
        let expected = Quat::from_rotation_z(30_f32.to_radians())
            * Quat::from_rotation_y(40_f32.to_radians())
            * Quat::from_rotation_x(50_f32.to_radians());
        assert!(same_rotation(q, expected), "{q:?} vs {expected:?}");
    }

    #[test]
    fn position_channels_replace_offset_components() {
        let j = joint(vec![Yposition, Xrotation]);
        let (t, _) = joint_local_from_values(&j, &[7.0, 0.0]);
        assert_eq!(t, Vec3::new(1.0, 7.0, 3.0));
        let full = joint(vec![Xposition, Yposition, Zposition]);
        let (t, _) = joint_local_from_values(&full, &[4.0, 5.0, 6.0]);
        assert_eq!(t, Vec3::new(4.0, 5.0, 6.0));
    }

    #[test]
    fn every_rotation_order_round_trips_including_gimbal_lock() {
        let orders = [
            [Xrotation, Yrotation, Zrotation],
            [Xrotation, Zrotation, Yrotation],
            [Yrotation, Xrotation, Zrotation],
            [Yrotation, Zrotation, Xrotation],
            [Zrotation, Xrotation, Yrotation],
            [Zrotation, Yrotation, Xrotation],
        ];
        let angle_sets = [
            [10.0, 20.0, 30.0],
            [-170.0, 80.0, 95.0],
            [45.0, 90.0, 10.0],
            [45.0, -90.0, -30.0],
            [0.0, 0.0, 0.0],
            [179.0, -45.0, -179.0],
        ];
        for order in orders {
            let mut channels = vec![Xposition, Yposition, Zposition];
            channels.extend(order);
            let j = joint(channels);
            for angles in angle_sets {
                let values = [0.5, -1.5, 2.5, angles[0], angles[1], angles[2]];
                let (t, q) = joint_local_from_values(&j, &values);
                let mut back = [0.0; 6];
                joint_values_from_local(&j, t, q, &mut back).unwrap();
                let (t2, q2) = joint_local_from_values(&j, &back);
                assert_eq!(t, t2);
                assert!(
                    same_rotation(q, q2),
                    "{order:?} {angles:?}: {q:?} vs {q2:?} via {back:?}"
                );
                if angles[1].abs() < 89.0 {
                    for (a, b) in values.iter().zip(&back) {
                        assert!((a - b).abs() < 1e-3, "{order:?}: {values:?} vs {back:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn single_axis_joint_gets_the_twist() {
        let j = joint(vec![Yrotation]);
        let (t, q) = joint_local_from_values(&j, &[-120.0]);
        let mut back = [0.0];
        joint_values_from_local(&j, t, q, &mut back).unwrap();
        assert!((back[0] + 120.0).abs() < 1e-4, "{back:?}");
    }

    #[test]
    fn repeated_axes_are_reported() {
        let j = joint(vec![Zrotation, Xrotation, Zrotation]);
        let mut out = [0.0; 3];
        assert_eq!(
            joint_values_from_local(&j, Vec3::ZERO, Quat::IDENTITY, &mut out),
            Err(UnsupportedRotationChannels)
        );
    }
}
