"""openral-eval --batch-size against real lockstep nodes: one process drives B nodes; a batched
policy is one instance called on the stacked observations, a per-observation one gets an
instance per env; episode i uses seed S + i and gives the same result whatever the batch size."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from eval_runs import OUTCOME, outcomes, run_eval
from openral_client.eval import is_batched, load_policy
from openral_client.policies import BatchedScriptedPick, ScriptedPick

pytestmark = pytest.mark.timeout(240)


def _eval(build_dir, tmp_path, name: str, *args: str) -> dict:
    return run_eval(build_dir, tmp_path, name, *args)


def _outcomes(s: dict) -> list:
    return outcomes(s, (*OUTCOME[:4], "dropped", *OUTCOME[4:]))


def test_batched_and_unbatched_runs_give_every_episode_the_same_result(build_dir, tmp_path):
    one = _eval(build_dir, tmp_path, "one")
    two = _eval(build_dir, tmp_path, "two", "--batch-size", "2")
    batched = _eval(build_dir, tmp_path, "batched", "--batch-size", "2",
                    "--policy", "openral_client.policies:BatchedScriptedPick")
    assert one["batch_size"] == 1 and two["batch_size"] == batched["batch_size"] == 2
    assert [e["seed"] for e in one["episodes"]] == [40, 41, 42]
    assert _outcomes(one) == _outcomes(two) == _outcomes(batched)
    assert all(e["success"] for e in one["episodes"])
    assert {e["robot"] for e in batched["episodes"]} == {"/robot1", "/robot2"}  # both envs ran episodes


def test_a_policy_says_it_is_batched():
    assert is_batched(BatchedScriptedPick()) and not is_batched(ScriptedPick())
    assert not is_batched(load_policy("openral_client.policies:zero"))
    p = BatchedScriptedPick()
    obs = {"robot0_base_pos": np.zeros((2, 3)), "robot0_base_quat": np.tile([0, 0, 0, 1.0], (2, 1)),
           "robot0_gripper_qpos": np.tile([0.04, -0.04], (2, 1)), "robot0_joint_pos": np.zeros((2, 7)),
           "robot0_eef_pos": np.tile([0.4, 0, 0.9], (2, 1)), "robot0_eef_quat": np.tile([1.0, 0, 0, 0], (2, 1))}
    actions = p(obs)
    assert actions.shape == (2, 12)
    single = ScriptedPick()(obs | {k: v[0] for k, v in obs.items()})
    np.testing.assert_array_equal(actions[0], single)  # each env's script, as a lone policy's


def test_robots_and_batch_size_are_two_ways_not_one(build_dir):
    r = subprocess.run([sys.executable, "-m", "openral_client.eval", "--episodes", "2", "--robots", "2",
                        "--batch-size", "2", "--build", str(build_dir)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "choose one" in r.stderr
