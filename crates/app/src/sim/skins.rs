//! The skinned meshes the views draw the characters with: the generated mannequin around the
//! character's own segments, or a user's skinned glTF whose joints are mapped onto the
//! segments by name (the same naming conventions the physics builder maps mocap joints with).
//! Built once per world on the simulation side and shared with the views through the snapshot.

use std::path::Path;
use std::sync::Arc;

use glam::{Mat4, Quat, Vec3};
use kdcap_mannequin::{Mannequin, segments_of};
use kdcap_mocap::{Joint, Skeleton, UnitScale};
use kdcap_physics::{BuildOptions, CharacterSpec};
use kdcap_render::{SkinnedMesh, SkinnedModel, SkinnedVertex};
use kdcap_scene::World;

use super::snapshot::{BodyView, Snapshot};

/// How a skin's joints follow the simulated segments.
#[derive(Debug, Clone, PartialEq)]
enum Binding {
    /// Joint `i` is segment `i`: its matrix is the body's world pose times its inverse bind.
    Segments { inverse_bind: Vec<Mat4> },
    /// A user's mesh: each joint turns with its segment and hangs from its parent joint.
    Retarget(Retarget),
}

/// A user mesh's joints fitted onto a character (scale and place of the bind pose) and the
/// segment each follows.
#[derive(Debug, Clone, PartialEq)]
struct Retarget {
    /// Per joint, in an order where parents come first.
    joints: Vec<RetargetJoint>,
    /// Each character segment's world rotation in its reference pose (inverted).
    reference_rotation_inv: Vec<Quat>,
    /// Each character segment's origin in its reference pose, metres.
    reference_origin: Vec<Vec3>,
}

#[derive(Debug, Clone, PartialEq)]
struct RetargetJoint {
    /// Index of the joint in the mesh (its skin order).
    mesh_index: usize,
    /// The parent's position in [`Retarget::joints`].
    parent: Option<usize>,
    /// The character segment it turns with.
    segment: usize,
    /// Bind pose on the character (fitted): position, rotation, scale.
    position: Vec3,
    rotation: Quat,
    scale: Vec3,
    /// Inverse of the fitted bind matrix.
    inverse_bind: Mat4,
}

/// One character's skinned mesh and how its joints follow the simulated bodies.
#[derive(Debug, Clone, PartialEq)]
pub struct CharacterSkin {
    /// The mesh (bind space: the character's reference pose for the mannequin, the file's
    /// for a user mesh).
    pub mesh: SkinnedMesh,
    /// Where it came from: `mannequin` or the glTF's path.
    pub source: String,
    binding: Binding,
}

impl CharacterSkin {
    /// The generated mannequin of `spec`.
    pub fn mannequin(spec: &CharacterSpec) -> Result<Self, String> {
        let m = Mannequin::build(&segments_of(spec)).map_err(|e| e.to_string())?;
        let vertices = (0..m.positions.len())
            .map(|i| SkinnedVertex {
                position: m.positions[i],
                normal: m.normals[i],
                uv: [0.0; 2],
                joints: m.joints[i],
                weights: m.weights[i],
            })
            .collect();
        let mesh = SkinnedMesh::new(vertices, m.indices, m.inverse_bind.len())
            .map_err(|e| e.to_string())?;
        Ok(Self {
            mesh,
            source: "mannequin".to_owned(),
            binding: Binding::Segments {
                inverse_bind: m.inverse_bind,
            },
        })
    }

    /// A user's skinned glTF on the character of `spec`: its joints are read as a skeleton
    /// (bind pose), built into segments by the physics builder's naming conventions (humanoid,
    /// CMU, Mixamo's `mixamorig:`…), and each joint follows the character segment of the same
    /// kind; joints that start no segment ride on their nearest ancestor's. The bind pose is
    /// scaled to the character's height and its pelvis put on the character's.
    pub fn from_gltf(path: &Path, spec: &CharacterSpec) -> Result<Self, String> {
        let model = SkinnedModel::load_gltf(path).map_err(|e| e.to_string())?;
        let retarget =
            Retarget::fit(&model, spec).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(Self {
            mesh: model.mesh,
            source: path.display().to_string(),
            binding: Binding::Retarget(retarget),
        })
    }

    /// The skin's joint matrices (world from bind) for the character's bodies now; fewer
    /// bodies than segments (a character not yet published) give identity matrices.
    pub fn joint_matrices(&self, bodies: &[BodyView], out: &mut Vec<Mat4>) {
        let world = |i: usize| {
            bodies.get(i).map_or(Mat4::IDENTITY, |b| {
                Mat4::from_rotation_translation(b.rotation, b.origin)
            })
        };
        match &self.binding {
            Binding::Segments { inverse_bind } => {
                out.extend(
                    inverse_bind
                        .iter()
                        .enumerate()
                        .map(|(i, ib)| world(i) * *ib),
                );
            }
            Binding::Retarget(r) => r.matrices(bodies, self.mesh.joint_count(), out),
        }
    }
}

impl Retarget {
    fn fit(model: &SkinnedModel, spec: &CharacterSpec) -> Result<Self, String> {
        let n = model.joints.len();
        // Parents first, roots in skin order: the order a skeleton needs.
        let mut order: Vec<usize> = Vec::with_capacity(n);
        let mut stack: Vec<usize> = (0..n)
            .rev()
            .filter(|&j| model.joints[j].parent.is_none())
            .collect();
        while let Some(j) = stack.pop() {
            order.push(j);
            stack.extend((0..n).rev().filter(|&c| model.joints[c].parent == Some(j)));
        }
        if order.len() != n {
            return Err("the skin's joints form a cycle".to_owned());
        }
        let position = |j: usize| model.joints[j].bind_from_joint.w_axis.truncate();
        let slot = |j: usize| order.iter().position(|&o| o == j);
        // A second root hangs under the first, so the skeleton has one root.
        let skeleton = Skeleton {
            joints: order
                .iter()
                .enumerate()
                .map(|(k, &j)| {
                    let parent = match model.joints[j].parent {
                        Some(p) => slot(p),
                        None if k == 0 => None,
                        None => Some(0),
                    };
                    let base = parent.map_or(Vec3::ZERO, |p| position(order[p]));
                    Joint {
                        name: model.joints[j].name.clone(),
                        parent,
                        offset: position(j) - base,
                        channels: Vec::new(),
                        end_site: None,
                    }
                })
                .collect(),
        };
        let unit = UnitScale::detect(&skeleton).metres_per_unit as f32;
        let mesh_spec = CharacterSpec::from_skeleton(&skeleton, unit, &BuildOptions::default())
            .map_err(|e| format!("its skeleton does not map onto a character: {e}"))?;
        let segment_of = |k: usize| -> usize {
            let kind = mesh_spec
                .segments
                .iter()
                .find(|s| s.merged_joints.contains(&k) || s.start_joint == k)
                .map(|s| s.kind);
            kind.and_then(|kind| spec.find(kind)).unwrap_or(0)
        };
        // Bind space → the character's reference pose: scale by height, mesh pelvis onto the
        // character's.
        let factor = if mesh_spec.height_m > 0.0 {
            unit * spec.height_m / mesh_spec.height_m
        } else {
            unit
        };
        let mesh_pelvis = position(order[mesh_spec.segments[0].start_joint]);
        let reference = &spec.reference_layout;
        let pelvis_ref = reference.origins_m.first().copied().unwrap_or(Vec3::ZERO);
        let fit = Mat4::from_translation(pelvis_ref)
            * Mat4::from_scale(Vec3::splat(factor))
            * Mat4::from_translation(-mesh_pelvis);
        let joints = order
            .iter()
            .enumerate()
            .map(|(k, &j)| {
                let bind = fit * model.joints[j].bind_from_joint;
                let (scale, rotation, position) = bind.to_scale_rotation_translation();
                RetargetJoint {
                    mesh_index: j,
                    parent: skeleton.joints[k].parent,
                    segment: segment_of(k),
                    position,
                    rotation,
                    scale,
                    inverse_bind: bind.inverse(),
                }
            })
            .collect();
        Ok(Self {
            joints,
            reference_rotation_inv: reference.rotations.iter().map(|q| q.inverse()).collect(),
            reference_origin: reference.origins_m.clone(),
        })
    }

    fn matrices(&self, bodies: &[BodyView], joint_count: usize, out: &mut Vec<Mat4>) {
        let start = out.len();
        out.resize(start + joint_count, Mat4::IDENTITY);
        // World position of each joint (in `joints` order) as it is posed.
        let mut posed: Vec<Vec3> = Vec::with_capacity(self.joints.len());
        for joint in &self.joints {
            let turn = |s: usize| {
                bodies.get(s).map_or(Quat::IDENTITY, |b| {
                    b.rotation
                        * self
                            .reference_rotation_inv
                            .get(s)
                            .copied()
                            .unwrap_or_default()
                })
            };
            let at = if let Some(p) = joint.parent {
                let parent = &self.joints[p];
                posed[p] + turn(parent.segment) * (joint.position - parent.position)
            } else {
                let s = joint.segment;
                let origin = bodies.get(s).map_or(Vec3::ZERO, |b| b.origin);
                let reference = self.reference_origin.get(s).copied().unwrap_or_default();
                origin + turn(s) * (joint.position - reference)
            };
            posed.push(at);
            let world = Mat4::from_scale_rotation_translation(
                joint.scale,
                turn(joint.segment) * joint.rotation,
                at,
            );
            if let Some(slot) = out.get_mut(start + joint.mesh_index) {
                *slot = world * joint.inverse_bind;
            }
        }
    }
}

/// Every character's skin in a world, in character order (`None` where none could be made:
/// the views draw that character's capsules).
#[derive(Debug, Clone, Default)]
pub struct SkinSet {
    skins: Vec<Option<Arc<CharacterSkin>>>,
}

impl SkinSet {
    /// The skins of `world`'s characters: each one's scene mesh (a glTF) if it names one and it
    /// loads, else the mannequin. A mesh that fails is logged and the mannequin drawn.
    pub fn for_world(world: &World) -> Self {
        let skins = world
            .characters
            .iter()
            .map(|c| {
                let spec = c.character.spec();
                let user = c.mesh.as_ref().and_then(|path| {
                    CharacterSkin::from_gltf(path, spec)
                        .inspect_err(|e| {
                            tracing::error!(character = %c.name, "mesh not used, drawing the mannequin: {e}");
                        })
                        .ok()
                });
                let skin = user.or_else(|| {
                    CharacterSkin::mannequin(spec)
                        .inspect_err(|e| {
                            tracing::error!(character = %c.name, "no mannequin, drawing capsules: {e}");
                        })
                        .ok()
                });
                skin.map(Arc::new)
            })
            .collect();
        Self { skins }
    }

    /// Puts the skins into `out`'s characters.
    pub fn fill(&self, out: &mut Snapshot) {
        for (view, skin) in out.characters.iter_mut().zip(&self.skins) {
            if view.skin.as_ref().map(Arc::as_ptr) != skin.as_ref().map(Arc::as_ptr) {
                view.skin.clone_from(skin);
            }
        }
    }
}
