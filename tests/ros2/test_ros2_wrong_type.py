"""A same-named ROS 2 type of another definition (tests/ros2/wrong_msgs) from rclpy is refused by
its type hash, counted WRONG_TYPE, reported in DropEvents, and moves nothing, on each distro.

The wrong policy (wrong_policy.py) is the only ROS 2 participant here and watches the node itself,
so what it sees is the refusal alone (graphs of several Kilted participants:
test_ros2_type_lookup.py)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
from conftest import DISTRO, REPO, _domains, hal_node

pytestmark = pytest.mark.timeout(120)

WRONG_TYPE = 15


def wrong_env() -> dict:
    """This distro's environment with the wrong openral_msgs in front of the right one."""
    wrong = REPO / "build-ros2" / DISTRO / "wrong_install"
    env = dict(os.environ)
    env["PYTHONPATH"] = f"{wrong}/lib/python3.11/site-packages:" + env["PYTHONPATH"]
    env["LD_LIBRARY_PATH"] = f"{wrong}/lib:" + env.get("LD_LIBRARY_PATH", "")
    env["AMENT_PREFIX_PATH"] = f"{wrong}:" + env["AMENT_PREFIX_PATH"]
    return env


def test_a_same_named_ros2_type_of_another_definition_is_refused_counted_and_moves_nothing():
    domain = next(_domains)
    with hal_node(domain, "--backend", "mujoco", "--rate", "50") as proc:
        policy = subprocess.run([sys.executable, str(REPO / "tests" / "ros2" / "wrong_policy.py"), str(domain)],
                                env=wrong_env(), capture_output=True, text=True, timeout=90)
        proc.terminate()
        log, _ = proc.communicate(timeout=10)
    assert proc.returncode == 0, f"{DISTRO}: node exited {proc.returncode}\n{log}"
    assert policy.returncode == 0, policy.stdout + policy.stderr
    r = json.loads(policy.stdout.strip().splitlines()[-1])
    assert r["dropped"][WRONG_TYPE] >= 5 and r["received"] == r["dropped"][WRONG_TYPE] == sum(r["dropped"]), r
    assert r["applied"] == 0 and r["last_applied_trace_id"] == 0, r
    assert r["drops"] == ["WRONG_TYPE"] * r["received"], r
    assert sum(abs(d) for d in r["moved"]) < 0.005, f"{DISTRO}: the arm moved {r['moved']}"
    assert sum("refusing writer" in ln for ln in log.splitlines()) == 1, log
