"""Loads a BVH file with the third-party library pybvh and prints what it read as JSON:
joint count (End Sites excluded), frame count, frame time, first and last root position."""
import json
import sys

import pybvh

bvh = pybvh.read_bvh_file(sys.argv[1], world_up="+y")
print(json.dumps({
    "joints": len([n for n in bvh.nodes if not n.is_end_site()]),
    "names": [n.name for n in bvh.nodes if not n.is_end_site()],
    "frames": bvh.frame_count,
    "frame_time": bvh.frame_time,
    "root_first": [float(v) for v in bvh.root_pos[0]],
    "root_last": [float(v) for v in bvh.root_pos[-1]],
}))
