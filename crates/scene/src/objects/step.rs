//! The objects' part of a world step: behaviours before the physics step, metrics and gates
//! after it.

use glam::Vec3;
use kdcap_physics::{PhysicsWorld, SegmentKind};

use super::SceneObjects;
use super::behaviours::{RiderInput, apply_thrust};
use crate::DrivenCharacter;

impl SceneObjects {
    /// Applies every object's behaviour forces and torques for the next step of `dt_s`
    /// (buoyancy, hinge drive, thrust with its rider's input, car), in object order.
    pub(crate) fn drive(
        &mut self,
        physics: &mut PhysicsWorld,
        characters: &[DrivenCharacter],
        dt_s: f32,
    ) {
        let gravity = physics.rapier.gravity.length();
        let bodies = &mut physics.rapier.bodies;
        for object in &mut self.objects {
            let c = &mut object.controls;
            let hinge_torque = match (c.drive.as_mut(), object.joint) {
                (Some(drive), Some(joint)) => joint
                    .hinge
                    .map(|(axis, _)| (joint.parent, axis, drive.torque_nm(dt_s))),
                _ => None,
            };
            let rider_character = c.thrust.as_ref().and_then(|t| {
                let name = t.rider.as_deref()?;
                characters.iter().find(|ch| ch.name == name)
            });
            let rider = rider_character.and_then(rider_input);
            let collider = bodies
                .get(object.body)
                .and_then(|b| b.colliders().first().copied());
            let ridden = rider_character.is_some_and(|r| {
                r.contacts
                    .readout
                    .points()
                    .any(|(_, p)| Some(p.other_collider) == collider)
            });
            let Some(body) = bodies.get_mut(object.body) else {
                continue;
            };
            if let Some(b) = &c.buoyancy {
                body.add_force(b.force_n(body.linvel()), true);
            }
            if let Some(t) = &c.thrust {
                apply_thrust(t, rider, ridden, gravity, body);
            }
            if let Some(car) = &c.car {
                car.apply(body);
            }
            if let Some((parent, axis, torque)) = hinge_torque {
                let torque = (*body.rotation() * axis) * torque;
                body.add_torque(torque, true);
                if let Some(p) = bodies.get_mut(parent)
                    && p.is_dynamic()
                {
                    p.add_torque(-torque, true);
                }
            }
        }
    }

    /// Records every object's figures after a step ending at `now_s`, and notes gate passes.
    pub(crate) fn observe(&mut self, physics: &PhysicsWorld, now_s: f64) {
        let bodies = &physics.rapier.bodies;
        let com = |handle| bodies.get(handle).map(|b| (b.center_of_mass(), b.linvel()));
        let coms: Vec<Option<(Vec3, Vec3)>> = self.objects.iter().map(|o| com(o.body)).collect();
        for i in 0..self.objects.len() {
            if let Some((p, v)) = coms[i] {
                self.objects[i].metrics.record(p, v);
            }
            let watched = self.objects[i].gate.as_ref().and_then(|g| {
                let w = self.objects.iter().position(|o| o.spec.name == g.watch)?;
                coms[w].map(|(p, _)| p)
            });
            let object = &mut self.objects[i];
            let pose = object.pose(physics);
            if let (Some(gate), Some(point)) = (object.gate.as_mut(), watched) {
                gate.observe(&object.shape, pose, point, now_s);
            }
        }
    }
}

/// The rider's heading (from the line between the hips) and foot-line slope, from the state
/// after the last step; `None` if the character lacks thighs or feet.
fn rider_input(rider: &DrivenCharacter) -> Option<RiderInput> {
    let spec = rider.character.spec();
    let segments = &rider.state().segments;
    let at = |kind| spec.find(kind).and_then(|i| segments.get(i));
    let left_hip = at(SegmentKind::LeftThigh)?.origin_m;
    let right_hip = at(SegmentKind::RightThigh)?.origin_m;
    let left_foot = at(SegmentKind::LeftFoot)?.com_m;
    let right_foot = at(SegmentKind::RightFoot)?.com_m;
    // Facing is the rider's left × up: +Z for a rider whose left is +X.
    let facing = (left_hip - right_hip).cross(Vec3::Y);
    let feet = left_foot - right_foot;
    let across = feet.with_y(0.0).length();
    if facing.with_y(0.0).length() < 1e-4 || across < 1e-4 {
        return None;
    }
    Some(RiderInput {
        heading_rad: facing.x.atan2(facing.z),
        foot_slope_rad: feet.y.atan2(across),
    })
}
