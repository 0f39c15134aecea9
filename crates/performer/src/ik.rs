//! Analytic two-bone inverse kinematics with a hinge middle joint (knee, elbow).

use glam::{Mat3, Quat, Vec3};

/// A two-bone limb in its rest frame: both bones point along `rest_dir` at rest (a straight
/// limb), and the middle joint is a hinge about `hinge_axis` (in the upper bone's frame) that
/// bends by a positive angle only.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoBoneLimb {
    /// Upper bone length (hip→knee, shoulder→elbow), metres.
    pub upper_m: f32,
    /// Lower bone length (knee→ankle, elbow→wrist), metres.
    pub lower_m: f32,
    /// Rest direction of both bones, unit, in the limb root's parent frame.
    pub rest_dir: Vec3,
    /// Signed hinge axis of the middle joint, unit, perpendicular to `rest_dir`: flexion is a
    /// positive rotation about it.
    pub hinge_axis: Vec3,
    /// Fraction of the full length from which reach is softened: beyond it the effective
    /// distance approaches the largest extension asymptotically, so the hinge straightens
    /// smoothly instead of snapping as a target passes out of reach. 1 = exact up to the limit
    /// (legs, whose targets are kept reachable).
    pub soften_from: f32,
}

/// The largest fraction of the full limb length IK stretches to (keeps the hinge off the
/// singular straight configuration, where its angular speed would be unbounded).
pub const MAX_EXTENSION: f32 = 0.998;

/// A solved limb: the world rotation of the upper bone and the hinge angle of the middle joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimbSolution {
    /// World rotation of the upper bone (limb root joint).
    pub upper_world: Quat,
    /// Flexion of the middle joint, radians, >= 0.
    pub hinge_rad: f32,
}

impl LimbSolution {
    /// Local rotation of the middle joint (relative to the upper bone).
    pub fn hinge_local(&self, limb: &TwoBoneLimb) -> Quat {
        Quat::from_axis_angle(limb.hinge_axis, self.hinge_rad)
    }
}

impl TwoBoneLimb {
    /// The full length of the straight limb.
    pub fn length_m(&self) -> f32 {
        self.upper_m + self.lower_m
    }

    /// The distance the limb reaches for a target `dist` away (see `soften_from`).
    fn effective_reach(&self, dist: f32) -> f32 {
        let max = MAX_EXTENSION * self.length_m();
        let knee = self.soften_from * self.length_m();
        if knee >= max || dist <= knee {
            return dist.min(max);
        }
        let span = max - knee;
        knee + span * (1.0 - (-(dist - knee) / span).exp())
    }

    /// Solves for the limb rooted at `root` (world) to put its end on `target` (clamped to the
    /// reachable shell), with the middle joint bending toward `pole` (a world direction; any
    /// part along the root→target line is ignored).
    pub fn solve(&self, root: Vec3, target: Vec3, pole: Vec3) -> LimbSolution {
        let (l1, l2) = (self.upper_m, self.lower_m);
        let min_reach = (l1 - l2).abs() + 0.05 * self.length_m();
        let to_target = target - root;
        let dist = self.effective_reach(to_target.length()).max(min_reach);
        let cos_inner = ((l1 * l1 + l2 * l2 - dist * dist) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
        let hinge_rad = std::f32::consts::PI - cos_inner.acos();

        // The end effector and the bend direction in the upper bone's own frame.
        let hinge = Quat::from_axis_angle(self.hinge_axis, hinge_rad);
        let end_local = self.rest_dir * l1 + hinge * (self.rest_dir * l2);
        let u_local = end_local.normalize_or(self.rest_dir);
        let b_local = u_local.cross(self.hinge_axis).normalize_or(Vec3::Y);

        // The same two directions in the world.
        let u_world = to_target.normalize_or(self.rest_dir);
        let b_world = perpendicular_part(pole, u_world);

        let local = Mat3::from_cols(u_local, b_local, u_local.cross(b_local));
        let world = Mat3::from_cols(u_world, b_world, u_world.cross(b_world));
        let upper_world = Quat::from_mat3(&(world * local.transpose())).normalize();
        LimbSolution {
            upper_world,
            hinge_rad,
        }
    }
}

/// The unit part of `v` perpendicular to the unit vector `axis`; a fixed perpendicular where
/// `v` is (nearly) parallel to it.
fn perpendicular_part(v: Vec3, axis: Vec3) -> Vec3 {
    let p = v - axis * v.dot(axis);
    if p.length_squared() > 1.0e-8 {
        p.normalize()
    } else {
        axis.any_orthonormal_vector()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn leg() -> TwoBoneLimb {
        TwoBoneLimb {
            upper_m: 0.43,
            lower_m: 0.43,
            rest_dir: Vec3::NEG_Y,
            hinge_axis: Vec3::X,
            soften_from: 1.0,
        }
    }

    fn end_of(limb: &TwoBoneLimb, root: Vec3, s: &LimbSolution) -> (Vec3, Vec3) {
        let knee = root + s.upper_world * (limb.rest_dir * limb.upper_m);
        let lower_world = s.upper_world * s.hinge_local(limb);
        (knee, knee + lower_world * (limb.rest_dir * limb.lower_m))
    }

    #[test]
    fn reaches_a_reachable_target_with_the_knee_toward_the_pole() {
        let limb = leg();
        let root = Vec3::new(0.1, 0.9, 0.0);
        for target in [
            Vec3::new(0.1, 0.1, 0.2),
            Vec3::new(0.3, 0.3, -0.2),
            Vec3::new(0.0, 0.5, 0.4),
        ] {
            let s = limb.solve(root, target, Vec3::Z);
            let (knee, end) = end_of(&limb, root, &s);
            assert!(end.distance(target) < 1.0e-4, "{end} vs {target}");
            assert!(s.hinge_rad > 0.0);
            // The knee lies on the pole's side of the hip→ankle line.
            let axis = (target - root).normalize();
            let off = knee - root - axis * (knee - root).dot(axis);
            assert!(off.dot(Vec3::Z) > 0.0, "knee {knee} not forward");
        }
    }

    #[test]
    fn softened_reach_approaches_the_limit_smoothly() {
        let limb = TwoBoneLimb {
            soften_from: 0.85,
            ..leg()
        };
        let max = MAX_EXTENSION * limb.length_m();
        let mut previous = 0.0;
        for k in 0..200 {
            let d = k as f32 * 0.01;
            let r = limb.effective_reach(d);
            assert!(r <= max && r >= previous && r - previous <= 0.01 + 1.0e-6);
            previous = r;
        }
        assert_eq!(limb.effective_reach(0.5), 0.5);
    }

    #[test]
    fn clamps_unreachable_targets_to_the_shell() {
        let limb = leg();
        let s = limb.solve(Vec3::ZERO, Vec3::new(0.0, -5.0, 0.0), Vec3::Z);
        let (_, end) = end_of(&limb, Vec3::ZERO, &s);
        assert!((end.length() - MAX_EXTENSION * limb.length_m()).abs() < 1.0e-4);
        assert!(end.x.abs() < 1.0e-4 && end.y < 0.0);
    }
}
