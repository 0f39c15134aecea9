//! Fuzzes the BVH reader: any bytes either fail with an error that formats to one line, or
//! give a clip whose poses are finite and which survives write → read unchanged.
#![no_main]

use kdcap_mocap::bvh::{parse_bvh, parse_bvh_bytes, to_bvh_string};

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    match parse_bvh_bytes(data) {
        Err(error) => assert!(!error.to_string().contains('\n')),
        Ok(clip) => {
            let again = parse_bvh(&to_bvh_string(&clip)).expect("written BVH parses again");
            assert_eq!(again.skeleton(), clip.skeleton());
            assert_eq!(again.values(), clip.values());
            assert_eq!(again.frame_time_s(), clip.frame_time_s());
            for frame in 0..clip.frame_count().min(4) {
                let pose = clip.pose(frame);
                assert!(pose.rotations.iter().all(|q| q.is_finite()));
                let _ = pose.forward_kinematics(clip.skeleton());
            }
        }
    }
});
