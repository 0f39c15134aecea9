//! Who owns a collider: the ground, a segment of a character, or a named scene object.

use kdcap_physics::{Character, PhysicsWorld};
use rapier3d::prelude::ColliderHandle;

/// What a collider belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ColliderOwner {
    /// The ground plane of the [`PhysicsWorld`].
    Ground,
    /// Segment `segment` of character `character` (indices as registered).
    Segment {
        /// The character's index.
        character: usize,
        /// The segment's index in that character.
        segment: usize,
    },
    /// A scene object, by the id [`ColliderRegistry::add_object`] gave.
    Object(usize),
    /// A collider nobody registered.
    Unknown,
}

/// Maps collider handles to their owners in O(1) (a table indexed by the handle's slot,
/// checked against its generation).
#[derive(Debug, Clone, Default)]
pub struct ColliderRegistry {
    slots: Vec<Option<(u32, ColliderOwner)>>,
    object_names: Vec<String>,
    object_colliders: Vec<ColliderHandle>,
}

impl ColliderRegistry {
    /// A registry holding the ground of `world`, if it has one.
    pub fn new(world: &PhysicsWorld) -> Self {
        let mut registry = Self::default();
        if let Some((_, ground)) = world.ground() {
            registry.insert(ground, ColliderOwner::Ground);
        }
        registry
    }

    fn insert(&mut self, handle: ColliderHandle, owner: ColliderOwner) {
        let (index, generation) = handle.into_raw_parts();
        let index = index as usize;
        if self.slots.len() <= index {
            self.slots.resize(index + 1, None);
        }
        self.slots[index] = Some((generation, owner));
    }

    /// Registers every segment collider of `character` as character number `index`.
    pub fn add_character(&mut self, index: usize, character: &Character) {
        for (segment, handle) in character.colliders().iter().enumerate() {
            self.insert(
                *handle,
                ColliderOwner::Segment {
                    character: index,
                    segment,
                },
            );
        }
    }

    /// Registers a scene object's collider under `name`; returns its object id.
    pub fn add_object(&mut self, name: &str, collider: ColliderHandle) -> usize {
        let id = self.object_names.len();
        self.object_names.push(name.to_owned());
        self.object_colliders.push(collider);
        self.insert(collider, ColliderOwner::Object(id));
        id
    }

    /// Forgets the object called `name` (a scene object removed from the world): its name no
    /// longer resolves and its collider reads as unknown. Returns whether it was registered.
    pub fn remove_object(&mut self, name: &str) -> bool {
        let Some(id) = self.object_names.iter().rposition(|n| n == name) else {
            return false;
        };
        let handle = self.object_colliders[id];
        if self.owner(handle) == ColliderOwner::Object(id) {
            let (index, _) = handle.into_raw_parts();
            self.slots[index as usize] = None;
        }
        self.object_names[id].clear();
        true
    }

    /// The owner of `handle`.
    pub fn owner(&self, handle: ColliderHandle) -> ColliderOwner {
        let (index, generation) = handle.into_raw_parts();
        match self.slots.get(index as usize).copied().flatten() {
            Some((g, owner)) if g == generation => owner,
            _ => ColliderOwner::Unknown,
        }
    }

    /// The name of object `id`.
    pub fn object_name(&self, id: usize) -> Option<&str> {
        self.object_names.get(id).map(String::as_str)
    }

    /// The collider of the object called `name`.
    pub fn object_collider(&self, name: &str) -> Option<ColliderHandle> {
        let id = self.object_names.iter().rposition(|n| n == name)?;
        self.object_colliders.get(id).copied()
    }
}
