//! The character in motion: servo stability, a dropped ragdoll, determinism, outboard inertia,
//! no self-overlap at rest.

use glam::{DMat3, DVec3, Vec3};
use kdcap_mocap::{Clip, UnitScale, read_bvh_file};
use kdcap_physics::rapier3d::parry::query;
use kdcap_physics::rapier3d::prelude::{ColliderBuilder, RigidBodyBuilder};
use kdcap_physics::{
    BuildOptions, Character, CharacterOptions, CharacterSpec, PdGains, PhysicsWorld, ServoForm,
    TargetVelocities, WorldSettings, servo_acceleration,
};
use kdcap_testkit::testdata;

fn cmu_clip() -> Option<Clip> {
    let path = testdata::shared_data("mocap/cmu/131_01.bvh")?;
    Some(read_bvh_file(&path).expect("shared BVH parses"))
}

fn cmu_spec(clip: &Clip) -> CharacterSpec {
    let m = UnitScale::detect(clip.skeleton()).metres_per_unit as f32;
    CharacterSpec::from_skeleton(clip.skeleton(), m, &BuildOptions::default())
        .expect("CMU skeleton builds")
}

/// Runs one free body (no gravity) under the Cartesian servo from 0.1 m off target for 2 s;
/// returns the error magnitude after every step.
fn one_body_servo(form: ServoForm, dt_s: f32) -> Vec<f32> {
    let settings = WorldSettings {
        dt_s,
        gravity_m_per_s2: Vec3::ZERO,
        ground_friction: None,
        ..WorldSettings::default()
    };
    let mut world = PhysicsWorld::new(&settings);
    let body = world
        .rapier
        .bodies
        .insert(RigidBodyBuilder::dynamic().translation(Vec3::new(0.1, 0.0, 0.0)));
    world.rapier.colliders.insert_with_parent(
        ColliderBuilder::ball(0.05).mass(1.5),
        body,
        &mut world.rapier.bodies,
    );
    let gains = PdGains::new(125.0 * 160.0, 125.0 * 25.0);
    let target = Vec3::ZERO;
    let steps = (2.0 / dt_s).round() as usize;
    let mut errors = Vec::with_capacity(steps);
    for _ in 0..steps {
        let b = &mut world.rapier.bodies[body];
        let mass = b.mass();
        let a = servo_acceleration(form, gains, target - b.translation(), -b.linvel(), dt_s);
        b.add_force(a * mass, true);
        world.step();
        let e = world.rapier.bodies[body].translation().length();
        errors.push(if e.is_finite() { e } else { f32::INFINITY });
    }
    errors
}

#[test]
fn stable_servo_converges_where_the_explicit_one_diverges() {
    for dt in [1.0 / 120.0, 1.0 / 480.0] {
        let errors = one_body_servo(ServoForm::Stable, dt);
        // Converges: under 0.01 mm after 2 s (the slow mode of the overdamped servo decays
        // at kp/dp = 6.4 s⁻¹)…
        assert!(
            errors.last().unwrap() < &1e-5,
            "dt {dt}: final {:?}",
            errors.last()
        );
        // …with no growing oscillation: the error never grows from one step to the next.
        for w in errors.windows(2) {
            assert!(
                w[1] <= w[0] * (1.0 + 1e-6) + 1e-9,
                "dt {dt}: {} → {}",
                w[0],
                w[1]
            );
        }
    }
    // The paper's explicit form at 1/120 s: h·dp = 26, far past the stability bound of 2.
    let explicit = one_body_servo(ServoForm::Explicit, 1.0 / 120.0);
    let grown = explicit.iter().position(|e| *e > 1.0);
    assert!(
        grown.is_some_and(|n| n < 20),
        "explicit at 1/120 s: {:?}",
        &explicit[..10]
    );
    // Even at 1/480 s (h·dp = 6.5) the explicit foot servo is unstable (it needs h < 2/dp):
    // the error grows past twice its start, until rapier's velocity clamp bounds it.
    let explicit = one_body_servo(ServoForm::Explicit, 1.0 / 480.0);
    let worst = explicit.iter().copied().fold(0.0, f32::max);
    println!("explicit at 1/480 s: largest error {worst} m (start 0.1 m)");
    assert!(worst > 0.2, "explicit at 1/480 s: largest error {worst} m");
}

/// Pairs of this character's colliders two joints apart (siblings, grandparent and grandchild)
/// that touch or overlap. Such pairs would press on each other in every pose; farther pairs
/// (a hand on a thigh in CMU's arms-down rest pose) touch only in some poses, as people do.
fn self_overlaps(world: &PhysicsWorld, character: &Character) -> Vec<(usize, usize, f32)> {
    let segs = &character.spec().segments;
    let ancestors = |mut s: usize| {
        let mut out = vec![s];
        while let Some(p) = segs[s].parent {
            out.push(p);
            s = p;
        }
        out
    };
    let tree_distance = |a: usize, b: usize| {
        let (pa, pb) = (ancestors(a), ancestors(b));
        let common = pa.iter().position(|x| pb.contains(x)).expect("one tree");
        common
            + pb.iter()
                .position(|x| *x == pa[common])
                .expect("common ancestor")
    };
    let mut out = Vec::new();
    for a in 0..segs.len() {
        for b in (a + 1)..segs.len() {
            if tree_distance(a, b) != 2 {
                continue;
            }
            let ca = &world.rapier.colliders[character.colliders()[a]];
            let cb = &world.rapier.colliders[character.colliders()[b]];
            let d = query::distance(ca.position(), ca.shape(), cb.position(), cb.shape())
                .expect("capsule distance")
                .distance;
            if d <= 0.0 {
                out.push((a, b, d));
            }
        }
    }
    out
}

#[test]
fn capsules_two_joints_apart_do_not_touch_in_the_rest_pose() {
    let mut skeletons = vec![(
        "stand-in".to_owned(),
        kdcap_performer::humanoid_skeleton(1.75),
        1.0_f32,
    )];
    if let Some(files) = testdata::shared_data_files("mocap", ".bvh") {
        for path in files {
            let clip = read_bvh_file(&path).unwrap();
            let m = UnitScale::detect(clip.skeleton()).metres_per_unit as f32;
            skeletons.push((path.display().to_string(), clip.skeleton().clone(), m));
        }
    }
    for (name, skeleton, m) in skeletons {
        let Ok(spec) = CharacterSpec::from_skeleton(&skeleton, m, &BuildOptions::default()) else {
            continue;
        };
        let mut world = PhysicsWorld::new(&WorldSettings::default());
        let layout = spec.reference_layout.clone();
        let character = Character::insert(&mut world, spec, &layout, &CharacterOptions::default());
        let overlaps = self_overlaps(&world, &character);
        let kinds: Vec<String> = overlaps
            .iter()
            .map(|(a, b, _)| {
                let s = &character.spec().segments;
                format!("{}-{}", s[*a].kind, s[*b].kind)
            })
            .collect();
        assert!(overlaps.is_empty(), "{name}: {kinds:?}");
    }
}

/// The CMU character in its rest pose, lifted so that its lowest point is at `height_m`.
fn dropped_ragdoll(clip: &Clip, height_m: f32) -> (PhysicsWorld, Character) {
    let spec = cmu_spec(clip);
    let mut layout = spec.reference_layout.clone();
    let mut world = PhysicsWorld::new(&WorldSettings::default());
    let lowest = spec.lowest_point_y_m(&layout);
    for o in &mut layout.origins_m {
        o.y += height_m - lowest;
    }
    let character = Character::insert(&mut world, spec, &layout, &CharacterOptions::default());
    (world, character)
}

#[test]
fn dropped_ragdoll_comes_to_rest_on_the_ground() {
    let Some(clip) = cmu_clip() else {
        return;
    };
    let (mut world, character) = dropped_ragdoll(&clip, 1.0);
    assert!((character.lowest_point_y_m(&world) - 1.0).abs() < 1e-4);
    let steps = (3.0 / world.dt_s()).round() as usize;
    let mut worst_penetration = 0.0_f32;
    for _ in 0..steps {
        world.step();
        worst_penetration = worst_penetration.max(-character.lowest_point_y_m(&world));
    }
    let mut state = kdcap_physics::CharacterState::default();
    character.read_state(&world, &mut state);
    assert!(
        state
            .segments
            .iter()
            .all(|s| s.com_m.is_finite() && s.com_velocity_m_per_s.is_finite()),
        "NaN in the state"
    );
    let penetration = -character.lowest_point_y_m(&world);
    let separation = character.max_joint_separation_m(&world);
    let energy = character.kinetic_energy_j(&world);
    println!(
        "at rest: penetration {penetration} m (worst {worst_penetration} m during the fall), \
         joint separation {separation} m, kinetic energy {energy} J"
    );
    assert!(penetration < 0.01, "penetration {penetration} m");
    assert!(separation < 1e-3, "joint separation {separation} m");
    assert!(energy < 1e-3, "kinetic energy {energy} J");
}

/// One servo-driven run from the same input: the held frame-100 pose of `131_01`.
fn servo_run(clip: &Clip, steps: usize) -> Vec<u64> {
    let spec = cmu_spec(clip);
    let targets = spec.targets(&clip.pose(100));
    let velocities = TargetVelocities::zero(spec.segment_count());
    let mut world = PhysicsWorld::new(&WorldSettings::default());
    let character = Character::insert(
        &mut world,
        spec,
        &targets.poses,
        &CharacterOptions::default(),
    );
    let gains = PdGains::new(160.0, 25.0);
    let joint_gains = PdGains::new(450.0, 10.0);
    let mut inertia = Vec::new();
    let mut hashes = Vec::new();
    for _ in 0..steps {
        character.outboard_inertia(&world, &mut inertia);
        for (s, joint_inertia) in inertia.iter().enumerate() {
            character.apply_cartesian_servo(
                &mut world,
                s,
                targets.com_m[s],
                velocities.com_m_per_s[s],
                gains,
                ServoForm::Stable,
            );
            character.apply_joint_servo(
                &mut world,
                s,
                targets.joint_rotations[s],
                Vec3::ZERO,
                joint_inertia,
                joint_gains,
                ServoForm::Stable,
            );
        }
        world.step();
        hashes.push(world.state_hash());
    }
    hashes
}

#[test]
fn two_runs_of_the_same_input_give_identical_state_hashes() {
    let Some(clip) = cmu_clip() else {
        return;
    };
    let a = servo_run(&clip, 480);
    let b = servo_run(&clip, 480);
    assert_eq!(a, b);
    // The hash does see the motion.
    assert_ne!(a[0], a[479]);
}

fn brute_force_outboard(
    masses: &[kdcap_physics::BodyMass],
    parents: &[Option<usize>],
    joint: usize,
    point: DVec3,
) -> DMat3 {
    let is_outboard = |mut b: usize| loop {
        if b == joint {
            return true;
        }
        match parents[b] {
            Some(p) => b = p,
            None => return false,
        }
    };
    let mut sum = DMat3::ZERO;
    for (b, m) in masses.iter().enumerate() {
        if !is_outboard(b) {
            continue;
        }
        let r = m.com_m - point;
        let shift = DMat3::from_diagonal(DVec3::splat(r.length_squared()))
            - DMat3::from_cols(r * r.x, r * r.y, r * r.z);
        sum += m.inertia_kg_m2 + shift * m.mass_kg;
    }
    sum
}

#[test]
fn outboard_inertia_matches_brute_force_parallel_axis() {
    let Some(clip) = cmu_clip() else {
        return;
    };
    let spec = cmu_spec(&clip);
    let targets = spec.targets(&clip.pose(300));
    let mut world = PhysicsWorld::new(&WorldSettings::default());
    let character = Character::insert(
        &mut world,
        spec,
        &targets.poses,
        &CharacterOptions::default(),
    );
    // Let it move a little so the bodies are not exactly at the targets.
    for _ in 0..50 {
        world.step();
    }
    let mut masses = Vec::new();
    character.body_masses(&world, &mut masses);
    let parents: Vec<_> = character.spec().segments.iter().map(|s| s.parent).collect();
    let mut inertia = Vec::new();
    character.outboard_inertia(&world, &mut inertia);
    for (j, fast) in inertia.iter().enumerate() {
        let point = world.rapier.bodies[character.bodies()[j]]
            .translation()
            .as_dvec3();
        let slow = brute_force_outboard(&masses, &parents, j, point);
        let diff = (*fast - slow).to_cols_array();
        let norm = |m: &[f64]| m.iter().map(|v| v * v).sum::<f64>().sqrt();
        let rel = norm(&diff) / norm(&slow.to_cols_array());
        assert!(rel < 1e-9, "joint {j}: relative error {rel}");
        // Symmetric positive definite.
        let asym = norm(&(*fast - fast.transpose()).to_cols_array()) / norm(&fast.to_cols_array());
        assert!(asym < 1e-12, "joint {j}: asymmetry {asym}");
        assert!(fast.determinant() > 0.0);
    }
}
