"""robosuite 1.5.2 half of bench/robosuite_motion.py (runs in .venv-robosuite, bench/setup_peers.sh).

Reads {"actions": [[12 floats], ...], "arm_qpos": [7 floats] or null} on stdin, applies them open loop to PandaOmron (default
composite controller: HYBRID_MOBILE_BASE, arm OSC_POSE, control_freq 20, no initialization
noise) and prints one JSON line: the observation before the first action and after every action
(robot0_eef_pos, robot0_eef_quat, robot0_base_pos, robot0_base_quat, robot0_gripper_qpos).
"""

from __future__ import annotations

import json
import sys

import numpy as np
import robosuite as suite
from robosuite.controllers import load_composite_controller_config
from robosuite.environments.manipulation.lift import Lift

KEYS = ("robot0_eef_pos", "robot0_eef_quat", "robot0_base_pos", "robot0_base_quat", "robot0_gripper_qpos")


class OpenFloorLift(Lift):
    """Lift with its table 3 m ahead: Lift's table stands 0.4 m in front of the base, and driving
    forward is to measure the base, not a collision."""

    def _load_model(self):
        self.table_offset = np.array((3.0, 0.0, 0.8))
        super()._load_model()


def main() -> int:
    request = json.load(sys.stdin)
    actions = request["actions"]
    config = load_composite_controller_config(robot="PandaOmron")
    env = OpenFloorLift(robots="PandaOmron", controller_configs=config, has_renderer=False,
                        has_offscreen_renderer=False, use_camera_obs=False, control_freq=20, ignore_done=True,
                        horizon=100000, initialization_noise=None, hard_reset=False)
    if request.get("arm_qpos") is not None:
        # Start from the given arm joints instead of PandaOmron's home (no noise, and no hard reset
        # that would rebuild the robot: used as is).
        env.robots[0].init_qpos = np.asarray(request["arm_qpos"], dtype=float)
    obs = env.reset()
    out = [{k: np.asarray(obs[k]).tolist() for k in KEYS}]
    for a in actions:
        obs, _, _, _ = env.step(np.asarray(a, dtype=float))
        out.append({k: np.asarray(obs[k]).tolist() for k in KEYS})
    print(json.dumps({"robosuite": suite.__version__, "observations": out}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
