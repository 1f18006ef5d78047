"""openral_client.policies: Snapshot.from_observation (C++) is the Python reference's snapshot
bit for bit, so the scripted pick acts the same on it; a missing or short key is refused."""

from __future__ import annotations

import math

import numpy as np
import openral_hal as hal
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from openral_client.policies import snapshot

finite = st.floats(-4.0, 4.0, allow_nan=False)


def _reference(obs: dict) -> dict:
    x, y = obs["robot0_base_pos"][:2]
    qz, qw = obs["robot0_base_quat"][2:]
    yaw = 2.0 * math.atan2(qz, qw)
    opening = float(obs["robot0_gripper_qpos"][0] - obs["robot0_gripper_qpos"][1])
    out = {"base_pose": [float(x), float(y), yaw], "position": [float(x), float(y), yaw, *map(float, obs["robot0_joint_pos"]),
                                                                   opening],
           "gripper_opening": opening, "ee_position": list(map(float, obs["robot0_eef_pos"])),
           "ee_orientation": list(map(float, obs["robot0_eef_quat"])), "has_object": "obj_pos" in obs}
    if "obj_pos" in obs:
        out["object_position"] = list(map(float, obs["obj_pos"]))
        out["object_orientation"] = list(map(float, obs["obj_quat"]))
    return out


def _obs(v: list[float], with_object: bool) -> dict:
    a = np.array(v)
    obs = {"robot0_base_pos": a[0:3], "robot0_base_quat": a[3:7], "robot0_gripper_qpos": a[7:9],
           "robot0_joint_pos": a[9:16], "robot0_eef_pos": a[16:19], "robot0_eef_quat": a[19:23]}
    if with_object:
        obs.update(obj_pos=a[23:26], obj_quat=a[26:30])
    return obs


@settings(max_examples=200, deadline=None)
@given(v=st.lists(finite, min_size=30, max_size=30), with_object=st.booleans())
def test_from_observation_is_the_python_reference_bit_for_bit(v, with_object):
    obs = _obs(v, with_object)
    got, want = snapshot(hal, obs), _reference(obs)
    for key, value in want.items():
        have = getattr(got, key)
        if isinstance(value, list):
            assert np.asarray(have).tobytes() == np.asarray(value).tobytes(), key
        else:
            assert have == value, key


def test_a_missing_or_short_key_is_refused_by_name():
    obs = _obs([0.1] * 30, True)
    with pytest.raises(ValueError, match="robot0_eef_quat"):
        hal.Snapshot.from_observation({k: v for k, v in obs.items() if k != "robot0_eef_quat"})
    with pytest.raises(ValueError, match="robot0_joint_pos.*at least 7"):
        hal.Snapshot.from_observation(obs | {"robot0_joint_pos": np.zeros(6)})
