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
from openral_client.env import NodeError, OpenRalEnv
from openral_client.policies import ScriptedPick

pytestmark = pytest.mark.timeout(180)

PERIOD_NS = 50_000_000  # --rate 20


def _action(arm=(0, 0, 0, 0, 0, 0), base=(0, 0, 0), gripper=-1.0) -> np.ndarray:
    return np.array([*arm, 0.0, *base, gripper, -1.0], dtype=np.float32)


@pytest.fixture
def env(build_dir):
    # A node per test (under a second to start): no test depends on another's episode.
    with OpenRalEnv(build_dir=build_dir, cameras=()) as e:  # test_camera_images has them
        yield e


def test_lockstep_step_is_one_trace_and_the_tick_that_applied_it(env):
    obs, info = env.reset(seed=3)
    assert env.observation_space.contains(obs)
    tick0, x0, z0 = env.tick, obs["robot0_base_pos"][0], obs["robot0_eef_pos"][2]
    seen = []
    for k in range(1, 11):
        obs, reward, terminated, truncated, info = env.step(_action(arm=(0, 0, 0.5, 0, 0, 0), base=(0.3, 0, 0),
                                                                    gripper=1.0))
        assert env.tick == tick0 + k and env.sim_time_ns == env.tick * PERIOD_NS
        assert info["episode_step"] == k and info["episode_time_ns"] == k * PERIOD_NS
        assert info["dropped"] == {} and info["dropped_episode"] == {}
        assert (reward, terminated, truncated) == (0.0, False, False)
        seen.append(env.trace_id)
        assert env.observation_space.contains(obs)
    status = env.status
    assert status.trace_id == seen[-1] == status.last_applied_trace_id
    assert status.conserved() and status.pending == 0 and sum(status.dropped) == 0
    # The observation is the node's own joint_states of that tick, mapped.
    js = env.link.wait_tick(env.sim_time_ns, 1.0)
    assert js.stamp_ns == env.sim_time_ns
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
    assert list(env.status.last_cartesian_delta) == [1.0, -1.0, 0, 0, 0, 0]


def test_drop_counters_of_the_step_are_in_info(env):
    env.reset(seed=5)
    env.step(_action())
    # A trace of an old id (one the node has applied already) is refused STALE, its three
    # chunks: the next step's info carries them, the one after does not.
    env.link.send(_action(), 1)
    for _ in range(500):
        if sum(env.status.dropped):
            break
        time.sleep(0.01)
    _, _, _, _, info = env.step(_action())
    assert info["dropped"] == {"STALE": 3} == info["dropped_episode"]
    _, _, _, _, info = env.step(_action())
    assert info["dropped"] == {} and info["dropped_episode"] == {"STALE": 3}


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


def test_reset_is_the_nodes_seeded_episode_reset(env):
    actions = [_action(arm=(0.3, -0.2, 0.4, 0, 0, 0.1), base=(0.2, 0, 0.3), gripper=1.0)] * 15

    def episode(seed):
        obs, _ = env.reset(seed=seed)
        start, episode_id = env.sim_time_ns, env.episode_id
        trajectory = [obs] + [env.step(a)[0] for a in actions]
        return trajectory, start, episode_id

    a, start_a, id_a = episode(11)
    b, start_b, id_b = episode(12)
    c, start_c, id_c = episode(11)
    assert id_b == id_a + 1 and id_c == id_b + 1
    assert start_a < start_b < start_c  # sim time never runs backwards
    for x, y in zip(a, c):  # same seed, same actions: the same episode, bit for bit
        for k in x:
            np.testing.assert_array_equal(x[k], y[k], err_msg=k)
    assert not np.array_equal(a[0]["obj_pos"], b[0]["obj_pos"])  # another seed, another kettle pose
    assert not np.array_equal(a[0]["robot0_joint_pos"], b[0]["robot0_joint_pos"])


def test_reset_to_a_given_initial_state(env):
    arm = [0.05, -0.7, 0.02, -2.3, 0.0, 1.6, 0.8]
    state = {"base_pose": [0.02, -0.03, 0.05], "arm_joints": arm, "object_pose": [0.95, 0.02, 0.60, 0, 0, 0, 1]}
    obs, _ = env.reset(seed=0, options={"initial_state": state})
    np.testing.assert_allclose(obs["robot0_joint_pos"], arm, atol=1e-3)  # after the reset tick's hold step
    np.testing.assert_allclose(obs["robot0_base_pos"][:2], [0.02, -0.03], atol=1e-3)
    np.testing.assert_allclose(obs["obj_pos"][:2], [0.95, 0.02], atol=1e-3)
    bad = dict(state, arm_joints=[9.0] * 7)  # outside the joint limits
    with pytest.raises(NodeError, match="REFUSED_INVALID"):
        env.reset(seed=0, options={"initial_state": bad})


def test_camera_images_are_the_frames_of_the_tick(build_dir):
    with OpenRalEnv(build_dir=build_dir) as e:  # node.yaml's cameras
        assert e.cameras and e.cameras == sorted(e.status.camera_names)
        # The independent client (the pure-Python binding) reads the same frames.
        from openral_client.cameras import CameraReader
        from openral_client.client import HalClient

        witness = HalClient(e.domain)
        readers = {c: CameraReader(witness.participant, c) for c in e.cameras}
        for _ in range(1000):  # matched before the reset (until the first trace the node re-sends its frames)
            if all(r.poll() or r.frames.images for r in readers.values()):
                break
            time.sleep(0.01)
        obs, _ = e.reset(seed=2)
        first = {c: obs[f"{c}_image"] for c in e.cameras}
        for _ in range(10):
            obs, *_ , info = e.step(_action(arm=(0, 0, 0.5, 0, 0, 0), base=(0.3, 0, 0)))
            for c in e.cameras:
                img = obs[f"{c}_image"]
                assert e.observation_space[f"{c}_image"].contains(img)
                assert img.std() > 5  # a rendered scene, not a blank frame
                # the image the node stamped with this tick's joint_states stamp
                theirs = None
                for _ in range(300):
                    theirs = readers[c].image_at(e.sim_time_ns)
                    if theirs is not None:
                        break
                    time.sleep(0.01)
                np.testing.assert_array_equal(img, theirs)
            assert info["stale_images"] == 0 and info["frames_skipped"] == 0
        for c in e.cameras:  # the hand rose and the base drove: every view changed
            assert np.abs(obs[f"{c}_image"].astype(int) - first[c]).mean() > 2, c


def test_real_time_step_runs_at_the_tick_rate(build_dir):
    with OpenRalEnv(build_dir=build_dir, backend="twin", lockstep=False, task=None) as e:
        e.reset(seed=0)
        t0 = time.monotonic()
        ticks = []
        for _ in range(20):
            e.step(_action(base=(0.2, 0, 0)))
            ticks.append(e.tick)
        wall = time.monotonic() - t0
        # A real-time node resets only while its watchdog holds the robot: reset() waits for it.
        episode = e.episode_id
        obs, _ = e.reset(seed=1)
        assert e.episode_id == episode + 1 and obs["robot0_base_pos"][0] < 0.1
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
        # node.yaml's cameras: a frame per tick each, in the bag too
        cameras = [t for t in counts if t.startswith("/camera/")]
        assert cameras and all(counts[t] == e["steps"] + 1 for t in cameras), (e["steps"], counts)
        assert stamps == sorted(set(stamps))
