"""Many robots on one DDS domain: namespaced nodes are independent (commands, outputs and
counters), an invalid namespace is a configuration error, and `pick_demo.py --robots 2` picks
up both kettles."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from contextlib import ExitStack

import pytest
from conftest import REPO, child_env
from openral_client.process import fresh_domain, hal_node, node_executable

pytestmark = pytest.mark.timeout(240)


def base_x(js) -> float:
    return js.position[list(js.name).index("base_x")]


def test_two_namespaced_nodes_on_one_domain_do_not_cross_talk(build_dir):
    from openral_client.client import HalClient, conserved

    domain = fresh_domain()
    with ExitStack() as stack:
        for ns in ("/robot1", "/robot2"):
            stack.enter_context(hal_node(build_dir, domain, "--backend", "twin", "--rate", "50", "--namespace", ns))
        r1, r2 = HalClient(domain, namespace="/robot1"), HalClient(domain, namespace="/robot2")
        root = HalClient(domain)  # the un-namespaced topics: nobody is there
        for c in (r1, r2):
            c.wait_matched()
            c.wait_status(lambda s: s.tick > 0)

        # cmd_vel to robot1 moves robot1's base only.
        end = time.monotonic() + 1.0
        while time.monotonic() < end:
            r1.send_cmd_vel(vx=0.5)
            root.send_cmd_vel(vx=-0.5)
            time.sleep(0.02)
        # Chunks to robot2 are counted by robot2 only.
        first = r2.latest_status().last_applied_trace_id + 1
        for trace in range(first, first + 10):
            r2.send_trace(trace, gripper=[0.02])
            r2.wait_status(lambda s, t=trace: s.last_applied_trace_id == t)
        time.sleep(0.2)
        s1, s2 = r1.latest_status(), r2.latest_status()
        assert base_x(r1.latest_joint_state()) > 0.3
        assert all(abs(base_x(js)) < 1e-12 for js in r2.received["joint_states"].samples)
        assert s1.received == 0 and s1.cmd_vel_received > 0
        assert s2.received == 10 and s2.applied == 10 and s2.cmd_vel_received == 0
        assert conserved(s1) and conserved(s2)
        # Outputs do not interleave: each client only ever heard its own node's clock.
        for client in (r1, r2):
            ticks = [s.tick for s in client.received["status"].samples]
            assert ticks == sorted(ticks) and len(set(ticks)) == len(ticks)
        root.poll()
        assert not root.received["joint_states"].samples and not root.received["status"].samples
        for c in (r1, r2, root):
            c.close()


@pytest.mark.parametrize("ns", ["/robot-1", "/r1/", "//r1", "/1r"])
def test_invalid_namespace_is_a_config_error_naming_the_field(build_dir, ns):
    r = subprocess.run([str(node_executable(build_dir)), "--domain", str(fresh_domain()), "--namespace", ns,
                        "--duration", "0.1"], env=child_env(), capture_output=True, text=True, timeout=30)
    assert r.returncode == 2, r.stdout + r.stderr
    assert "'namespace'" in r.stdout + r.stderr


def test_pick_demo_with_two_robots_on_one_domain(build_dir, tmp_path):
    cmd = [sys.executable, str(REPO / "demo" / "pick_demo.py"), "--build", str(build_dir), "--out", str(tmp_path),
           "--domain", str(fresh_domain()), "--robots", "2", "--no-plot"]
    r = subprocess.run(cmd, env=child_env(), capture_output=True, text=True, timeout=200)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert "FLEET RESULT: SUCCESS - 2/2" in out
    fleet = json.loads((tmp_path / "summary-fleet-mujoco.json").read_text())
    for row in fleet["robots"]:
        assert row["success"] and row["lift_cm"] >= 10.0
        assert row["chunks_sent"] == row["chunks_received"] and row["conserved"]
        # Only a loaded host's late policy may cost a superseded trace (or a late chunk of one);
        # nothing else is dropped.
        assert set(row["dropped"] or {}) <= {"SUPERSEDED", "STALE"}
