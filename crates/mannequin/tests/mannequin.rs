//! The mannequin of real characters (the stand-in, CMU): bound, closed, outward, blended.
#![expect(clippy::unwrap_used, reason = "test helpers unwrap")]

use std::collections::BTreeMap;

use glam::{Mat4, Quat, Vec3};
use kdcap_mannequin::{Capsule, Mannequin, MannequinError, Segment, segments_of};
use kdcap_mocap::{UnitScale, read_bvh_file};
use kdcap_physics::{BuildOptions, CharacterSpec};
use kdcap_testkit::testdata;

fn standin() -> CharacterSpec {
    let skeleton = kdcap_performer::humanoid_skeleton(1.75);
    CharacterSpec::from_skeleton(&skeleton, 1.0, &BuildOptions::default()).unwrap()
}

fn cmu(file: &str) -> Option<CharacterSpec> {
    let path = testdata::shared_data(&format!("mocap/cmu/{file}"))?;
    let clip = read_bvh_file(&path).unwrap();
    let unit = UnitScale::detect(clip.skeleton()).metres_per_unit as f32;
    Some(CharacterSpec::from_skeleton(clip.skeleton(), unit, &BuildOptions::default()).unwrap())
}

/// Every property the renderer and the glTF export rely on.
fn check(spec: &CharacterSpec) -> Mannequin {
    let segments = segments_of(spec);
    let mesh = Mannequin::build(&segments).unwrap();
    let n = mesh.positions.len();
    assert_eq!(mesh.normals.len(), n);
    assert_eq!(mesh.joints.len(), n);
    assert_eq!(mesh.weights.len(), n);
    assert_eq!(mesh.indices.len() % 3, 0);
    assert_eq!(mesh.parts.len(), segments.len());
    assert_eq!(mesh.inverse_bind.len(), segments.len());

    // Bound: weights sum to 1, non-negative, largest first, joints valid, the first one weighted.
    for (v, (j, w)) in mesh.joints.iter().zip(&mesh.weights).enumerate() {
        let sum: f32 = w.iter().sum();
        assert!((sum - 1.0).abs() < 1e-6, "vertex {v}: weights sum {sum}");
        assert!(
            w.iter().all(|x| *x >= 0.0 && x.is_finite()),
            "vertex {v}: {w:?}"
        );
        assert!(w.windows(2).all(|p| p[0] >= p[1]), "vertex {v}: {w:?}");
        assert!(w[0] > 0.0);
        assert!(j.iter().all(|&i| usize::from(i) < segments.len()));
        assert!(
            (0..4).all(|k| w[k] > 0.0 || j[k] == 0),
            "vertex {v}: {j:?} {w:?}"
        );
        let used: Vec<u16> = (0..4).filter(|&k| w[k] > 0.0).map(|k| j[k]).collect();
        let mut distinct = used.clone();
        distinct.dedup();
        distinct.sort_unstable();
        distinct.dedup();
        assert_eq!(
            distinct.len(),
            used.len(),
            "vertex {v}: a joint twice: {j:?} {w:?}"
        );
    }

    // Closed and consistently wound: every directed edge once, its reverse once.
    let mut edges: BTreeMap<(u32, u32), u32> = BTreeMap::new();
    for t in mesh.indices.chunks(3) {
        assert!(t.iter().all(|&i| (i as usize) < n));
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            *edges.entry((a, b)).or_default() += 1;
        }
    }
    for (&(a, b), &count) in &edges {
        assert_eq!(count, 1, "edge {a}-{b} used {count} times");
        assert_eq!(edges.get(&(b, a)), Some(&1), "edge {a}-{b} has no twin");
    }

    // Outward: each part encloses a positive volume (counter-clockwise from outside), and every
    // normal points away from its capsule's axis.
    for (s, part) in mesh.parts.iter().enumerate() {
        let seg = &segments[s];
        let c = seg.surface();
        let centre = seg.rest_translation + seg.rest_rotation * c.centre;
        let axis = seg.rest_rotation * c.rotation * Vec3::Y;
        let mut volume = 0.0_f64;
        for t in mesh.indices.chunks(3) {
            if !part.contains(&(t[0] as usize)) {
                continue;
            }
            let [a, b, cc] = [0, 1, 2].map(|k| (mesh.positions[t[k] as usize] - centre).as_dvec3());
            volume += a.dot(b.cross(cc)) / 6.0;
        }
        let r = f64::from(c.radius);
        let exact = std::f64::consts::PI * r * r * (2.0 * f64::from(c.half_height) + 4.0 / 3.0 * r);
        assert!(
            volume > 0.9 * exact && volume <= exact,
            "{}: volume {volume} of {exact}",
            seg.name
        );
        for v in part.clone() {
            let p = mesh.positions[v] - centre;
            let along = p.dot(axis).clamp(-c.half_height, c.half_height);
            let out = p - axis * along;
            assert!((out.length() - c.radius).abs() < 1e-4 * (1.0 + c.radius));
            let normal = mesh.normals[v];
            assert!((normal.length() - 1.0).abs() < 1e-5);
            assert!(
                normal.dot(out.normalize()) > 0.999,
                "{} vertex {v}",
                seg.name
            );
        }
    }

    // Skinned with every joint at rest (world = rest), the mesh stays where it is.
    let rest: Vec<Mat4> = segments.iter().map(Segment::rest_matrix).collect();
    for (v, p) in mesh.positions.iter().enumerate() {
        let skinned = skin(&mesh, &rest, v);
        assert!(skinned.distance(*p) < 1e-4, "vertex {v}");
    }
    mesh
}

fn skin(mesh: &Mannequin, world: &[Mat4], v: usize) -> Vec3 {
    (0..4)
        .map(|k| {
            let j = usize::from(mesh.joints[v][k]);
            (world[j] * mesh.inverse_bind[j]).transform_point3(mesh.positions[v])
                * mesh.weights[v][k]
        })
        .sum()
}

#[test]
fn the_standin_mannequin_is_bound_closed_and_outward() {
    let spec = standin();
    let mesh = check(&spec);
    assert_eq!(mesh.parts.len(), spec.segment_count());
    // The mesh is the size of the character.
    let top = mesh.positions.iter().map(|p| p.y).fold(f32::MIN, f32::max);
    let bottom = mesh.positions.iter().map(|p| p.y).fold(f32::MAX, f32::min);
    assert!(
        (top - bottom - spec.height_m).abs() < 0.1 * spec.height_m,
        "{top} {bottom}"
    );
}

#[test]
fn limb_surfaces_end_in_a_ball_on_their_joint() {
    let segments = segments_of(&standin());
    for name in [
        "left_forearm",
        "right_shin",
        "left_upper_arm",
        "right_thigh",
        "head",
    ] {
        let s = segments.iter().find(|s| s.name == name).unwrap();
        let (c, surface) = (s.capsule, s.surface());
        assert!(
            (surface.half_height - c.half_height - 0.5 * c.radius).abs() < 1e-6,
            "{name}"
        );
        let axis = surface.rotation * Vec3::Y;
        let ball = [-1.0, 1.0].map(|sign| surface.centre + axis * sign * surface.half_height);
        let nearest = ball.iter().map(|b| b.length()).fold(f32::MAX, f32::min);
        assert!(nearest < 1e-4, "{name}: ball {nearest} m from the joint");
    }
    // The pelvis (no parent) and the feet (heel behind the ankle) keep their capsules.
    for name in ["pelvis", "left_foot"] {
        let s = segments.iter().find(|s| s.name == name).unwrap();
        assert_eq!(s.surface(), s.capsule, "{name}");
    }
}

#[test]
fn cmu_characters_unscaled_and_metre_scaled_get_a_mannequin() {
    for file in ["131_01.bvh", "scaled_131_01.bvh"] {
        let Some(spec) = cmu(file) else {
            return;
        };
        let mesh = check(&spec);
        assert_eq!(mesh.parts.len(), 18, "{file}");
    }
}

#[test]
fn joints_blend_smoothly_from_parent_to_child() {
    let spec = standin();
    let segments = segments_of(&spec);
    let mesh = Mannequin::build(&segments).unwrap();
    let find = |name: &str| segments.iter().position(|s| s.name == name).unwrap();
    for (child, parent) in [
        ("left_forearm", "left_upper_arm"),
        ("right_shin", "right_thigh"),
    ] {
        let (c, p) = (find(child), find(parent));
        // The child's side: the child and every segment below it (the forearm's far end
        // blends into the hand).
        let below = |mut s: usize| loop {
            if s == c {
                return true;
            }
            match segments[s].parent {
                Some(up) => s = up,
                None => return false,
            }
        };
        let child_side = |v: usize| -> f32 {
            (0..4)
                .filter(|&k| below(usize::from(mesh.joints[v][k])))
                .map(|k| mesh.weights[v][k])
                .sum()
        };
        let at = segments[c].rest_translation;
        // Along the two parts: the child's side has no share at the parent's far end, all of
        // it at the child's, and a ring or more of shares in between.
        let mut samples: Vec<(f32, f32)> = mesh.parts[c]
            .clone()
            .chain(mesh.parts[p].clone())
            .map(|v| {
                let dir = (segments[c].rest_translation
                    + segments[c].rest_rotation * segments[c].capsule.centre
                    - at)
                    .normalize();
                ((mesh.positions[v] - at).dot(dir), child_side(v))
            })
            .collect();
        samples.sort_by(|a, b| a.0.total_cmp(&b.0));
        let blended = samples
            .iter()
            .filter(|(_, w)| *w > 0.05 && *w < 0.95)
            .count();
        assert!(blended >= 2 * 16, "{child}: {blended} blended vertices");
        assert!(
            samples.first().unwrap().1 < 0.01,
            "{child}: parent's far end"
        );
        assert!(samples.last().unwrap().1 > 0.99, "{child}: child's far end");
        // A vertex on the joint's plane is shared about evenly.
        let on_plane = samples
            .iter()
            .min_by(|a, b| a.0.abs().total_cmp(&b.0.abs()))
            .unwrap();
        assert!((on_plane.1 - 0.5).abs() < 0.3, "{child}: {on_plane:?}");
    }

    // Bending the child about its joint moves the blended vertices part of the way only.
    let c = find("left_forearm");
    let mut world: Vec<Mat4> = segments.iter().map(Segment::rest_matrix).collect();
    let bend = Quat::from_rotation_z(1.2);
    world[c] = Mat4::from_rotation_translation(
        bend * segments[c].rest_rotation,
        segments[c].rest_translation,
    );
    for v in 0..mesh.positions.len() {
        let w: f32 = (0..4)
            .filter(|&k| usize::from(mesh.joints[v][k]) == c)
            .map(|k| mesh.weights[v][k])
            .sum();
        let moved = skin(&mesh, &world, v).distance(mesh.positions[v]);
        if w == 0.0 {
            assert!(moved < 1e-5, "vertex {v} does not follow the forearm");
        }
    }
}

#[test]
fn bad_segments_are_refused_with_the_reason() {
    let capsule = Capsule {
        centre: Vec3::ZERO,
        rotation: Quat::IDENTITY,
        radius: 0.1,
        half_height: 0.2,
    };
    let segment = |parent, capsule| Segment {
        name: "s".into(),
        parent,
        rest_translation: Vec3::ZERO,
        rest_rotation: Quat::IDENTITY,
        capsule,
    };
    assert_eq!(Mannequin::build(&[]), Err(MannequinError::Empty));
    let err = Mannequin::build(&[segment(Some(0), capsule)]).unwrap_err();
    assert!(
        err.to_string()
            .contains("parent 0 is not an earlier segment"),
        "{err}"
    );
    for bad in [
        Capsule {
            radius: 0.0,
            ..capsule
        },
        Capsule {
            radius: f32::NAN,
            ..capsule
        },
        Capsule {
            half_height: -1.0,
            ..capsule
        },
    ] {
        let err = Mannequin::build(&[segment(None, bad)]).unwrap_err();
        assert!(
            matches!(err, MannequinError::BadShape { index: 0, .. }),
            "{err}"
        );
    }
    // A sphere (no cylinder) is still closed.
    let sphere = Mannequin::build(&[segment(
        None,
        Capsule {
            half_height: 0.0,
            ..capsule
        },
    )])
    .unwrap();
    assert_eq!(sphere.indices.len() % 3, 0);
    assert!(sphere.weights.iter().all(|w| w[0] == 1.0));
}
