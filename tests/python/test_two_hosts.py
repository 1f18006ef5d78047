"""Policy and node on two hosts: two network namespaces joined by a veth pair, each side on
the unicast-only Cyclone config naming the other as its peer. The demo's pick must succeed
across them. Skips (with the reason) where namespaces cannot be made."""

from __future__ import annotations

import json
import signal
import subprocess
import sys

import pytest
from conftest import REPO, child_env
from netns_pair import two_hosts, why_unavailable
from openral_client.process import fresh_domain, node_executable

pytestmark = pytest.mark.timeout(240)


@pytest.fixture(scope="module")
def hosts():
    why = why_unavailable()
    if why:
        pytest.skip(f"two-host test needs network namespaces: {why}")
    with two_hosts("t2h") as pair:
        yield pair


def test_pick_demo_across_two_hosts(hosts, build_dir, tmp_path):
    robot, policy = hosts
    domain = fresh_domain()
    node = subprocess.Popen(
        robot.cmd(str(node_executable(build_dir)), "--domain", str(domain), "--namespace", "/robot1"),
        env=robot.env(child_env()), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        demo = subprocess.run(
            policy.cmd(sys.executable, str(REPO / "demo" / "pick_demo.py"), "--build", str(build_dir),
                       "--out", str(tmp_path), "--domain", str(domain), "--namespace", "/robot1", "--no-node",
                       "--no-frames", "--no-plot"),
            env=policy.env(child_env()), capture_output=True, text=True, timeout=180)
    finally:
        node.send_signal(signal.SIGTERM)
        node_out = node.communicate(timeout=10)[0]
    out = demo.stdout + demo.stderr
    assert demo.returncode == 0, out + "\n--- node ---\n" + node_out
    s = json.loads((tmp_path / "summary-mujoco-robot1.json").read_text())
    assert s["success"] and s["lift_m"]["after_drive_back"] >= 0.10
    assert s["chunks_sent"] == s["chunks_applied"] and s["conserved"] and not s["dropped"]
    assert "namespace /robot1" in node_out


def test_nothing_crosses_without_the_peer(hosts, build_dir):
    """The isolation is real: with neither side's config naming the other, no multicast or other
    path lets them find each other. (One side naming the other is enough to match: discovery is
    two-way, so the node must not name the policy either.)"""
    robot, policy = hosts
    domain = fresh_domain()
    nobody = "10.231.255.254"  # an address of the veth pair's subnet that no host has
    node_env = robot.env(child_env())
    node_env["OPENRAL_DDS_PEER"] = nobody
    node = subprocess.Popen(robot.cmd(str(node_executable(build_dir)), "--domain", str(domain), "--cameras", "none"),
                            env=node_env, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    try:
        probe = ("from openral_client.client import HalClient; "
                 f"c = HalClient({domain}); c.wait_matched(timeout=4)")
        env = policy.env(child_env())
        env["OPENRAL_DDS_PEER"] = nobody
        r = subprocess.run(policy.cmd(sys.executable, "-c", probe), env=env, capture_output=True, text=True, timeout=30)
    finally:
        node.send_signal(signal.SIGTERM)
        node.wait(timeout=10)
    assert r.returncode != 0 and "never matched" in r.stderr
