//! The world as the views show it: every character's bodies, ghost, balance (COM, support
//! polygon), contact forces and grasps, and the scene's objects, written into a [`Snapshot`].
//! The GUI's snapshots and the headless screenshots both come through [`fill_world_view`].

use std::fmt::Write as _;

use glam::Vec3;
use kdcap_contact::Grasps;
use kdcap_kd::limb_class;
use kdcap_physics::{PhysicsWorld, SegmentState, Side};
use kdcap_scene::objects::ShapeSpec;
use kdcap_scene::{DrivenCharacter, World};

use super::snapshot::{
    BodyView, CharacterView, ContactView, GraspTargetView, HandView, ObjectShape, ObjectView,
    Snapshot,
};

/// Fills the parts of `out` that show `world` itself — simulated time, characters, objects —
/// leaving the scene name, transport and statistics alone. Reuses `out`'s allocations.
pub fn fill_world_view(world: &World, out: &mut Snapshot) {
    out.sim_time_s = world.time_s();
    fill_objects(world, &mut out.objects);
    out.characters
        .resize_with(world.characters.len(), CharacterView::default);
    for (i, view) in out.characters.iter_mut().enumerate() {
        let c = &world.characters[i];
        fill_character(c, world.dt_s(), view);
        fill_balance(c, view);
        fill_grasps(world, i, view);
        super::push_view::fill(world, i, view);
    }
}

/// The scene's objects: pose, current shape, controls, rope.
fn fill_objects(world: &World, out: &mut Vec<ObjectView>) {
    out.truncate(world.objects.len());
    for (i, object) in world.objects.iter().enumerate() {
        let view = object.view(&world.physics);
        let (kind, shape) = match view.shape {
            ShapeSpec::Box { half_extents_m } => (
                "box",
                ObjectShape::Box {
                    half_extents: *half_extents_m,
                },
            ),
            ShapeSpec::Sphere { radius_m } => ("sphere", ObjectShape::Sphere { radius: *radius_m }),
            ShapeSpec::Capsule {
                half_height_m,
                radius_m,
            } => (
                "capsule",
                ObjectShape::Capsule {
                    radius: *radius_m,
                    half_height: *half_height_m,
                },
            ),
            ShapeSpec::Mesh { .. } => {
                let aabb = world
                    .physics
                    .rapier
                    .colliders
                    .get(object.collider())
                    .map(|c| c.shape().compute_local_aabb());
                (
                    "mesh",
                    ObjectShape::Bounds {
                        centre: aabb.map_or(Vec3::ZERO, |b| b.center()),
                        half_extents: aabb.map_or(Vec3::splat(0.05), |b| b.half_extents()),
                    },
                )
            }
        };
        if out.len() == i {
            out.push(ObjectView {
                name: String::new(),
                kind: String::new(),
                shape,
                position: view.position_m,
                rotation: view.rotation,
                is_static: view.is_static,
                controls: object.controls.clone(),
                rope: None,
                is_gate: false,
            });
        }
        let o = &mut out[i];
        o.name.clone_from(&object.spec().name);
        o.kind.clear();
        o.kind.push_str(kind);
        if let ShapeSpec::Mesh { asset, .. } = view.shape {
            o.kind.push(' ');
            o.kind.push_str(asset);
        }
        o.shape = shape;
        o.position = view.position_m;
        o.rotation = view.rotation;
        o.is_static = view.is_static;
        o.controls.clone_from(&object.controls);
        o.rope = view.rope_m.map(|(a, b)| [a, b]);
        o.is_gate = object.spec().gate.is_some();
    }
}

fn fill_character(c: &DrivenCharacter, dt_s: f64, view: &mut CharacterView) {
    let spec = c.character.spec();
    let state = c.state();
    let targets = c.targets();
    let controller = &c.controller;
    view.name.clone_from(&c.name);
    view.gains = controller.gains;
    view.kinematic_on = controller.blend.kinematic_enabled();
    view.kinematic_weight = controller.blend.kinematic();
    view.damping = controller.damping;
    view.servo = controller.servo;
    controller.stability_inputs_into(dt_s as f32, &mut view.stability);
    view.bodies.clear();
    view.ghost_bones.clear();
    let mut squared_error = 0.0_f32;
    for (i, segment) in spec.segments.iter().enumerate() {
        // Before the first step the state is not read yet: show the targets' pose.
        let target_pose = targets
            .poses
            .origins_m
            .get(i)
            .zip(targets.poses.rotations.get(i))
            .map(|(&origin_m, &rotation)| SegmentState {
                com_m: origin_m + rotation * segment.com_in_body_m,
                origin_m,
                rotation,
                ..SegmentState::default()
            });
        let Some(s) = state.segments.get(i).copied().or(target_pose) else {
            continue;
        };
        let target = targets.com_m.get(i).copied().unwrap_or(s.com_m);
        let (fk, _) = controller.multipliers.factors(i);
        // The kinematic servo's stiffness pull toward the target (its damping term left out).
        let pull = (target - s.com_m)
            * (controller.gains.kp
                * fk
                * controller.blend.kinematic_weight(i)
                * segment.mass_kg as f32);
        squared_error += (target - s.com_m).length_squared();
        view.bodies.push(BodyView {
            name: segment.kind.name().to_owned(),
            class: limb_class(segment.kind),
            position: s.com_m,
            origin: s.origin_m,
            rotation: s.rotation,
            bone: segment.bone_in_body_m.map(|p| s.origin_m + s.rotation * p),
            radius: segment.radius_m,
            box_shape: match segment.shape {
                kdcap_physics::SegmentShape::Box {
                    half_extents_m,
                    rotation,
                } => Some((half_extents_m, rotation)),
                kdcap_physics::SegmentShape::Capsule => None,
            },
            multiplier: controller.multipliers.get(i),
            force: pull,
        });
        if let (Some(origin), Some(rotation)) = (
            targets.poses.origins_m.get(i),
            targets.poses.rotations.get(i),
        ) {
            view.ghost_bones
                .push(segment.bone_in_body_m.map(|p| *origin + *rotation * p));
        }
    }
    let n = view.bodies.len().max(1) as f32;
    view.tracking_error_m = (squared_error / n).sqrt();
    view.samples_rejected = c.samples_rejected();
    view.source_stale = c.is_source_stale();
}

/// COM, support polygon and margin from the contact crate's balance estimate (after the first
/// step; before it there are no contacts), and the contact forces from the read-out.
fn fill_balance(c: &DrivenCharacter, view: &mut CharacterView) {
    let readout = &c.contacts.readout;
    let balance = &c.contacts.balance;
    view.contacts.clear();
    let (mut support_y, mut supports) = (0.0_f32, 0_u32);
    for (segment, point) in readout.points() {
        view.contacts.push(ContactView {
            point: point.point_m,
            force: point.force_n(readout.dt_s),
        });
        if balance
            .supporting_segments
            .get(segment)
            .copied()
            .unwrap_or(false)
            && point.normal.y > 0.0
        {
            support_y += point.point_m.y;
            supports += 1;
        }
    }
    let ground_y = if supports > 0 {
        support_y / supports as f32
    } else {
        0.0
    };
    view.support_polygon.clear();
    view.support_polygon.extend(
        balance
            .support_polygon
            .iter()
            .map(|p| Vec3::new(p.x, ground_y, p.y)),
    );
    let stepped = !c.state().segments.is_empty();
    view.com = stepped.then_some(balance.com_m);
    view.balance_margin_m = balance.margin_m;
    view.com_inside = stepped && !balance.com_outside();
}

/// Both hands' grasps and the distance from each hand to everything they could grasp: the
/// registered objects and the other characters' segments (`character/segment`).
fn fill_grasps(world: &World, index: usize, view: &mut CharacterView) {
    let c = &world.characters[index];
    let grasps = &c.contacts.grasps;
    view.grasp_reach_m = grasps.settings.reach_m;
    for hand in Side::BOTH {
        let out = &mut view.hands[hand.index()];
        out.exists = c.character.spec().find(hand.hand()).is_some();
        fill_hand(grasps, &world.physics, hand, out);
    }
    let mut n = 0;
    let mut add = |view: &mut CharacterView, name: std::fmt::Arguments<'_>, collider| {
        if n == view.grasp_targets.len() {
            view.grasp_targets.push(GraspTargetView::default());
        }
        let target = &mut view.grasp_targets[n];
        target.name.clear();
        // Writing into a String cannot fail.
        let _ = target.name.write_fmt(name);
        for hand in Side::BOTH {
            target.distance_m[hand.index()] =
                Grasps::reach_distance_m(&world.physics, &c.character, hand, collider);
        }
        n += 1;
    };
    world.for_each_grasp_target(index, |name, collider| {
        add(view, format_args!("{name}"), collider);
    });
    view.grasp_targets.truncate(n);
}

fn fill_hand(grasps: &Grasps, physics: &PhysicsWorld, hand: Side, out: &mut HandView) {
    let Some(mode) = grasps.holding(hand) else {
        out.holding = None;
        out.anchors = None;
        return;
    };
    // The hand's open grasp is its newest record that held and has not ended.
    let held = grasps
        .records()
        .iter()
        .rev()
        .find(|r| r.hand == hand.name() && r.end_s.is_none() && r.refused_reason.is_none());
    let name = held.map_or("?", |r| r.object.as_str());
    match &mut out.holding {
        Some((held_name, kind)) => {
            held_name.clear();
            held_name.push_str(name);
            *kind = mode;
        }
        None => out.holding = Some((name.to_owned(), mode)),
    }
    out.anchors = grasps.anchor_points_m(physics, hand).map(|(a, b)| [a, b]);
}
