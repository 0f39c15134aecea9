//! What a hand can grasp and how it is named: a registered object by its name, or another
//! character's segment as `character/segment` (`small/head`). The commands resolve these
//! names, the GUI lists them; both go through [`TargetName`].

use std::fmt;

use kdcap_physics::rapier3d::prelude::ColliderHandle;

use crate::World;

/// The name of a grasp target, as commands and the GUI write it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TargetName<'a> {
    /// A registered object.
    Object(&'a str),
    /// A segment of a character (`character/segment`, the segment by its kind's name).
    Segment {
        /// The character.
        character: &'a str,
        /// The segment kind's name (`head`, `left_hand`).
        segment: &'a str,
    },
}

impl<'a> TargetName<'a> {
    /// Reads a target name: `character/segment` when it holds a `/` (object names cannot),
    /// otherwise an object's name.
    pub fn parse(name: &'a str) -> Self {
        match name.split_once('/') {
            Some((character, segment)) => Self::Segment { character, segment },
            None => Self::Object(name),
        }
    }
}

impl fmt::Display for TargetName<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Object(name) => f.write_str(name),
            Self::Segment { character, segment } => write!(f, "{character}/{segment}"),
        }
    }
}

impl World {
    /// Calls `f` with every collider character `holder` could grasp and its name: the
    /// registered objects (in registration order), then the other characters' segments.
    pub fn for_each_grasp_target(
        &self,
        holder: usize,
        mut f: impl FnMut(TargetName<'_>, ColliderHandle),
    ) {
        let mut id = 0;
        while let Some(name) = self.registry.object_name(id) {
            id += 1;
            // A removed object leaves its slot with an empty name; a gate is a marker in the
            // air, not a thing to hold.
            let gate = self
                .objects
                .get(name)
                .is_some_and(|o| o.spec().gate.is_some());
            if let Some(collider) = (!name.is_empty() && !gate)
                .then(|| self.registry.object_collider(name))
                .flatten()
            {
                f(TargetName::Object(name), collider);
            }
        }
        for (j, other) in self.characters.iter().enumerate() {
            if j == holder {
                continue;
            }
            let segments = other.character.spec().segments.iter();
            for (segment, collider) in segments.zip(other.character.colliders()) {
                let name = TargetName::Segment {
                    character: &other.name,
                    segment: segment.kind.name(),
                };
                f(name, *collider);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_read_back_as_written() {
        for name in ["ball", "small/head"] {
            assert_eq!(TargetName::parse(name).to_string(), name);
        }
        assert_eq!(
            TargetName::parse("small/left_hand"),
            TargetName::Segment {
                character: "small",
                segment: "left_hand"
            }
        );
    }
}
