"""Reads a BVH file with the third-party pybvh library and prints, as JSON on stdout, the joint
names (end sites excluded), the frame count and the world joint positions of every frame
(frames x joints x 3, file units) computed by pybvh's own forward kinematics.

Usage: python3 pybvh_fk.py FILE.bvh
"""

import json
import sys

import pybvh


def main() -> None:
    bvh = pybvh.read_bvh_file(sys.argv[1])
    names = [node.name for node in bvh.nodes if not node.is_end_site()]
    positions = bvh.joint_positions(centered="world")
    json.dump(
        {
            "joints": names,
            "frames": int(bvh.frame_count),
            "frame_time": float(bvh.frame_time),
            "positions": positions.reshape(-1).tolist(),
        },
        sys.stdout,
    )


if __name__ == "__main__":
    main()
