"""Same actions, same motion as robosuite 1.5.2 PandaOmron (bench/robosuite_motion.py): per
segment of one open-loop 12-D sequence, the EE / gripper / base displacement has robosuite's
sign and is within 20 % of its magnitude, both arms starting from the same joints. Needs robosuite's venv (bench/setup_peers.sh).

Where the magnitude differs for a known reason, the test asserts that reason instead: robosuite's
base joints have frictionloss 250 against velocity actuators of kv 1000 (forward) and 1500
(yaw), a dead band of 0.25 m/s and 0.167 rad/s off every commanded velocity; the node's base
servo has none (docs/robosuite-motion.md).
"""

from __future__ import annotations

import pytest
import robosuite_motion as rm

pytestmark = pytest.mark.timeout(300)

# robosuite/models/assets/bases/omron_mobile_base.xml: joint frictionloss / actuator kv, and the
# actuator ctrlrange a [-1, 1] action is scaled to.
DEAD_BAND = {"base_forward": 250 / 1000, "base_yaw": 250 / 1500}
FULL_SCALE = {"base_forward": 1.0, "base_yaw": 1.5}


@pytest.fixture(scope="module")
def rows(build_dir):
    venv = rm.robosuite_venv()
    if not (venv / "bin" / "python").exists():
        pytest.skip(f"no robosuite venv at {venv} (make it with bench/setup_peers.sh, or set OPENRAL_ROBOSUITE_VENV)")
    return {r["segment"]: r for r in rm.compare(venv, build_dir)}


SEGMENTS = [s.name for s in rm.sequence() if s.checked]


@pytest.mark.parametrize("name", SEGMENTS)
def test_segment_has_robosuites_sign(rows, name):
    assert rows[name]["sign_ok"], rows[name]


@pytest.mark.parametrize("name", SEGMENTS)
def test_segment_has_robosuites_magnitude(rows, name):
    r = rows[name]
    if r["measure"] in DEAD_BAND:
        # robosuite's base runs at |v| - dead band: that model must explain the ratio.
        v = abs(r["value"]) * FULL_SCALE[r["measure"]]
        expected = (v - DEAD_BAND[r["measure"]]) / v
        assert abs(r["robosuite"] / r["openral"] / expected - 1) <= rm.TOLERANCE, (r, expected)
    else:
        assert r["magnitude_ok"], r
