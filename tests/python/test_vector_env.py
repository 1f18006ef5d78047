"""OpenRalVectorEnv against real lockstep nodes, and the Gymnasium ids: gymnasium.make and
make_vec build the env and the vector env with the task, cameras and base response as keyword
arguments; K envs stepped together give each env what a lone OpenRalEnv with the same seed and
actions gives, bit for bit, across Gymnasium 1.x's next-step autoreset."""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode
from openral_client.env import OpenRalEnv
from openral_client.registration import PICK_KETTLE
from openral_client.tasks import Task
from openral_client.vector_env import OpenRalVectorEnv

pytestmark = pytest.mark.timeout(180)

K = 2
STEPS = 9
SHORT = dataclasses.replace(Task.load("pick_kettle"), max_episode_steps=4)  # truncates every 4 steps


def _actions(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    a = rng.uniform(-0.6, 0.6, size=(STEPS, 12))
    a[:, 6], a[:, 11] = 0.0, -1.0
    return a


def test_the_ids_build_the_env_and_the_vector_env(build_dir):
    import openral_client  # noqa: F401  (registers the ids)

    assert PICK_KETTLE in gym.registry
    with gym.make(PICK_KETTLE, build_dir=build_dir, cameras=(), base_response="robosuite") as env:
        inner = env.unwrapped
        assert isinstance(inner, OpenRalEnv) and inner.cameras == [] and inner._base_slots is not None
        assert inner.task.name == "pick_kettle"
        obs, _ = env.reset(seed=0)
        assert env.observation_space.contains(obs)
    envs = gym.make_vec(PICK_KETTLE, num_envs=K, build_dir=build_dir, cameras=(), task=None)
    try:
        assert isinstance(envs, OpenRalVectorEnv) and envs.num_envs == K
        assert envs.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
        assert all(e.task is None for e in envs.envs)
        assert len({e.domain for e in envs.envs}) == K  # a node each
        obs, infos = envs.reset(seed=3)
        assert list(infos["seed"]) == [3, 4]
        assert envs.observation_space.contains(obs) and obs["robot0_eef_pos"].shape == (K, 3)
        obs, rewards, terminations, truncations, infos = envs.step(envs.action_space.sample())
        assert obs["obj_pos"].shape == (K, 3) and rewards.shape == terminations.shape == truncations.shape == (K,)
        assert list(infos["episode_step"]) == [1] * K
    finally:
        envs.close()


def test_same_seeds_give_each_env_a_lone_envs_results_across_autoreset(build_dir):
    seeds = [21, 22]
    actions = [_actions(s) for s in seeds]

    def lone(i: int) -> list:
        out = []
        with OpenRalEnv(build_dir=build_dir, cameras=(), task=SHORT) as env:
            obs, _ = env.reset(seed=seeds[i])
            out.append((obs, 0.0, False, False))
            done = False
            for k in range(STEPS):
                if done:  # next-step autoreset, as the vector env does it
                    obs, _ = env.reset()
                    out.append((obs, 0.0, False, False))
                    done = False
                    continue
                obs, r, term, trunc, _ = env.step(actions[i][k])
                out.append((obs, r, term, trunc))
                done = term or trunc
        return out

    expected = [lone(i) for i in range(K)]
    envs = OpenRalVectorEnv(num_envs=K, build_dir=build_dir, cameras=(), task=SHORT)
    try:
        obs, _ = envs.reset(seed=seeds)
        got = [[({k: v[i] for k, v in obs.items()}, 0.0, False, False)] for i in range(K)]
        for k in range(STEPS):
            obs, rewards, terminations, truncations, _ = envs.step(np.stack([actions[i][k] for i in range(K)]))
            for i in range(K):
                got[i].append(({key: v[i] for key, v in obs.items()}, rewards[i], terminations[i], truncations[i]))
    finally:
        envs.close()
    for i in range(K):
        # reset, 4 steps (the 4th truncates), the autoreset, 4 steps again
        assert [n for n, (_, _, _, tr) in enumerate(expected[i]) if tr] == [4, 9]
        for n, ((o1, r1, te1, tr1), (o2, r2, te2, tr2)) in enumerate(zip(expected[i], got[i])):
            assert (r1, bool(te1), bool(tr1)) == (r2, bool(te2), bool(tr2)), (i, n)
            for key in o1:
                np.testing.assert_array_equal(o1[key], o2[key], err_msg=f"env {i} step {n} {key}")
    # The autoreset drew another initial state than the seeded one.
    assert not np.array_equal(expected[0][0][0]["obj_pos"], expected[0][5][0]["obj_pos"])


def test_reset_mask_resets_only_those_envs(build_dir):
    envs = OpenRalVectorEnv(num_envs=K, build_dir=build_dir, cameras=(), task=None)
    try:
        envs.reset(seed=0)
        a = np.zeros((K, 12))
        a[:, 7], a[:, 11] = 0.5, -1.0  # drive forward
        for _ in range(5):
            obs, *_ = envs.step(a)
        moved = obs["robot0_base_pos"][:, 0].copy()
        obs, infos = envs.reset(seed=[7, None], options={"reset_mask": np.array([True, False])})
        assert obs["robot0_base_pos"][1, 0] == moved[1]  # env 1 kept its state
        assert obs["robot0_base_pos"][0, 0] != moved[0] and list(infos["_seed"]) == [True, False]
    finally:
        envs.close()


def test_batched_images_are_each_envs_own_frames_in_its_convention(build_dir):
    seeds, steps = [5, 6], 2
    actions = [_actions(s)[:steps] for s in seeds]

    def lone(i: int) -> list:
        with OpenRalEnv(build_dir=build_dir, task=None, image_convention="opengl", timeout=30.0) as env:
            out = [env.reset(seed=seeds[i])[0]]
            out += [env.step(a)[0] for a in actions[i]]
            return out

    expected = [lone(i) for i in range(K)]
    envs = OpenRalVectorEnv(num_envs=K, build_dir=build_dir, task=None, image_convention="opengl", timeout=30.0)
    try:
        cameras = envs.envs[0].cameras
        got = [envs.reset(seed=seeds)[0]]
        got += [envs.step(np.stack([actions[i][n] for i in range(K)]))[0] for n in range(steps)]
    finally:
        envs.close()
    assert cameras and set(expected[0][0]) == set(got[0])
    for n in range(steps + 1):
        for key in got[n]:
            if key.endswith("_image"):
                assert got[n][key].shape == (K, *expected[0][n][key].shape) and got[n][key].dtype == np.uint8
            for i in range(K):
                np.testing.assert_array_equal(got[n][key][i], expected[i][n][key], err_msg=f"env {i} step {n} {key}")
    # opengl: row 0 at the bottom, the lone env's own flip of the node's frame
    assert not np.array_equal(got[1][f"{cameras[0]}_image"][0], got[1][f"{cameras[0]}_image"][0][::-1])
