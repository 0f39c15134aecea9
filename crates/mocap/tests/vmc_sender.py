"""Sends VMC frames to HOST PORT with python-osc, and prints what it sent as JSON.

Used by vmc_interop.rs: a third-party OSC implementation driving kdcap's VMC receiver.
Frames cycle through three shapes: a bundle closed by /VMC/Ext/OK, loose messages closed by
/VMC/Ext/OK, and a nested bundle with no OK (complete when the outer bundle ends).
Usage: python3 vmc_sender.py HOST PORT FRAMES SEED
"""

import json
import math
import random
import sys
import time

from pythonosc.osc_bundle_builder import IMMEDIATELY, OscBundleBuilder
from pythonosc.osc_message_builder import OscMessageBuilder
from pythonosc.udp_client import SimpleUDPClient

BONES = [
    "Hips", "Spine", "Chest", "Neck", "Head",
    "LeftShoulder", "LeftUpperArm", "LeftLowerArm", "LeftHand",
    "RightUpperLeg", "RightLowerLeg", "RightFoot", "RightToes",
]


def random_quaternion(rng):
    """A uniformly random unit quaternion (Shoemake's method), as [x, y, z, w]."""
    u1, u2, u3 = rng.random(), rng.random(), rng.random()
    a, b = math.sqrt(1.0 - u1), math.sqrt(u1)
    return [
        a * math.sin(2 * math.pi * u2),
        a * math.cos(2 * math.pi * u2),
        b * math.sin(2 * math.pi * u3),
        b * math.cos(2 * math.pi * u3),
    ]


def message(address, args):
    builder = OscMessageBuilder(address=address)
    for arg in args:
        builder.add_arg(arg)
    return builder.build()


def main():
    host, port, frames, seed = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
    rng = random.Random(seed)
    client = SimpleUDPClient(host, port)
    sent = []
    for k in range(frames):
        root = [0.01 * k, 0.0, -0.02 * k]
        hips = [0.0, 0.9, 0.05]
        bones = {name: random_quaternion(rng) for name in BONES}
        messages = [message("/VMC/Ext/Root/Pos", ["root", *root, 0.0, 0.0, 0.0, 1.0])]
        for name, q in bones.items():
            position = hips if name == "Hips" else [0.0, 0.1, 0.0]
            messages.append(message("/VMC/Ext/Bone/Pos", [name, *position, *q]))
        # Not VMC data: the receiver must skip it.
        messages.append(message("/VMC/Ext/Blend/Val", ["Joy", 0.5]))
        ok = message("/VMC/Ext/OK", [1])
        shape = k % 3
        if shape == 0:
            bundle = OscBundleBuilder(IMMEDIATELY)
            for m in messages:
                bundle.add_content(m)
            bundle.add_content(ok)
            client.send(bundle.build())
        elif shape == 1:
            for m in messages:
                client.send(m)
            client.send(ok)
        else:
            inner = OscBundleBuilder(IMMEDIATELY)
            for m in messages[1:]:
                inner.add_content(m)
            outer = OscBundleBuilder(IMMEDIATELY)
            outer.add_content(messages[0])
            outer.add_content(inner.build())
            client.send(outer.build())
        sent.append({"root": root, "hips": hips, "bones": bones})
        time.sleep(0.002)
    json.dump({"frames": sent}, sys.stdout)


if __name__ == "__main__":
    main()
