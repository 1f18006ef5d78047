"""robosuite 1.5.2's half of the eye-in-hand look comparison (runs in .venv-robosuite,
bench/setup_peers.sh; tests/python/test_robosuite_look.py drives it).

PandaOmron in Lift, the arm at the given joints, the gripper open, the base at its origin;
renders robot0_eye_in_hand and its segmentation with robosuite's own renderer, and writes an .npz
with `rgb` (H, W, 3) and `gripper` (H, W) bool: the pixels whose geom belongs to the gripper,
both with row 0 at the top (ROS's convention).

  python robosuite_eye_peer.py --arm q1,...,q7 --size 128 --out FILE.npz
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402
import robosuite as suite  # noqa: E402
from robosuite.controllers import load_composite_controller_config  # noqa: E402

CAMERA = "robot0_eye_in_hand"


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--arm", required=True, help="7 arm joint positions [rad], comma separated")
    ap.add_argument("--size", type=int, default=128)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    arm = np.array([float(v) for v in a.arm.split(",")])
    config = load_composite_controller_config(robot="PandaOmron")
    env = suite.make("Lift", robots="PandaOmron", controller_configs=config, has_renderer=False,
                     has_offscreen_renderer=True, use_camera_obs=False, initialization_noise=None,
                     control_freq=20, hard_reset=False)
    env.robots[0].init_qpos = arm
    env.reset()
    sim = env.sim
    robot = env.robots[0]
    for j, q in zip(robot.robot_joints, arm):
        sim.data.qpos[sim.model.get_joint_qpos_addr(j)] = q
    for j in robot.gripper["right"].joints:  # open: finger_joint1 +0.04, finger_joint2 -0.04
        lo, hi = sim.model.jnt_range[sim.model.joint_name2id(j)]
        sim.data.qpos[sim.model.get_joint_qpos_addr(j)] = hi if hi > 0 else lo
    sim.forward()
    rgb = sim.render(width=a.size, height=a.size, camera_name=CAMERA)[::-1]
    seg = sim.render(width=a.size, height=a.size, camera_name=CAMERA, segmentation=True)[::-1]
    geom_ids = np.where(seg[..., 0] == 5, seg[..., 1], -1)  # (mjOBJ_GEOM, id) per pixel
    names = [sim.model.geom_id2name(i) or "" for i in range(sim.model.ngeom)]
    gripper = np.array([n.startswith("gripper0_") for n in names] + [False])
    mask = gripper[np.where((geom_ids >= 0) & (geom_ids < len(names)), geom_ids, len(names))]
    np.savez(a.out, rgb=np.ascontiguousarray(rgb), gripper=mask, robosuite=suite.__version__)
    print(f"robosuite {suite.__version__}: {a.out} ({mask.sum()} gripper pixels of {mask.size})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
