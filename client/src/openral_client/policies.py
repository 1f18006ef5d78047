"""Example policies for OpenRalEnv and `openral-eval`: observation dict -> 12-D PandaOmron action.

`ScriptedPick` is the scripted closed-loop pick of the demo (the C++ script in openral_hal,
sim_backend/include/openral_sim/scripted_pick.hpp) read from the env's observation only, its
command packed by the node's own packer into the robosuite layout. `openral-eval` runs it when
no --policy is given. `BatchedScriptedPick` is the same for a batch of envs: a batched policy
(`batched = True`) maps observations with a leading B to (B, 12) actions, and
`reset_env(index, seed)` starts env `index`'s episode (`openral-eval --batch-size B`).
"""

from __future__ import annotations

import numpy as np

from openral_client.env import LAYOUT, ROBOT_YAML


class ScriptedPick:
    """Drive to the table, grasp the kettle by its handle, lift, hold. A new script per episode
    (reset); the policy keeps holding the kettle once the script is done."""

    def __init__(self, robot_yaml=ROBOT_YAML) -> None:
        import openral_hal as hal

        self._hal = hal
        self._packer = hal.Packer(hal.RobotDescription.load(str(robot_yaml)), LAYOUT)
        self.reset()

    def reset(self, seed: int | None = None) -> None:
        self.script = self._hal.ScriptedPick()

    @property
    def phase(self) -> str:
        return self.script.phase.name

    def __call__(self, obs: dict) -> np.ndarray:
        cmd = self.script.next(snapshot(self._hal, obs))
        return self._packer.pack(cmd)


class BatchedScriptedPick:
    """ScriptedPick over a batch: one script per env of the batch, one call per step."""

    batched = True

    def __init__(self, robot_yaml=ROBOT_YAML) -> None:
        self._robot_yaml = robot_yaml
        self._picks: dict[int, ScriptedPick] = {}

    def reset_env(self, index: int, seed: int | None = None) -> None:
        self._picks.setdefault(index, ScriptedPick(self._robot_yaml)).reset(seed)

    def __call__(self, obs: dict) -> np.ndarray:
        n = len(next(iter(obs.values())))
        out = np.empty((n, 12))
        for i in range(n):
            pick = self._picks.get(i)
            if pick is None:
                pick = self._picks[i] = ScriptedPick(self._robot_yaml)
            out[i] = pick({k: v[i] for k, v in obs.items()})
        return out


def snapshot(hal, obs: dict):
    """The script's input (openral_hal.Snapshot) rebuilt from an OpenRalEnv observation, in C++
    (Snapshot.from_observation; tests/python/test_policies.py holds the Python reference)."""
    return hal.Snapshot.from_observation(obs)


def zero(obs: dict) -> np.ndarray:
    """Hold still: arm holds its pose, base stops, gripper open (robosuite's -1)."""
    a = np.zeros(12)
    a[10] = a[11] = -1.0
    return a
