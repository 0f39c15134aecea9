"""Performs over VMC with python-osc: holds one pose and walks it forward, at a steady rate.

Used by the VMC source tests (crates/scene/tests/vmc_source.rs, crates/app/tests/run_cli.rs):
a third-party OSC implementation driving a scene's `Vmc(port: …)` source. Reads from stdin a
JSON object: host, port, seconds, rate_hz, speed_m_per_s, hips (the Hips bone's position) and
bones ([name, [x, y, z, w]] pairs), all already in Unity's coordinates. Each frame is one
bundle: /VMC/Ext/Root/Pos (moving along +Z at speed_m_per_s), every /VMC/Ext/Bone/Pos, then
/VMC/Ext/OK. Prints the number of frames sent.
"""

import json
import sys
import time

from pythonosc.osc_bundle_builder import IMMEDIATELY, OscBundleBuilder
from pythonosc.osc_message_builder import OscMessageBuilder
from pythonosc.udp_client import SimpleUDPClient


def message(address, args):
    builder = OscMessageBuilder(address=address)
    for arg in args:
        builder.add_arg(arg)
    return builder.build()


def main():
    spec = json.load(sys.stdin)
    client = SimpleUDPClient(spec["host"], spec["port"])
    period = 1.0 / spec["rate_hz"]
    start = time.monotonic()
    frames = 0
    while True:
        t = time.monotonic() - start
        if t > spec["seconds"]:
            break
        bundle = OscBundleBuilder(IMMEDIATELY)
        root = [0.0, 0.0, spec["speed_m_per_s"] * t]
        bundle.add_content(message("/VMC/Ext/Root/Pos", ["root", *root, 0.0, 0.0, 0.0, 1.0]))
        for name, q in spec["bones"]:
            position = spec["hips"] if name == "Hips" else [0.0, 0.0, 0.0]
            bundle.add_content(message("/VMC/Ext/Bone/Pos", [name, *position, *q]))
        bundle.add_content(message("/VMC/Ext/OK", [1]))
        client.send(bundle.build())
        frames += 1
        time.sleep(max(0.0, start + frames * period - time.monotonic()))
    print(frames)


if __name__ == "__main__":
    main()
