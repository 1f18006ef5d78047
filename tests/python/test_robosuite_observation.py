"""openral_hal's observation (TickState.observation, robosuite_observation) is the Python
reference openral_client.observation.state_observation, bit for bit, with and without the object."""

from __future__ import annotations

import numpy as np
import openral_hal as hal
import pytest
from openral_client.observation import OBJECT_KEYS, VECTOR_KEYS, state_observation


def random_state(rng: np.random.Generator):
    position = rng.uniform(-3.0, 3.0, 11)
    position[10] = rng.uniform(0.0, 0.08)
    velocity = rng.normal(0.0, 1.0, 11)
    ee = np.concatenate([rng.uniform(-1, 1, 3), rng.normal(0, 1, 4)])  # not unit: both normalise
    obj = np.concatenate([rng.uniform(-1, 1, 3), rng.normal(0, 1, 4)])
    return position, velocity, ee, obj


@pytest.mark.parametrize("with_object", [True, False])
def test_the_cpp_observation_is_the_python_reference_bit_for_bit(with_object):
    rng = np.random.default_rng(7)
    for _ in range(200):
        position, velocity, ee, obj = random_state(rng)
        ref = state_observation(position, velocity, ee, obj if with_object else None)
        got = hal.robosuite_observation(position, velocity, ee, obj if with_object else None)
        assert set(got) == set(VECTOR_KEYS) | (set(OBJECT_KEYS) if with_object else set())
        for key, value in ref.items():
            assert got[key].dtype == np.float64 and got[key].shape == ((VECTOR_KEYS | OBJECT_KEYS)[key],)
            np.testing.assert_array_equal(got[key], value, err_msg=key)


def test_a_degenerate_quaternion_is_the_identity_as_in_python():
    position, velocity = np.zeros(11), np.zeros(11)
    ee = np.array([0.5, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0])
    obj = np.array([0.6, 0.1, 1.0, 0.0, 0.0, 0.0, 0.0])
    got = hal.robosuite_observation(position, velocity, ee, obj)
    ref = state_observation(position, velocity, ee, obj)
    np.testing.assert_array_equal(got["obj_to_robot0_eef_quat"], ref["obj_to_robot0_eef_quat"])
    np.testing.assert_array_equal(got["obj_to_robot0_eef_quat"], [0.0, 0.0, 0.0, 1.0])


def test_wrong_widths_are_refused():
    with pytest.raises(TypeError):
        hal.robosuite_observation(np.zeros(10), np.zeros(11), np.zeros(7))
