"""OpenRalEnv against a real node (Cyclone DDS on loopback, MuJoCo): one trace per step and the
tick that applied it, robosuite's action meanings, the drop counters in info, the task check,
Gymnasium's env checker, real-time pacing, and `openral-eval` end to end."""

from __future__ import annotations

import json
import subprocess
import sys
import time

import numpy as np
import pytest
from openral_client.client import conserved
from openral_client.digest import stamp_ns
from openral_client.env import NodeError, OpenRalEnv
from openral_client.policies import ScriptedPick

pytestmark = pytest.mark.timeout(180)

PERIOD_NS = 50_000_000  # --rate 20


def _action(arm=(0, 0, 0, 0, 0, 0), base=(0, 0, 0), gripper=-1.0) -> np.ndarray:
    return np.array([*arm, 0.0, *base, gripper, -1.0], dtype=np.float32)


@pytest.fixture
def env(build_dir):
    # A node per test (under a second to start): no test depends on another's episode.
    with OpenRalEnv(build_dir=build_dir) as e:
        yield e


def test_lockstep_step_is_one_trace_and_the_tick_that_applied_it(env):
    obs, info = env.reset(seed=3)
    assert env.observation_space.contains(obs)
    tick0, x0, z0 = info["tick"], obs["robot0_base_pos"][0], obs["robot0_eef_pos"][2]
    seen = []
    for k in range(1, 11):
        obs, reward, terminated, truncated, info = env.step(_action(arm=(0, 0, 0.5, 0, 0, 0), base=(0.3, 0, 0),
                                                                    gripper=1.0))
        assert info["tick"] == tick0 + k and info["sim_time_ns"] == info["tick"] * PERIOD_NS
        assert info["dropped"] == {} and sum(info["dropped_total"].values()) == 0
        assert (reward, terminated, truncated) == (0.0, False, False)
        seen.append(info["trace_id"])
        assert env.observation_space.contains(obs)
    status = env._link.status
    assert status.trace_id == seen[-1] == status.last_applied_trace_id
    assert conserved(status) and status.pending == 0 and sum(status.dropped) == 0
    # The observation is the node's own joint_states of that tick, mapped.
    js = env._link.js[info["sim_time_ns"]]
    assert stamp_ns(js) == info["sim_time_ns"]
    np.testing.assert_array_equal(obs["robot0_joint_pos"], js.position[3:10])
    assert obs["robot0_gripper_qpos"][0] == js.position[10] / 2 == -obs["robot0_gripper_qpos"][1]
    # robosuite's meanings: base slot 7 forward, arm slot 2 up, gripper +1 closes.
    assert obs["robot0_base_pos"][0] > x0 + 0.05
    assert obs["robot0_eef_pos"][2] > z0 + 0.05
    assert obs["robot0_gripper_qpos"][0] < 0.035


def test_out_of_range_actions_are_clipped_and_constant_slots_ignored(env):
    env.reset(seed=4)
    a = np.array([3, -3, 0, 0, 0, 0, 0.7, 5, 0, 0, 2, 0.9], dtype=np.float32)  # torso 0.7, mode +0.9
    _, _, _, _, info = env.step(a)
    assert info["dropped"] == {}
    assert list(env._link.status.last_cartesian_delta) == [1.0, -1.0, 0, 0, 0, 0]


def test_drop_counters_of_the_step_are_in_info(env):
    env.reset(seed=5)
    env.step(_action())
    # A chunk of an old trace (an id the node has applied already) is refused STALE: the next
    # step's info carries it, the one after does not.
    env.client.send_trace(1, gripper=[0.04])
    env._link.wait_status(lambda s: sum(s.dropped) > 0, 5, lambda: None)
    _, _, _, _, info = env.step(_action())
    assert info["dropped"] == {"STALE": 1} and info["dropped_total"]["STALE"] >= 1
    _, _, _, _, info = env.step(_action())
    assert info["dropped"] == {}


def test_scripted_pick_terminates_with_success(env):
    policy = ScriptedPick()
    obs, _ = env.reset(seed=6)
    z0 = obs["obj_pos"][2]
    for steps in range(1, 400):  # noqa: B007 (reported below)
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        if terminated or truncated:
            break
    assert terminated and not truncated and info["success"] and reward == 1.0, (steps, policy.phase, info)
    assert obs["obj_pos"][2] - z0 >= 0.10
    assert info["task_progress"]["obj_pos[2]"] >= 0.10


def test_gymnasium_env_checker(env):
    from gymnasium.utils.env_checker import check_env

    if not env.reset_supported:
        pytest.skip("this build's node has no episode reset (openral/hal/reset): check_env resets many times")
    check_env(env, skip_render_check=True)


def test_reset_without_a_node_reset_is_one_episode(build_dir):
    with OpenRalEnv(build_dir=build_dir, backend="twin", task=None) as e:
        if e.reset_supported:
            pytest.skip("the node resets: covered by the reset tests")
        e.reset(seed=0)
        e.step(_action())
        with pytest.raises(NodeError, match="no episode reset"):
            e.reset(seed=1)


def test_real_time_step_runs_at_the_tick_rate(build_dir):
    with OpenRalEnv(build_dir=build_dir, backend="twin", lockstep=False, task=None) as e:
        e.reset(seed=0)
        t0 = time.monotonic()
        ticks = [e.step(_action(base=(0.2, 0, 0)))[4]["tick"] for _ in range(20)]
        wall = time.monotonic() - t0
    assert wall >= 19 * PERIOD_NS / 1e9  # no faster than the node ticks
    assert all(b > a for a, b in zip(ticks, ticks[1:]))  # each step is a later tick
    assert ticks[-1] - ticks[0] <= 19 + 10  # and about one tick per step, on a loaded host too


def test_openral_eval_two_robots_records_and_summarizes(build_dir, tmp_path):
    out = tmp_path / "eval"
    r = subprocess.run([sys.executable, "-m", "openral_client.eval", "--episodes", "2", "--seed", "10",
                        "--robots", "2", "--record", str(out), "--build", str(build_dir), "--no-progress"],
                       capture_output=True, text=True, timeout=150)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "success 2/2 = 100.0 % (95 % Wilson interval 34.2-100.0 %)" in r.stdout
    s = json.loads((out / "summary.json").read_text())
    assert s["robots"] == 2 and s["successes"] == 2 and s["wilson_95"][1] == 1.0
    assert sorted(e["robot"] for e in s["episodes"]) == ["/robot1", "/robot2"]
    assert [e["seed"] for e in s["episodes"]] == [10, 11]
    from rosbags.highlevel import AnyReader

    for e in s["episodes"]:
        assert e["success"] and e["dropped"] == {}
        with AnyReader([out / f"episode-{e['episode']:04d}"]) as bag:
            counts = {c.topic: c.msgcount for c in bag.connections}
            stamps = [t for c, t, _ in bag.messages() if c.topic == "/joint_states"]
        assert list((out / f"episode-{e['episode']:04d}").glob("*.mcap"))
        # The episode's ticks, each once: the reset tick and one per step.
        assert counts["/joint_states"] == counts["/openral/hal/status"] == e["steps"] + 1
        assert counts["/openral/safe_action/cartesian_delta"] == e["steps"]
        assert stamps == sorted(set(stamps))
