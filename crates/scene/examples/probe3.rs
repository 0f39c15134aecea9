//! Temporary probe: joint servo only, zero gravity.
use kdcap_physics::*;
use kdcap_mocap::LiveSource;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kq: f32 = args[1].parse().unwrap(); let dq: f32 = args[2].parse().unwrap();
    let expl = args.get(3).is_some();
    let perf = kdcap_performer::Performance::from_file(std::path::Path::new("assets/performances/default.ron"), 1.75).unwrap();
    let mut src = kdcap_performer::Performer::new("x", perf, 120.0);
    let mut v = Vec::new(); src.poll(0.0, &mut v);
    let spec = CharacterSpec::from_skeleton(src.skeleton(), 1.0, &BuildOptions::default()).unwrap();
    let mut world = PhysicsWorld::new(&WorldSettings { gravity_m_per_s2: glam::Vec3::ZERO, ground_friction: None, ..WorldSettings::default() });
    let targets = spec.targets(&v[0].pose);
    let ch = Character::insert(&mut world, spec, &targets.poses, &CharacterOptions::default());
    // perturb: spin the left forearm
    let h = ch.bodies()[5]; world.rapier.bodies[h].set_angvel(glam::Vec3::new(0.0, 0.0, 5.0), true);
    let vel = TargetVelocities::zero(targets.com_m.len());
    let mut inertia = Vec::new();
    let form = if expl { ServoForm::Explicit } else { ServoForm::Stable };
    for k in 0..2400 {
        ch.outboard_inertia(&world, &mut inertia);
        for j in 1..targets.com_m.len() {
            ch.apply_joint_servo(&mut world, j, targets.joint_rotations[j], vel.joint_angular_velocity_rad_per_s[j], &inertia[j], PdGains::new(kq, dq), form);
        }
        world.step();
        if k % 240 == 0 { println!("t={:.2} KE={:.4} pel={:.3?}", world.time_s(), ch.kinetic_energy_j(&world), world.rapier.bodies[ch.bodies()[0]].translation()); }
    }
}
