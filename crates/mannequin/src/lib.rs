//! The default skinned character mesh of kdcap: a smooth mannequin generated around the
//! character's segment capsules, with joint weights — no third-party art.
//!
//! Layer: above `kdcap-physics` (it reads a [`kdcap_physics::CharacterSpec`] through
//! [`segments_of`]), below everything that draws or exports a character (the take's glTF,
//! the app's draw list). It knows no rendering or UI crate: the app converts the mesh into
//! the renderer's plain vertex types.
//!
//! The input is plain data, one [`Segment`] per joint of the skin: its name, its parent, its
//! rest (bind) transform in model space and its capsule in its own frame. So any skeleton the
//! physics builder accepts (the 21-joint stand-in, the 31-joint CMU, Mixamo…) gives a skin
//! whose joints are the character's segments.
//!
//! [`Mannequin::build`] gives a [`Mannequin`]: one closed surface of revolution per segment
//! around its capsule (a limb's lengthened to a ball over its joint: [`Segment::surface`]; outward normals), in model space at the rest pose, every vertex bound
//! to at most four joints whose weights sum to 1. Near a joint the weights blend smoothly
//! from the parent segment to the child (a smoothstep across a slab about the joint, as wide
//! as the thinner of the two capsules, fading out away from the joint), so a bent elbow or
//! knee folds instead of tearing. Skinning is the usual linear blend: a vertex's pose is
//! `Σ wᵢ · (world_from_joint(jᵢ) · inverse_bind(jᵢ)) · p` with [`Mannequin::inverse_bind`].
//!
//! ```
//! use glam::{Quat, Vec3};
//! use kdcap_mannequin::{Capsule, Mannequin, Segment};
//! let capsule = Capsule { centre: Vec3::Y * 0.2, rotation: Quat::IDENTITY, radius: 0.05, half_height: 0.15 };
//! let segments = vec![
//!     Segment { name: "upper".into(), parent: None, rest_translation: Vec3::ZERO,
//!               rest_rotation: Quat::IDENTITY, capsule },
//!     Segment { name: "lower".into(), parent: Some(0), rest_translation: Vec3::Y * 0.4,
//!               rest_rotation: Quat::IDENTITY, capsule },
//! ];
//! let mesh = Mannequin::build(&segments).unwrap();
//! assert_eq!(mesh.inverse_bind.len(), 2);
//! assert!(mesh.weights.iter().all(|w| (w.iter().sum::<f32>() - 1.0).abs() < 1e-5));
//! ```

mod mesh;
mod segments;
mod weights;

pub use mesh::Mannequin;
pub use segments::{Capsule, MannequinError, Segment, segments_of};
