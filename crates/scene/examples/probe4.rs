//! Temporary probe: one joint's error over time.
use kdcap_physics::*;
use kdcap_mocap::LiveSource;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let j: usize = args[1].parse().unwrap(); let kq: f32 = args[2].parse().unwrap(); let dq: f32 = args[3].parse().unwrap();
    let perf = kdcap_performer::Performance::from_file(std::path::Path::new("assets/performances/default.ron"), 1.75).unwrap();
    let mut src = kdcap_performer::Performer::new("x", perf, 120.0);
    let mut v = Vec::new(); src.poll(0.0, &mut v);
    let spec = CharacterSpec::from_skeleton(src.skeleton(), 1.0, &BuildOptions::default()).unwrap();
    let mut world = PhysicsWorld::new(&WorldSettings { gravity_m_per_s2: glam::Vec3::ZERO, ground_friction: None, ..WorldSettings::default() });
    let mut targets = spec.targets(&v[0].pose);
    let ch = Character::insert(&mut world, spec, &targets.poses, &CharacterOptions::default());
    targets.joint_rotations[j] = glam::Quat::from_rotation_x(0.3) * targets.joint_rotations[j];
    let vel = TargetVelocities::zero(targets.com_m.len());
    let mut inertia = Vec::new();
    let mut st = CharacterState::default();
    for k in 0..960 {
        ch.outboard_inertia(&world, &mut inertia);
        let u = ch.apply_joint_servo(&mut world, j, targets.joint_rotations[j], vel.joint_angular_velocity_rad_per_s[j], &inertia[j], PdGains::new(kq, dq), ServoForm::Stable);
        world.step();
        ch.read_state(&world, &mut st);
        if k % 48 == 0 { println!("t={:.2} err={:.4} KE={:.4} u={:.3?} I={:.4?}", world.time_s(), kdcap_kd::angle_between(targets.joint_rotations[j], st.joints[j].rotation), ch.kinetic_energy_j(&world), u, inertia[j].x_axis); }
    }
}
