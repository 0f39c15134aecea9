//! Characters built on the joining clients' own skeletons: a join that brings another
//! skeleton than its character's gets a new network source on it, and the simulation thread
//! rebuilds the character on that source between two steps, at its first sample.

use std::sync::Mutex;
use std::sync::mpsc::{Receiver, Sender};

use kdcap_mocap::{ConditioningConfig, Skeleton, UnitScale};
use kdcap_scene::{CharacterSpec, OpenedSource, Rebuilt, RunOptions, World};

use crate::datagram::MAX_SEGMENTS;
use crate::net_source::NetSource;
use crate::server::session::{Link, Slot, lock};

/// Character `index` is to be rebuilt on `opened`'s skeleton.
pub(crate) struct RebuildRequest {
    index: usize,
    opened: OpenedSource,
}

/// What the connection tasks need to make a character's source on a client's skeleton.
#[derive(Debug)]
pub(crate) struct RemoteSkeletons {
    /// The scene's characters, in scene order: their settings stay on any skeleton.
    specs: Vec<CharacterSpec>,
    conditioning: ConditioningConfig,
    requests: Mutex<Sender<RebuildRequest>>,
}

impl RemoteSkeletons {
    /// For the scene's `specs`, conditioning remote samples with `conditioning`; the
    /// simulation reads the requests from the receiver.
    pub(crate) fn new(
        specs: Vec<CharacterSpec>,
        conditioning: ConditioningConfig,
    ) -> (Self, Receiver<RebuildRequest>) {
        let (requests, receiver) = std::sync::mpsc::channel();
        (
            Self {
                specs,
                conditioning,
                requests: Mutex::new(requests),
            },
            receiver,
        )
    }

    /// The link of `slot`'s character on `skeleton` (its new source's feed) and the request
    /// that rebuilds the character on that source; or why the character cannot stand on it.
    /// The skeleton's units are detected from its proportions (the scene's `unit_scale` is
    /// its own source's).
    pub(crate) fn rebuild(
        &self,
        slot: &Slot,
        skeleton: Skeleton,
    ) -> Result<(Link, RebuildRequest), String> {
        let index = usize::from(slot.index);
        let spec = self
            .specs
            .get(index)
            .ok_or_else(|| format!("no character {index} in the scene"))?;
        let metres_per_unit = UnitScale::detect(&skeleton).metres_per_unit as f32;
        let why = |reason: String| {
            format!(
                "character `{}` cannot be built on the skeleton sent ({} joints): {reason}",
                spec.name,
                skeleton.joint_count()
            )
        };
        let body = spec
            .body_on(&skeleton, metres_per_unit, None)
            .map_err(|e| why(e.to_string()))?;
        if body.segments.len() > MAX_SEGMENTS {
            return Err(why(format!(
                "{} segments do not fit one state datagram (at most {MAX_SEGMENTS})",
                body.segments.len()
            )));
        }
        let config = ConditioningConfig {
            metres_per_unit,
            ..self.conditioning
        };
        let (source, uplink) = NetSource::new(
            format!("remote:{}", spec.name),
            skeleton.clone(),
            config,
            slot.source.clone(),
        );
        let opened = OpenedSource {
            // The scene's root modifiers (placement, facing, mirror) apply on any skeleton.
            source: spec
                .root
                .wrap(Box::new(source), metres_per_unit * spec.scale),
            metres_per_unit,
            duration_s: 0.0,
            reference_frames_skipped: 0,
        };
        Ok((
            Link::new(skeleton, uplink),
            RebuildRequest { index, opened },
        ))
    }

    /// Hands `request` to the simulation (gone: the session is over, nothing to rebuild).
    pub(crate) fn send(&self, request: RebuildRequest) {
        let _ = lock(&self.requests).send(request);
    }
}

/// The simulation thread's side: the requested rebuilds not done yet (their source gave no
/// sample so far), one per character, the newest request winning.
pub(crate) struct Rebuilds {
    requests: Receiver<RebuildRequest>,
    pending: Vec<Option<OpenedSource>>,
}

impl Rebuilds {
    pub(crate) fn new(requests: Receiver<RebuildRequest>) -> Self {
        Self {
            requests,
            pending: Vec::new(),
        }
    }

    /// Takes the new requests and rebuilds every character whose new source has a sample
    /// now (between two steps). `remote` holds the scene's settings of each.
    pub(crate) fn apply(&mut self, world: &mut World, remote: &RemoteSkeletons) {
        while let Ok(RebuildRequest { index, opened }) = self.requests.try_recv() {
            if self.pending.len() <= index {
                self.pending.resize_with(index + 1, || None);
            }
            self.pending[index] = Some(opened);
        }
        for (index, slot) in self.pending.iter_mut().enumerate() {
            let (Some(opened), Some(spec)) = (slot.take(), remote.specs.get(index)) else {
                continue;
            };
            // The server built the world with the default run options.
            match world.rebuild_character(index, spec, &RunOptions::default(), opened) {
                Ok(Rebuilt::Done) => tracing::info!(
                    character = %spec.name,
                    joints = world.characters[index].source_skeleton().joint_count(),
                    segments = world.characters[index].character.bodies().len(),
                    "character rebuilt on the client's skeleton"
                ),
                Ok(Rebuilt::NoPoseYet(opened)) => *slot = Some(opened),
                Err(err) => {
                    tracing::warn!(character = %spec.name, %err, "character not rebuilt");
                }
            }
        }
    }
}
