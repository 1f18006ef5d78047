"""openral_client.vector_infos.merged against Gymnasium's own VectorEnv._add_info, env by env:
the same keys in the same order, the same values, dtypes and `_key` masks, whatever the infos."""

from __future__ import annotations

import numpy as np
import pytest
from gymnasium.vector import VectorEnv
from openral_client.vector_infos import merged


class _Vector(VectorEnv):
    def __init__(self, num_envs: int) -> None:
        self.num_envs = num_envs


def _gymnasium(infos: list[dict]) -> dict:
    v, out = _Vector(len(infos)), {}
    for i, info in enumerate(infos):
        out = v._add_info(out, info, i)
    return out


def _assert_same(got: dict, want: dict, where: str = "") -> None:
    assert list(got) == list(want), where
    for k, w in want.items():
        g = got[k]
        if isinstance(w, dict):
            assert isinstance(g, dict), f"{where}{k}"
            _assert_same(g, w, f"{where}{k}.")
        else:
            assert g.dtype == w.dtype and g.shape == w.shape, f"{where}{k}: {g.dtype}{g.shape} != {w.dtype}{w.shape}"
            assert [repr(x) for x in g.tolist()] == [repr(x) for x in w.tolist()], f"{where}{k}"


def _step_info(step: int, dropped: dict) -> dict:
    return {"episode_step": step, "episode_time_ns": 50_000_000 * step, "dropped": dropped,
            "dropped_episode": dict(dropped), "publish_dropped": 0, "watchdog_tripped": False,
            "stale_images": 0, "success": step > 2, "task_progress": {"obj_pos[2]": 0.1 * step}}


CASES = {
    "step infos alike": [_step_info(1, {}), _step_info(2, {})],
    "a drop in one env": [_step_info(3, {"stale": 2}), _step_info(3, {})],
    "drops of other reasons": [_step_info(3, {"stale": 1}), _step_info(3, {"nan": 4})],
    "a reset beside a step": [{"seed": 7}, _step_info(1, {})],
    "numpy scalars and floats": [{"r": np.float32(0.5), "x": 1.5}, {"r": np.float32(2.0), "x": -1.0}],
    "an int beside a float": [{"x": 1}, {"x": 2.5}],
    "objects": [{"name": "a"}, {"name": "b"}],
    "arrays": [{"v": np.arange(3.0)}, {"v": np.ones(3)}],
    "final observations": [{"final_obs": {"a": 1}}, {"final_obs": {"a": 2}}],
    "three envs": [_step_info(1, {}), _step_info(1, {}), _step_info(4, {"stale": 1})],
    "empty": [{}, {}],
}


@pytest.mark.parametrize("name", list(CASES))
def test_merged_is_gymnasiums_add_info_env_by_env(name):
    infos = CASES[name]
    want = _gymnasium(infos)
    _assert_same(merged(infos, _Vector(len(infos))._add_info), want)


def test_alike_infos_take_the_one_pass_not_add_info():
    calls = []

    def add_info(*args):
        calls.append(args)
        return _Vector(2)._add_info(*args)

    got = merged([_step_info(1, {}), _step_info(2, {})], add_info)
    assert calls == [] and list(got["episode_step"]) == [1, 2] and got["_success"].all()
    merged([_step_info(1, {"stale": 1}), _step_info(2, {})], add_info)
    assert len(calls) == 2  # one drop in one env: Gymnasium's merge, env by env
