"""The node as a new user starts it: the shipped node.yaml and robot.yaml, nothing but --backend
and --rate on the command line. Every tick rate runs on both backends (cameras included, where
the backend renders them), each camera at the nearest whole tick interval to its asked rate, and
MuJoCo cuts a period that is off its timestep grid into shorter substeps."""

from __future__ import annotations

import math
import re
import subprocess
import time

import pytest
from conftest import child_env
from openral_client.process import fresh_domain, hal_node, node_executable

pytestmark = pytest.mark.timeout(300)

RATES = (10, 20, 25, 30, 40, 50, 60, 100, 125, 200, 250, 500, 1000)
DEFAULT_CAMERAS = ("robot0_eye_in_hand", "robot0_agentview_left")  # node.yaml's selection


def run_for_a_second(build_dir, backend: str, rate: int, *args: str) -> str:
    """The node with only --backend and --rate (and a fresh domain), for one second of ticks."""
    out = subprocess.run([str(node_executable(build_dir)), "--backend", backend, "--rate", str(rate),
                          "--duration", "1", "--domain", str(fresh_domain()), *args],
                         env=child_env(), capture_output=True, text=True, timeout=60)
    log = out.stdout + out.stderr
    assert out.returncode == 0, log
    return log


@pytest.mark.parametrize("rate", RATES)
def test_twin_runs_any_rate_with_the_shipped_defaults(build_dir, rate):
    log = run_for_a_second(build_dir, "twin", rate)
    assert "backend twin renders no cameras" in log
    assert "camera robot0" not in log  # nothing planned, nothing rendered
    assert f"{rate} Hz (period {round(1e9 / rate)} ns)" in log


def test_nothing_about_cameras_makes_a_twin_exit(build_dir):
    log = run_for_a_second(build_dir, "twin", 50, "--cameras", "robot0_eye_in_hand,not_a_camera")
    assert "backend twin renders no cameras" in log


@pytest.mark.parametrize("rate", RATES)
def test_mujoco_runs_any_rate_with_the_shipped_defaults_and_cameras(build_dir, rate):
    log = run_for_a_second(build_dir, "mujoco", rate)
    period_ns = round(1e9 / rate)
    m = re.search(r"MuJoCo: (\d+) substeps of ([0-9.e-]+) s per tick of (\d+) ns", log)
    assert m, log
    substeps, substep_s, logged_period = int(m[1]), float(m[2]), int(m[3])
    assert logged_period == period_ns
    assert substep_s <= 0.002 + 1e-15  # never longer than the model's timestep
    assert substeps * substep_s == pytest.approx(period_ns * 1e-9, rel=1e-8)  # the log has 9 digits
    if rate == 20:
        assert (substeps, substep_s) == (25, 0.002)  # robosuite's physics, unchanged
    if rate == 1000:
        assert (substeps, substep_s) == (1, 0.001)
    every = max(1, math.floor(rate / 20 + 0.5))  # rounded half away from zero: 50 Hz -> 3
    for camera in DEFAULT_CAMERAS:
        assert f"camera {camera}: 128x128 at {rate / every:.6g} Hz (every {every} ticks)" in log, log


@pytest.mark.parametrize(("rate", "every"), [(25, 1), (1000, 50)])
def test_cameras_render_every_nearest_whole_tick_interval(build_dir, rate, every):
    """20 Hz cameras on a 25 Hz tick: a frame every tick; on a 1000 Hz tick, every 50th. Status
    says the published rate, and the frames counted follow the tick count."""
    from openral_client.client import HalClient

    domain = fresh_domain()
    with hal_node(build_dir, domain, "--backend", "mujoco", "--rate", str(rate), cameras=None) as proc:
        client = HalClient(domain)
        try:
            client.wait_matched()
            client.wait_status(lambda s: s.tick >= 1)
            time.sleep(2.0)
            client.poll()
            status = client.latest_status()
        finally:
            client.close()
    assert list(status.camera_names) == list(DEFAULT_CAMERAS)
    assert list(status.camera_rate_hz) == [rate / every] * len(DEFAULT_CAMERAS)
    due = status.tick // every + 1  # ticks 0, every, 2 every, ... up to this one
    for seen in (r + s for r, s in zip(status.frames_rendered, status.frames_skipped)):
        # The status is written before the frames of its own tick, and frames in the renderer are
        # not counted yet: the newest few due frames may be uncounted.
        assert due - 3 <= seen <= due + 1, (seen, due, status.tick)
    log = proc.stdout.read() if proc.stdout is not None else ""
    if rate == 25:
        assert "robot description asks 20 Hz" in log, log
