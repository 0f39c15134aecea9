"""Times mujoco.mj_step on dm_control's humanoid.xml (17 bodies incl. world, 21 hinge joints
plus a free root), unactuated: standing (the upright reset pose dropped to touch-down, the
0.15 s after its feet touch the floor, repeated) and lying (after 4 s, fallen and at rest), with contacts. Prints one
JSON object.

Usage: python mujoco_step.py [--steps N]
"""

import argparse
import json
import statistics
import time

import mujoco


def load_model():
    # dm_control's humanoid.xml includes common assets by relative path; its own loader
    # resolves them, so use the suite's model string and assets.
    from dm_control.suite import humanoid

    xml, assets = humanoid.get_model_and_assets()
    return mujoco.MjModel.from_xml_string(xml, assets)


def time_steps(model, data, steps, chunk=100):
    """Median per-step time in µs over chunks of `chunk` steps."""
    samples = []
    for _ in range(max(1, steps // chunk)):
        t0 = time.perf_counter()
        for _ in range(chunk):
            mujoco.mj_step(model, data)
        samples.append((time.perf_counter() - t0) / chunk * 1e6)
    return statistics.median(samples)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--steps", type=int, default=20000)
    args = parser.parse_args()
    model = load_model()
    data = mujoco.MjData(model)
    mujoco.mj_resetData(model, data)
    mujoco.mj_forward(model, data)
    # Standing: the upright reset pose, dropped until its feet touch the floor. Unactuated it
    # starts to fall at once, so each sample restores that touch-down state and times the
    # next 30 steps (0.15 s, feet on the floor).
    mujoco.mj_resetData(model, data)
    mujoco.mj_forward(model, data)
    for _ in range(2000):
        if data.ncon > 0:
            break
        mujoco.mj_step(model, data)
    qpos, qvel, t = data.qpos.copy(), data.qvel.copy(), data.time
    samples = []
    standing_contacts = 0
    for _ in range(max(1, args.steps // 30)):
        data.qpos[:], data.qvel[:], data.time = qpos, qvel, t
        mujoco.mj_forward(model, data)
        samples.append(time_steps(model, data, 30, chunk=30))
        standing_contacts = max(standing_contacts, int(data.ncon))
    standing_us = statistics.median(samples)
    # Lying: let it fall and come to rest (4 s simulated, no actuation).
    for _ in range(int(4.0 / model.opt.timestep)):
        mujoco.mj_step(model, data)
    lying_contacts = int(data.ncon)
    lying_us = time_steps(model, data, args.steps)
    joint_types = [int(t) for t in model.jnt_type]
    print(
        json.dumps(
            {
                "mujoco_version": mujoco.__version__,
                "model": "dm_control suite humanoid.xml",
                "nbody": int(model.nbody),
                "njnt": int(model.njnt),
                "hinge_joints": joint_types.count(int(mujoco.mjtJoint.mjJNT_HINGE)),
                "free_joints": joint_types.count(int(mujoco.mjtJoint.mjJNT_FREE)),
                "nv": int(model.nv),
                "ngeom": int(model.ngeom),
                "timestep_s": float(model.opt.timestep),
                "solver_iterations": int(model.opt.iterations),
                "solver": int(model.opt.solver),
                "standing_contacts": standing_contacts,
                "lying_contacts": lying_contacts,
                "mj_step_standing_us": standing_us,
                "mj_step_lying_us": lying_us,
            }
        )
    )


if __name__ == "__main__":
    main()
