//! Groups the draw list's lit primitives into one instance run per mesh and pass.

use std::ops::Range;

use glam::{Mat3, Mat4, Vec3};

use crate::draw_list::{DrawList, Primitive, Shape};
use crate::error::RenderError;
use crate::gpu_data::MeshInstance;

/// Index of each built-in mesh in the renderer's mesh table; models follow them.
pub(crate) mod builtin {
    pub const CAPSULE: usize = 0;
    pub const BOX: usize = 1;
    pub const SPHERE: usize = 2;
    pub const PLANE: usize = 3;
    pub const COUNT: usize = 4;
}

/// One instanced draw: every instance of `mesh` in one pass.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct MeshDraw {
    pub mesh: usize,
    pub instances: Range<u32>,
}

/// The frame's mesh instances: opaque runs first, then translucent runs far to near.
#[derive(Debug, Default)]
pub(crate) struct MeshBatches {
    pub instances: Vec<MeshInstance>,
    pub opaque: Vec<MeshDraw>,
    pub translucent: Vec<MeshDraw>,
    opaque_by_mesh: Vec<Vec<MeshInstance>>,
    translucent_by_mesh: Vec<Vec<(f32, MeshInstance)>>,
}

impl MeshBatches {
    /// Refills the batches from `draw_list` for a camera at `eye`, reusing allocations.
    pub fn build(
        &mut self,
        draw_list: &DrawList,
        eye: Vec3,
        model_count: usize,
    ) -> Result<(), RenderError> {
        let mesh_count = builtin::COUNT + model_count;
        self.opaque_by_mesh.resize_with(mesh_count, Vec::new);
        self.translucent_by_mesh.resize_with(mesh_count, Vec::new);
        for run in &mut self.opaque_by_mesh {
            run.clear();
        }
        for run in &mut self.translucent_by_mesh {
            run.clear();
        }
        for primitive in &draw_list.primitives {
            let Some((mesh, instance)) = instance_of(primitive, model_count)? else {
                tracing::trace!("skipping a primitive with a non-finite transform or material");
                continue;
            };
            if primitive.material.opacity <= 0.0 {
                // Fully transparent: drawing it would only write the ghost depth pre-pass.
                continue;
            }
            if primitive.material.is_translucent() {
                let distance = eye.distance_squared(primitive.world_from_local.w_axis.truncate());
                self.translucent_by_mesh[mesh].push((distance, instance));
            } else {
                self.opaque_by_mesh[mesh].push(instance);
            }
        }

        self.instances.clear();
        self.opaque.clear();
        self.translucent.clear();
        for (mesh, run) in self.opaque_by_mesh.iter().enumerate() {
            if !run.is_empty() {
                let start = self.instances.len() as u32;
                self.instances.extend_from_slice(run);
                self.opaque.push(MeshDraw {
                    mesh,
                    instances: start..self.instances.len() as u32,
                });
            }
        }
        // Translucent runs: far to near inside each run, runs ordered by their farthest member.
        let mut runs: Vec<(f32, usize)> = Vec::new();
        for (mesh, run) in self.translucent_by_mesh.iter_mut().enumerate() {
            if !run.is_empty() {
                run.sort_by(|a, b| b.0.total_cmp(&a.0));
                runs.push((run[0].0, mesh));
            }
        }
        runs.sort_by(|a, b| b.0.total_cmp(&a.0));
        for (_, mesh) in runs {
            let start = self.instances.len() as u32;
            self.instances.extend(
                self.translucent_by_mesh[mesh]
                    .iter()
                    .map(|(_, instance)| *instance),
            );
            self.translucent.push(MeshDraw {
                mesh,
                instances: start..self.instances.len() as u32,
            });
        }
        Ok(())
    }
}

/// The mesh a primitive draws and its GPU instance; `None` when its transform, shape or
/// material is not finite (NaN must not reach the GPU).
fn instance_of(
    primitive: &Primitive,
    model_count: usize,
) -> Result<Option<(usize, MeshInstance)>, RenderError> {
    let (mesh, scale, half_height) = match primitive.shape {
        Shape::Capsule {
            radius_m,
            half_height_m,
        } => {
            let radius = radius_m.max(1e-6);
            (
                builtin::CAPSULE,
                Vec3::splat(radius),
                half_height_m.max(0.0) / radius,
            )
        }
        Shape::Box { half_extents_m } => (builtin::BOX, half_extents_m, 0.0),
        Shape::Sphere { radius_m } => (builtin::SPHERE, Vec3::splat(radius_m), 0.0),
        Shape::Plane { half_size_m } => (
            builtin::PLANE,
            Vec3::new(half_size_m.x, 1.0, half_size_m.y),
            0.0,
        ),
        Shape::Model(id) => {
            if id.0 as usize >= model_count {
                return Err(RenderError::UnknownModel {
                    id: id.0,
                    uploaded: model_count,
                });
            }
            (builtin::COUNT + id.0 as usize, Vec3::ONE, 0.0)
        }
    };
    let model = primitive.world_from_local * Mat4::from_scale(scale);
    let material = &primitive.material;
    let color = material.color;
    let finite = model.is_finite()
        && half_height.is_finite()
        && [
            color.r,
            color.g,
            color.b,
            material.opacity,
            material.roughness,
        ]
        .iter()
        .all(|v| v.is_finite());
    if !finite {
        return Ok(None);
    }
    let normal = Mat3::from_mat4(model).inverse().transpose();
    // A zero scale makes the inverse infinite; such an instance is invisible anyway.
    let normal = if normal.is_finite() {
        normal
    } else {
        Mat3::IDENTITY
    };
    Ok(Some((
        mesh,
        MeshInstance {
            model: model.to_cols_array_2d(),
            normal: [normal.x_axis, normal.y_axis, normal.z_axis].map(|c| c.extend(0.0).to_array()),
            color: [color.r, color.g, color.b, material.opacity.clamp(0.0, 1.0)],
            params: [material.roughness.clamp(0.0, 1.0), half_height, 0.0, 0.0],
        },
    )))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw_list::Material;
    use crate::model::ModelId;

    #[test]
    fn one_run_per_mesh_and_pass_with_ghosts_far_to_near() {
        let mut list = DrawList::default();
        let ghost = Material::default().with_opacity(0.4);
        for x in 0..3 {
            let at = Mat4::from_translation(Vec3::new(x as f32, 0.0, 0.0));
            list.push_primitive(Shape::Sphere { radius_m: 0.1 }, at, Material::default());
            list.push_primitive(
                Shape::Capsule {
                    radius_m: 0.1,
                    half_height_m: 0.3,
                },
                at,
                Material::default(),
            );
            list.push_primitive(
                Shape::Capsule {
                    radius_m: 0.1,
                    half_height_m: 0.3,
                },
                at,
                ghost,
            );
        }
        let mut batches = MeshBatches::default();
        batches.build(&list, Vec3::new(10.0, 0.0, 0.0), 0).unwrap();
        assert_eq!(
            batches.opaque,
            vec![
                MeshDraw {
                    mesh: builtin::CAPSULE,
                    instances: 0..3
                },
                MeshDraw {
                    mesh: builtin::SPHERE,
                    instances: 3..6
                },
            ]
        );
        assert_eq!(
            batches.translucent,
            vec![MeshDraw {
                mesh: builtin::CAPSULE,
                instances: 6..9
            }]
        );
        let xs: Vec<f32> = batches.instances[6..]
            .iter()
            .map(|i| i.model[3][0])
            .collect();
        assert_eq!(
            xs,
            vec![0.0, 1.0, 2.0],
            "farthest from the eye at x = 10 first"
        );
        assert_eq!(batches.instances[6].color[3], 0.4);
        // Capsule half-height is carried in radius units.
        assert!((batches.instances[0].params[1] - 3.0).abs() < 1e-5);
    }

    #[test]
    fn non_finite_and_invisible_primitives_are_skipped() {
        let mut list = DrawList::default();
        let sphere = Shape::Sphere { radius_m: 0.1 };
        list.push_primitive(
            sphere,
            Mat4::from_translation(Vec3::NAN),
            Material::default(),
        );
        list.push_primitive(
            sphere,
            Mat4::IDENTITY,
            Material::default().with_roughness(f32::NAN),
        );
        list.push_primitive(
            Shape::Sphere {
                radius_m: f32::INFINITY,
            },
            Mat4::IDENTITY,
            Material::default(),
        );
        list.push_primitive(
            sphere,
            Mat4::IDENTITY,
            Material::default().with_opacity(0.0),
        );
        list.push_primitive(sphere, Mat4::IDENTITY, Material::default());
        let mut batches = MeshBatches::default();
        batches.build(&list, Vec3::ZERO, 0).unwrap();
        assert_eq!(batches.instances.len(), 1);
        assert!(
            batches.instances[0]
                .model
                .iter()
                .flatten()
                .all(|v| v.is_finite())
        );
    }

    #[test]
    fn unknown_model_is_an_error() {
        let mut list = DrawList::default();
        list.push_primitive(
            Shape::Model(ModelId(2)),
            Mat4::IDENTITY,
            Material::default(),
        );
        let err = MeshBatches::default()
            .build(&list, Vec3::ZERO, 1)
            .unwrap_err();
        assert!(
            matches!(err, RenderError::UnknownModel { id: 2, uploaded: 1 }),
            "{err}"
        );
    }

    #[test]
    fn box_normals_stay_perpendicular_under_non_uniform_scale() {
        let mut list = DrawList::default();
        list.push_primitive(
            Shape::Box {
                half_extents_m: Vec3::new(2.0, 0.5, 1.0),
            },
            Mat4::IDENTITY,
            Material::default(),
        );
        let mut batches = MeshBatches::default();
        batches.build(&list, Vec3::ZERO, 0).unwrap();
        let n = batches.instances[0].normal;
        // Inverse-transpose of diag(2, 0.5, 1) is diag(0.5, 2, 1).
        assert_eq!([n[0][0], n[1][1], n[2][2]], [0.5, 2.0, 1.0]);
    }
}
