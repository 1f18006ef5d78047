"""Same actions, same motion as robosuite 1.5.2 PandaOmron (bench/robosuite_motion.py): per
segment of one open-loop 12-D sequence, the EE / gripper / base displacement of
OpenRalEnv(base_response="robosuite") has robosuite's sign and is within 20 % of its magnitude,
both arms starting from the same joints. Needs robosuite's venv (bench/setup_peers.sh).

With the node's own base (base_response="direct") the base rows differ for a known reason, and
the test asserts that reason: robosuite's base joints have frictionloss 250 against velocity
actuators of kv 1000 (forward) and 1500 (yaw), a dead band of 0.25 m/s and 0.167 rad/s off every
commanded velocity; the node's base servo has none (docs/robosuite-motion.md).
"""

from __future__ import annotations

import pytest
import robosuite_motion as rm
from openral_client.base_response import ROBOSUITE_DEAD_BAND

pytestmark = pytest.mark.timeout(300)

DEAD_BAND = {"base_forward": ROBOSUITE_DEAD_BAND[0], "base_yaw": ROBOSUITE_DEAD_BAND[2]}
FULL_SCALE = {"base_forward": 1.0, "base_yaw": 1.5}  # omron_mobile_base.xml's actuator ctrlrange


@pytest.fixture(scope="module")
def rows(build_dir):
    venv = rm.robosuite_venv()
    if not (venv / "bin" / "python").exists():
        pytest.skip(f"no robosuite venv at {venv} (make it with bench/setup_peers.sh, or set OPENRAL_ROBOSUITE_VENV)")
    return {r["segment"]: r for r in rm.compare(venv, build_dir)}


SEGMENTS = [s.name for s in rm.sequence() if s.checked]
BASE_SEGMENTS = [s.name for s in rm.sequence() if s.checked and s.measure in DEAD_BAND]


@pytest.mark.parametrize("name", SEGMENTS)
def test_segment_has_robosuites_sign(rows, name):
    assert rows[name]["sign_ok"], rows[name]


@pytest.mark.parametrize("name", SEGMENTS)
def test_segment_has_robosuites_magnitude(rows, name):
    assert rows[name]["magnitude_ok"], rows[name]


@pytest.mark.parametrize("name", BASE_SEGMENTS)
def test_the_direct_base_differs_by_robosuites_dead_band(rows, name):
    r = rows[name]
    v = abs(r["value"]) * FULL_SCALE[r["measure"]]
    expected = (v - DEAD_BAND[r["measure"]]) / v
    assert abs(r["robosuite"] / r["openral_direct"] / expected - 1) <= rm.TOLERANCE, (r, expected)
