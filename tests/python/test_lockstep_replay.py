"""Determinism and replay, end to end: the lockstep pick demo twice gives the same joint_states
digest, and replaying the recorded bag's chunks to a fresh lockstep node reproduces it."""

from __future__ import annotations

import dataclasses
import re
import subprocess
import sys

import pytest
from conftest import REPO, child_env
from openral_client.process import fresh_domain
from test_demo import run_demo

pytestmark = pytest.mark.timeout(300)

DIGEST = re.compile(r"joint_states +sha256 ([0-9a-f]{64}) over (\d+) ticks")


def test_lockstep_pick_is_bit_identical_twice_and_its_bag_replays_to_the_same_digest(build_dir, tmp_path):
    bag = tmp_path / "pick.bag"
    runs = []
    for i, extra in enumerate(([], ["--record", str(bag)])):
        code, out, s = run_demo(build_dir, tmp_path / f"run{i}", "--lockstep", "--no-plot", *extra)
        assert code == 0, out
        assert s["lockstep"] and s["dropped"] == {} and s["partial_flushes"] == 0 and s["watchdog_ticks"] == []
        assert s["episode"]["speed_x_real_time"] > 1.0  # the >= 10x figure is a benchmark (bench/run_all.sh)
        runs.append(s["joint_states_sha256"])
        assert DIGEST.search(out).group(1) == s["joint_states_sha256"]["digest"]
    assert runs[0] == runs[1]
    assert runs[0]["ticks"] > 150  # the whole episode, not a prefix

    r = subprocess.run([sys.executable, str(REPO / "demo" / "replay_bag.py"), str(bag), "--build", str(build_dir),
                        "--domain", str(fresh_domain())], env=child_env(), capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "REPLAY: MATCH" in r.stdout
    assert runs[0]["digest"] in r.stdout


def test_replay_reports_a_mismatch_when_the_recorded_trajectory_differs(build_dir, tmp_path):
    """The check can fail: the same chunks against a bag whose joint_states were altered."""
    from openral_client.bag import typestore
    from rosbags.rosbag2 import Reader, Writer

    store = typestore()
    src, bad = tmp_path / "pick.bag", tmp_path / "altered.bag"
    code, out, _ = run_demo(build_dir, tmp_path / "run", "--lockstep", "--no-plot", "--record", str(src))
    assert code == 0, out
    with Reader(src) as reader, Writer(bad, version=8) as writer:
        conns = {c.id: writer.add_connection(c.topic, c.msgtype, typestore=store) for c in reader.connections}
        altered = False
        for conn, t, raw in reader.messages():
            if conn.topic == "/joint_states" and not altered and t > 2 * 10**9:
                msg = store.deserialize_cdr(raw, conn.msgtype)
                position = msg.position.copy()
                position[4] += 1e-12  # one joint, one tick, far below any tolerance
                msg = dataclasses.replace(msg, position=position)
                raw = store.serialize_cdr(msg, conn.msgtype)
                altered = True
            writer.write(conns[conn.id], t, bytes(raw))
    assert altered
    r = subprocess.run([sys.executable, str(REPO / "demo" / "replay_bag.py"), str(bad), "--build", str(build_dir),
                        "--domain", str(fresh_domain())], env=child_env(), capture_output=True, text=True, timeout=120)
    assert r.returncode == 1, r.stdout + r.stderr
    assert "REPLAY: MISMATCH" in r.stdout
