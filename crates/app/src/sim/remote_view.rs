//! The shared scene of a networked session as a client sees it: the scene the server sent,
//! its characters posed from the states and its objects from the objects datagrams that
//! arrive. Nothing is simulated here; the server owns the one simulation. (A rope's drawn
//! ends and the objects' controls stay the scene file's: the datagrams carry body poses.)

use std::path::Path;
use std::sync::mpsc::Receiver;

use glam::Vec3;
use kdcap_net::control::Welcome;
use kdcap_net::datagram::{Datagram, ObjectsDatagram, SegmentPose, StateDatagram};
use kdcap_scene::{RunOptions, Scene, SceneError, StepTiming, World};

use super::{SimCommand, SimWorld, SkinSet, Snapshot, fill_world_view};

/// A [`SimWorld`] that shows the received states instead of simulating.
pub struct RemoteView {
    world: World,
    skins: SkinSet,
    states: Receiver<Datagram>,
    latest: Vec<Option<StateDatagram>>,
    /// Per scene object: the step and body pose of the newest objects datagram that held it.
    objects: Vec<Option<(u64, SegmentPose)>>,
    time_s: f64,
}

impl std::fmt::Debug for RemoteView {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RemoteView")
            .field("time_s", &self.time_s)
            .finish_non_exhaustive()
    }
}

impl RemoteView {
    /// Builds the scene of `welcome` (its sources must open here: built-in stand-in scripts
    /// do anywhere) to draw its characters and objects, posed from the `states` and objects
    /// datagrams.
    pub fn new(welcome: &Welcome, states: Receiver<Datagram>) -> Result<Self, SceneError> {
        let scene = Scene::parse(
            &welcome.scene_text,
            Path::new("scene from the server"),
            Path::new("."),
        )?;
        let world = World::from_scene(&scene, &RunOptions::default())?;
        let latest = vec![None; world.characters.len()];
        let skins = SkinSet::for_world(&world);
        let objects = vec![None; world.objects.len()];
        Ok(Self {
            skins,
            world,
            states,
            latest,
            objects,
            time_s: 0.0,
        })
    }

    /// Keeps each character's newest state. A state with another segment count than the
    /// character built here is of a character the server rebuilt on a joining actor's own
    /// skeleton: its segments are not these, so it is ignored (the character stays put).
    fn receive_state(&mut self, state: StateDatagram) {
        let index = state.character as usize;
        let segments = self
            .world
            .characters
            .get(index)
            .map(|c| c.character.bodies().len());
        if segments != Some(state.segments.len()) {
            return;
        }
        let Some(slot) = self.latest.get_mut(index) else {
            return;
        };
        // Reordered states are older than what is shown: skip them.
        if slot.as_ref().is_none_or(|s| s.step < state.step) {
            self.time_s = self.time_s.max(state.time_s);
            *slot = Some(state);
        }
    }

    /// Keeps each object's newest finite pose. A batch whose total is not this scene's object
    /// count comes from a world whose objects the scene's scripted commands changed: its
    /// indices may not be these objects', so it is ignored (those objects stay where they are).
    fn receive_objects(&mut self, objects: &ObjectsDatagram) {
        if usize::from(objects.total) != self.objects.len() {
            return;
        }
        let (step, first, poses) = (objects.step, objects.first, &objects.poses);
        let slots = self.objects.iter_mut().skip(usize::from(first));
        for (slot, pose) in slots.zip(poses) {
            let finite = pose.origin_m.is_finite() && pose.rotation.is_finite();
            if finite && slot.is_none_or(|(shown, _)| shown < step) {
                *slot = Some((step, *pose));
            }
        }
    }
}

impl SimWorld for RemoteView {
    fn dt_s(&self) -> f64 {
        self.world.dt_s()
    }

    fn sim_time_s(&self) -> f64 {
        self.time_s
    }

    fn step(&mut self) -> StepTiming {
        while let Ok(datagram) = self.states.try_recv() {
            match datagram {
                Datagram::State(state) => self.receive_state(state),
                Datagram::Objects(o) => self.receive_objects(&o),
                Datagram::Sample(_) => {}
            }
        }
        StepTiming::default()
    }

    fn apply(&mut self, _command: &SimCommand) -> Result<(), String> {
        Err("a remote view: the scene is commanded on the server".into())
    }

    fn fill_snapshot(&self, out: &mut Snapshot) {
        fill_world_view(&self.world, out);
        self.skins.fill(out);
        out.sim_time_s = self.time_s;
        let characters = out.characters.iter_mut().zip(&self.world.characters);
        for ((view, character), state) in characters.zip(&self.latest) {
            let Some(state) = state else { continue };
            let segments = character.character.spec().segments.iter();
            for ((body, segment), pose) in view.bodies.iter_mut().zip(segments).zip(&state.segments)
            {
                if !(pose.origin_m.is_finite() && pose.rotation.is_finite()) {
                    continue;
                }
                body.position = pose.origin_m + pose.rotation * segment.com_in_body_m;
                body.origin = pose.origin_m;
                body.rotation = pose.rotation;
                body.bone = segment
                    .bone_in_body_m
                    .map(|p| pose.origin_m + pose.rotation * p);
                body.force = Vec3::ZERO;
            }
            // The targets are the remote actor's, not known here.
            view.ghost_bones.clear();
        }
        for (view, pose) in out.objects.iter_mut().zip(&self.objects) {
            if let Some((_, pose)) = pose {
                view.position = pose.origin_m;
                view.rotation = pose.rotation;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::Quat;
    use kdcap_net::datagram::SegmentPose;

    use super::*;

    fn welcome(scene_text: &str) -> Welcome {
        Welcome {
            client_id: 1,
            character: 0,
            character_name: "left".into(),
            scene_text: scene_text.into(),
            skeleton: kdcap_mocap::Skeleton { joints: Vec::new() },
            skeleton_id: 0,
            physics_dt_s: 1.0 / 480.0,
            state_every_steps: 4,
        }
    }

    #[test]
    fn characters_take_the_newest_received_pose() {
        let welcome = welcome(
            r#"(characters: [
                (name: "left", source: StandIn("default")),
                (name: "right", source: StandIn("default"), root: (offset_m: (2.0, 0.0, 0.0))),
            ])"#,
        );
        let (tx, rx) = std::sync::mpsc::channel();
        let mut view = RemoteView::new(&welcome, rx).unwrap();
        let segments = view.world.characters[1].character.spec().segments.len();
        let at = |step, origin_m| StateDatagram {
            character: 1,
            step,
            time_s: step as f64 / 480.0,
            state_hash: 0,
            segments: vec![
                SegmentPose {
                    origin_m,
                    rotation: Quat::from_rotation_y(0.5),
                };
                segments
            ],
        };
        tx.send(Datagram::State(at(8, Vec3::new(5.0, 1.0, 0.0))))
            .unwrap();
        // Late: ignored.
        tx.send(Datagram::State(at(4, Vec3::new(-5.0, 1.0, 0.0))))
            .unwrap();
        // On another skeleton (the server rebuilt it on a joining actor's): ignored.
        let mut rebuilt = at(12, Vec3::new(9.0, 1.0, 0.0));
        rebuilt.segments.push(rebuilt.segments[0]);
        tx.send(Datagram::State(rebuilt)).unwrap();
        view.step();
        let mut snap = Snapshot::default();
        view.fill_snapshot(&mut snap);
        assert_eq!(snap.sim_time_s, 8.0 / 480.0);
        let spec = &view.world.characters[1].character.spec().segments[0];
        let body = &snap.characters[1].bodies[0];
        let expected = Vec3::new(5.0, 1.0, 0.0) + Quat::from_rotation_y(0.5) * spec.com_in_body_m;
        assert!(body.position.distance(expected) < 1e-5, "{body:?}");
        // The other character, with no state yet, stays where the scene put it.
        assert!(snap.characters[0].bodies[0].position.x.abs() < 0.5);
        let command = SimCommand::scene("actor", kdcap_scene::Command::Kinematic(false));
        assert!(view.apply(&command).unwrap_err().contains("server"));
    }

    #[test]
    fn objects_take_the_newest_received_pose_of_their_batch() {
        let welcome = welcome(
            r#"(characters: [(name: "left", source: StandIn("default"))], objects: [
                (name: "a", shape: Box(half_extents_m: (0.1, 0.1, 0.1)), body: Dynamic(mass_kg: 1.0), position: (1.0, 0.5, 0.0)),
                (name: "b", shape: Sphere(radius_m: 0.1), body: Dynamic(mass_kg: 1.0), position: (2.0, 0.5, 0.0)),
            ])"#,
        );
        let (tx, rx) = std::sync::mpsc::channel();
        let mut view = RemoteView::new(&welcome, rx).unwrap();
        let pose = |x: f32| SegmentPose {
            origin_m: Vec3::new(x, 3.0, 0.0),
            rotation: Quat::from_rotation_x(0.25),
        };
        let objects = |step, first, total, poses: Vec<SegmentPose>| {
            Datagram::Objects(ObjectsDatagram {
                step,
                time_s: 0.0,
                state_hash: 0,
                first,
                total,
                poses,
            })
        };
        tx.send(objects(8, 1, 2, vec![pose(7.0)])).unwrap();
        tx.send(objects(4, 0, 2, vec![pose(5.0), pose(-9.0)]))
            .unwrap(); // b: older
        tx.send(objects(12, 0, 3, vec![pose(-1.0), pose(-1.0)]))
            .unwrap(); // another list
        let mut bad = pose(0.0);
        bad.origin_m.x = f32::NAN;
        tx.send(objects(16, 0, 2, vec![bad])).unwrap(); // not finite
        view.step();
        let mut snap = Snapshot::default();
        view.fill_snapshot(&mut snap);
        let shown: Vec<_> = snap
            .objects
            .iter()
            .map(|o| (o.position, o.rotation))
            .collect();
        assert_eq!(
            shown,
            [
                (pose(5.0).origin_m, pose(5.0).rotation),
                (pose(7.0).origin_m, pose(7.0).rotation)
            ]
        );
    }
}
