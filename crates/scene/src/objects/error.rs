//! Why an object command or a mesh asset was refused: errors callers can match on, with the
//! messages the report's `object_refusals` keep.

use super::assets::ASSET_NAMES;
use crate::error::FieldError;

/// Why the triangles of a mesh asset could not be had.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum AssetError {
    /// No built-in asset has that name.
    #[error("no asset `{0}` (known: {known})", known = ASSET_NAMES.join(", "))]
    Unknown(String),
    /// The asset's glTF or its buffers could not be read, or rapier refused its triangles.
    #[error("asset `{asset}`: {reason}")]
    Unreadable {
        /// The asset.
        asset: String,
        /// The reader's or rapier's error.
        reason: String,
    },
    /// The glTF has no scene.
    #[error("asset `{0}` has no scene")]
    NoScene(String),
    /// The glTF has no node of that name.
    #[error("asset `{asset}` has no node `{node}`")]
    NoNode {
        /// The asset.
        asset: String,
        /// The node asked for.
        node: String,
    },
    /// The chosen part of the asset holds no triangles.
    #[error("asset `{0}` has no triangles there")]
    NoTriangles(String),
    /// A primitive of the asset has no vertex positions.
    #[error("a primitive without positions")]
    NoPositions,
    /// A triangle of the asset indexes past its vertices.
    #[error("a triangle index past the vertices")]
    IndexPastVertices,
    /// The vertices are flat: no convex hull encloses a volume.
    #[error("asset `{0}`: no convex hull (flat mesh?)")]
    NoConvexHull(String),
}

/// Why an object command was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ObjectError {
    /// A value of the command is out of range or names what is not there (the field below
    /// the command: `object`, `size`, `shape.radius_m`).
    #[error(transparent)]
    Invalid(#[from] FieldError),
    /// No object has that name (any more).
    #[error("no object `{0}` in the scene")]
    NoObject(String),
    /// The object's rigid body is gone from the physics world.
    #[error("object `{0}` has no body")]
    NoBody(String),
    /// A buoyancy command for an object without buoyancy.
    #[error("no buoyancy")]
    NoBuoyancy(String),
    /// The object's new shape could not be built.
    #[error(transparent)]
    Asset(#[from] AssetError),
}
