"""The main job as a test: the closed-loop pick demo over DDS, headless, against the real node."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import REPO, child_env
from openral_client.process import fresh_domain

pytestmark = pytest.mark.timeout(300)


def run_demo(build_dir: Path, out: Path, *args: str) -> tuple[int, str, dict]:
    backend = "twin" if "twin" in args else "mujoco"
    cmd = [sys.executable, str(REPO / "demo" / "pick_demo.py"), "--build", str(build_dir), "--out", str(out),
           "--domain", str(fresh_domain()), "--no-frames", *args]
    r = subprocess.run(cmd, env=child_env(), capture_output=True, text=True, timeout=240)
    summary_file = out / f"summary-{backend}.json"
    summary = json.loads(summary_file.read_text()) if summary_file.exists() else {}
    return r.returncode, r.stdout + r.stderr, summary


def test_pick_demo_lifts_the_kettle_with_one_step_per_tick_and_no_drops(build_dir, tmp_path):
    bag = tmp_path / "pick.bag"
    code, out, s = run_demo(build_dir, tmp_path, "--record", str(bag))
    assert code == 0, out
    assert "RESULT: SUCCESS" in out
    assert s["lift_m"]["at_hold_end"] >= 0.10 and s["lift_m"]["after_drive_back"] >= 0.10
    assert s["one_physics_step_per_tick"] and s["physics_steps"] == s["ticks"]
    assert s["sim_time_s"] == pytest.approx(s["ticks_times_period_s"], abs=1e-9)
    assert s["dropped"] == {} and s["partial_flushes"] == 0 and s["conserved"]
    assert s["chunks_sent"] == s["chunks_applied"]
    for phase in ("DRIVE", "ALIGN", "DESCEND", "CLOSE", "LIFT", "HOLD", "RETURN"):
        assert f"phase {phase}" in out
    assert Path(s["plot"]).stat().st_size > 10_000
    # The node's cameras, received like any client's: a GIF each, of frames across the episode.
    from PIL import Image

    assert set(s["gifs"]) == {"robot0_eye_in_hand", "robot0_agentview_left"}
    for g in s["gifs"].values():
        with Image.open(g["path"]) as gif:
            # Pillow merges identical consecutive frames (a real-time node that skipped a render
            # under load sends the previous image again), so the GIF may hold fewer.
            assert 20 < gif.n_frames <= g["frames"] and gif.size == (128, 128)

    # The recording reads back with rosbags: one joint_states per recorded tick.
    from openral_client.bag import typestore
    from openral_client.digest import stamp_ns
    from rosbags.rosbag2 import Reader

    store = typestore()
    with Reader(bag) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        stamps, ticks = [], []
        for conn, _, raw in reader.messages():
            msg = store.deserialize_cdr(raw, conn.msgtype)
            if conn.topic == "/joint_states":
                assert list(msg.name)[0] == "base_x" and len(msg.position) == 11
                stamps.append(stamp_ns(msg))
            elif conn.topic == "/openral/hal/status":
                ticks.append(msg.tick)
    assert counts["/joint_states"] == counts["/openral/hal/status"] == len(set(ticks))
    assert counts["/joint_states"] == max(ticks) - min(ticks) + 1  # no tick missing in between
    assert len(set(stamps)) == len(stamps)


def test_twin_demo_completes_and_cartesian_deltas_leave_the_arm_unchanged(build_dir, tmp_path):
    code, out, s = run_demo(build_dir, tmp_path, "--backend", "twin")
    assert code == 0, out
    t = s["twin"]
    assert t["arm_joint_change_max_rad"] == 0.0
    assert t["cartesian_deltas_sent"] > 0 and t["cartesian_deltas_recorded"]
    assert t["base_forward_m"] > 0.3 and t["gripper_min_m"] < 0.005
    assert "no pick-up is claimed" in out


def test_pick_demo_runs_secured_with_a_keystore_made_on_the_fly(build_dir, tmp_path):
    code, out, s = run_demo(build_dir, tmp_path, "--secure", "--no-plot")
    assert code == 0, out
    assert "DDS Security on (Enforce)" in out and "RESULT: SUCCESS" in out
    node_log = (tmp_path / "node-mujoco.log").read_text()
    assert "DDS Security on, enclave /panda_mobile_hal" in node_log, node_log
    assert s["dropped"] == {} and s["conserved"] and s["chunks_sent"] == s["chunks_applied"]
