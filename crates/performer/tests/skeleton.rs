//! The built-in skeleton: conventional names, BVH channels, End Sites, and proportions that
//! put the head top at the requested height and the feet on the floor.

use kdcap_mocap::{Channel, Pose};
use kdcap_performer::{JOINT_NAMES, Proportions, humanoid_skeleton, joint};

#[test]
fn names_channels_and_end_sites_are_conventional() {
    let skeleton = humanoid_skeleton(1.75);
    let names: Vec<&str> = skeleton.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, JOINT_NAMES);
    assert_eq!(skeleton.joints[0].parent, None);
    assert_eq!(skeleton.joints[0].channels.len(), 6);
    assert!(
        skeleton.joints[0].channels[..3]
            .iter()
            .all(|c| c.is_position())
    );
    for j in &skeleton.joints[1..] {
        assert_eq!(
            j.channels,
            [Channel::Zrotation, Channel::Xrotation, Channel::Yrotation],
            "{}",
            j.name
        );
        assert!(
            j.parent
                .is_some_and(|p| p < skeleton.find(&j.name).unwrap())
        );
    }
    let with_end: Vec<&str> = skeleton
        .joints
        .iter()
        .filter(|j| j.end_site.is_some())
        .map(|j| j.name.as_str())
        .collect();
    assert_eq!(
        with_end,
        ["Head", "LeftHand", "RightHand", "LeftToe", "RightToe"]
    );
    assert_eq!(skeleton.find("LeftForeArm"), Some(joint::FOREARM[0]));
    assert_eq!(skeleton.find("RightToe"), Some(joint::TOE[1]));
}

#[test]
fn rest_pose_stands_on_the_floor_at_the_given_height() {
    for height in [1.2_f32, 1.75, 2.4] {
        let skeleton = humanoid_skeleton(height);
        let world = Pose::rest(&skeleton).forward_kinematics(&skeleton);
        let head = joint::HEAD;
        let top = world.positions[head] + skeleton.joints[head].end_site.unwrap();
        assert!(
            (top.y - height).abs() < 1.0e-5,
            "head top {top} for {height}"
        );
        for side in 0..2 {
            assert!(world.positions[joint::TOE[side]].y.abs() < 1.0e-5);
            let p = Proportions::from_height(height);
            assert!((world.positions[joint::FOOT[side]].y - p.ankle_height_m()).abs() < 1.0e-5);
            // Left on +X, facing +Z: the toes are ahead of the ankles.
            assert!(
                world.positions[joint::UP_LEG[side]].x * if side == 0 { 1.0 } else { -1.0 } > 0.0
            );
            assert!(world.positions[joint::TOE[side]].z > world.positions[joint::FOOT[side]].z);
        }
        // Drillis & Contini: upper arm 0.186 H, forearm 0.146 H, thigh 0.245 H, shank 0.246 H.
        let len = |a: usize, b: usize| world.positions[a].distance(world.positions[b]) / height;
        assert!((len(joint::ARM[0], joint::FOREARM[0]) - 0.186).abs() < 1.0e-5);
        assert!((len(joint::FOREARM[1], joint::HAND[1]) - 0.146).abs() < 1.0e-5);
        assert!((len(joint::UP_LEG[0], joint::LEG[0]) - 0.245).abs() < 1.0e-5);
        assert!((len(joint::LEG[1], joint::FOOT[1]) - 0.246).abs() < 1.0e-5);
    }
}
