"""openral_client.base_response: robosuite's Omron base dead band on the 12-D action (pure logic)."""

from __future__ import annotations

import numpy as np
import pytest
from openral_client.base_response import ROBOSUITE_DEAD_BAND, apply_to_action, robosuite_base_twist
from openral_client.dispatcher import Dispatcher
from openral_client.env import LAYOUT, ROBOT_YAML


def test_inside_the_dead_band_the_base_stands():
    assert robosuite_base_twist([0.2, -0.25, 0.1]).tolist() == [0.0, 0.0, 0.0]


def test_outside_it_the_twist_loses_the_band_and_keeps_its_sign():
    np.testing.assert_allclose(robosuite_base_twist([0.3, -0.6, -1.2]), [0.05, -0.35, -1.2 + 250 / 1500])


def test_only_the_base_slots_change():
    base = next(s for s in Dispatcher.from_robot_yaml(ROBOT_YAML, LAYOUT).layout.slices if s.source == "body_twist")
    rng = np.random.default_rng(0)
    a = rng.uniform(-1, 1, 12)
    out = apply_to_action(a, base.start, base.scale)
    keep = [i for i in range(12) if not base.start <= i < base.start + 3]
    assert out[keep].tolist() == a[keep].tolist()
    # The layout packs yaw as wz / 1.5 rad/s: a = 0.4 is 0.6 rad/s, robosuite reaches 0.433.
    a = np.zeros(12)
    a[base.start:base.start + 3] = [0.3, 0.0, 0.4]
    out = apply_to_action(a, base.start, base.scale)
    assert out[base.start:base.start + 3] == pytest.approx([0.05, 0.0, (0.6 - ROBOSUITE_DEAD_BAND[2]) / 1.5])
    assert a[base.start] == 0.3  # a new array; the caller's action is untouched
