"""The safety envelope over the wire: the watchdog stops, cmd_vel is its own input, stamps
are checked, and config that would weaken the envelope never starts the node. Real node process, loopback DDS."""

from __future__ import annotations

import subprocess
import time

import pytest
from conftest import child_env
from openral_client.client import joint_position  # noqa: E402
from openral_client.process import connected_node, fresh_domain, node_executable

pytestmark = pytest.mark.timeout(120)


def test_a_joint_trajectory_stops_at_the_trip_where_the_arm_is(build_dir):
    """40 rows, joint1 +1.6 rad over 2 s, command_timeout 1 s."""
    domain = fresh_domain()
    with connected_node(build_dir, domain, "--backend", "mujoco", "--rate", "20") as (client, _):
        q0 = list(client.latest_joint_state().position[3:10])
        rows = [[q0[0] + 0.04 * k, *q0[1:]] for k in range(40)]
        openings = [0.08 - 0.002 * k for k in range(40)]
        trace = client.latest_status().last_applied_trace_id + 1
        client.send_trace(trace, joints=rows, gripper=openings)
        taken = client.wait_status(lambda s: s.last_applied_trace_id == trace)
        tripped = client.wait_status(lambda s: s.watchdog_tripped and s.tick > taken.tick, timeout=5)
        at_trip = client.wait_joint_state_at(tripped.sim_time_ns)
        time.sleep(1.5)  # the rest of the trajectory's 2 s, and then some
        final = client.latest_joint_state()
    assert tripped.tick - taken.tick == 20
    moved_after = joint_position(final, "panda_joint1") - joint_position(at_trip, "panda_joint1")
    assert abs(moved_after) < 0.15, f"joint1 moved {moved_after:+.3f} rad after the trip (was +0.93)"
    assert joint_position(final, "panda_gripper") == pytest.approx(joint_position(at_trip, "panda_gripper"), abs=0.01)
    assert joint_position(final, "base_x") == pytest.approx(joint_position(at_trip, "base_x"), abs=0.005)


def test_a_zero_cmd_vel_after_the_trip_revives_nothing(build_dir):
    """A 60-row dz = +1 trace, tripped; 0.5 s of zero cmd_vel."""
    domain = fresh_domain()
    with connected_node(build_dir, domain, "--backend", "mujoco", "--rate", "20") as (client, _):
        trace = client.latest_status().last_applied_trace_id + 1
        client.send_trace(trace, cartesian=[[0, 0, 1.0, 0, 0, 0]] * 60)
        taken = client.wait_status(lambda s: s.last_applied_trace_id == trace)
        tripped = client.wait_status(lambda s: s.watchdog_tripped and s.tick > taken.tick, timeout=5)
        time.sleep(0.3)  # let the arm come to rest in its hold
        client.poll()
        z_rest = client.received["ee_pose"].samples[-1].pose.position.z
        end = time.monotonic() + 0.5
        while time.monotonic() < end:
            client.send_cmd_vel()
            time.sleep(0.02)
        time.sleep(0.3)
        after = client.wait_status(lambda s: s.tick > tripped.tick + 20 and s.cmd_vel_received > 0)
        client.poll()
        z_after = client.received["ee_pose"].samples[-1].pose.position.z
    assert after.watchdog_tripped, "cmd_vel cleared the watchdog"
    assert after.trace_id == 0
    assert z_after - z_rest < 0.01, f"the end effector rose {100 * (z_after - z_rest):.1f} cm (was 9.7)"


def test_a_cmd_vel_flood_leaves_the_chunk_counters_untouched(build_dir):
    """cmd_vel refused or lost is never booked as a chunk."""
    from openral_client.client import conserved

    domain = fresh_domain()
    with connected_node(build_dir, domain, "--backend", "twin", "--rate", "50") as (client, _):
        before = client.latest_status()
        trace = before.last_applied_trace_id + 1
        for i in range(3000):
            client.send_cmd_vel(vx=5.0 if i % 3 == 0 else 0.1)  # every third one OUT_OF_RANGE
            if i == 1500:
                client.send_trace(trace, gripper=[0.03])  # a policy chunk inside the flood
        after = client.wait_status(lambda s: s.last_applied_trace_id == trace)
        time.sleep(0.3)
        last = client.wait_status(lambda s: s.tick > after.tick + 5)
    assert last.received == before.received + 1 and last.applied == before.applied + 1
    assert sum(last.dropped) == sum(before.dropped) == 0
    assert conserved(last)
    assert last.cmd_vel_received > 100
    assert last.cmd_vel_received == last.cmd_vel_applied + sum(last.cmd_vel_dropped)
    assert last.cmd_vel_dropped[1] > 0  # OUT_OF_RANGE, counted on the teleop side


def test_old_and_future_stamps_are_refused(build_dir):
    """node.yaml: max_command_age 0.5 s, max_clock_skew 0.05 s."""
    from openral_client.client import DROP_REASONS, conserved

    domain = fresh_domain()
    with connected_node(build_dir, domain, "--backend", "twin", "--rate", "50") as (client, _):
        trace = client.latest_status().last_applied_trace_id + 1
        now = time.time_ns()
        client.send_trace(trace, gripper=[0.01], stamp_ns=now - 2_000_000_000)
        client.send_trace(trace + 1, gripper=[0.02], stamp_ns=now + 1_000_000_000)
        client.send_trace(trace + 2, gripper=[0.03], stamp_ns=-2**31 * 1_000_000_000)  # 1901
        client.send_trace(trace + 3, gripper=[0.04])
        s = client.wait_status(lambda s: s.last_applied_trace_id == trace + 3)
        end = time.monotonic() + 5
        while len(client.received["drops"].samples) < 3 and time.monotonic() < end:
            client.poll()
            time.sleep(0.01)
    reasons = {e.trace_id: e.reason_name for e in client.received["drops"].samples}
    assert reasons == {trace: "TOO_OLD", trace + 1: "FROM_FUTURE", trace + 2: "TOO_OLD"}
    assert s.dropped[DROP_REASONS.index("TOO_OLD")] == 2 and s.dropped[DROP_REASONS.index("FROM_FUTURE")] == 1
    assert s.traces_taken == 1 and conserved(s)


def run_node_on(build_dir, domain, *args):
    return subprocess.run([str(node_executable(build_dir)), "--domain", str(domain), "--duration", "1", *args],
                          env=child_env(), capture_output=True, text=True, timeout=30)


def run_node(build_dir, *args):
    return run_node_on(build_dir, fresh_domain(), *args)


NODE_YAML_CASES = {
    "command_timeout wraps a uint32 tick cast": ("command_timeout: 214748364.85", "'command_timeout'"),
    "cmd_vel_timeout never expires": ("cmd_vel_timeout: 1e12", "'cmd_vel_timeout'"),
    "max_wait flushes everything": ("max_wait: 1e20", "'max_wait'"),
    "max_command_age negative": ("max_command_age: -1", "'max_command_age'"),
}


@pytest.mark.parametrize("line,needle", NODE_YAML_CASES.values(), ids=NODE_YAML_CASES.keys())
def test_bad_node_config_exits_2_naming_the_field(build_dir, tmp_path, robot_yaml, line, needle):
    node_yaml = tmp_path / "node.yaml"
    node_yaml.write_text(f"robot_description: {robot_yaml}\n{line}\n")
    r = run_node(build_dir, "--config", str(node_yaml))
    assert r.returncode == 2, r.stdout + r.stderr
    assert needle in r.stdout + r.stderr


ROBOT_YAML_CASES = {
    "misspelt key": ("  max_linear_speed: 1.0", "  max_linear_sped: 0.2", "command_limits.max_linear_sped"),
    "misspelt section": ("controller:", "controler:", "'controler'"),
    "empty frame list": ("  body_twist: [base_link]", "  body_twist: []", "command_frames.body_twist"),
    "limits wider than the MJCF": ("lower: -2.8973, upper: 2.8973, velocity: 2.175",
                                   "lower: -3.2, upper: 2.8973, velocity: 2.175",
                                   "joints[3]"),
    "negative velocity": ("velocity: 2.61,  effort: 12", "velocity: -2.61, effort: 12", "joints[7].velocity"),
    "negative effort": ("velocity: 2.175, effort: 87", "velocity: 2.175, effort: -87", "joints[3].effort"),
}


@pytest.mark.parametrize("backend", ["mujoco", "twin"])
@pytest.mark.parametrize("old,new,needle", ROBOT_YAML_CASES.values(), ids=ROBOT_YAML_CASES.keys())
def test_bad_robot_description_exits_2_naming_the_field(build_dir, tmp_path, robot_yaml, old, new, needle, backend):
    text = robot_yaml.read_text()
    assert old in text, f"test bug: {old!r} not in robot.yaml"
    robot = tmp_path / "robot.yaml"
    robot.write_text(text.replace(old, new, 1).replace("../../sim_backend", str(robot_yaml.parents[2] / "sim_backend")))
    node_yaml = tmp_path / "node.yaml"
    node_yaml.write_text(f"robot_description: {robot}\n")
    r = run_node(build_dir, "--config", str(node_yaml), "--backend", backend)
    assert r.returncode == 2, r.stdout + r.stderr
    assert needle in r.stdout + r.stderr


def node_readers_matched_while(domain, run):
    """How many rt/cmd_vel readers ever matched our writer on `domain` while run() ran: the
    node creates its command readers right after its participant."""
    from cyclonedds.core import Listener
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.pub import DataWriter
    from cyclonedds.topic import Topic
    from geometry_msgs.msg.dds_ import Twist_
    from openral_client.client import _qos

    matched = []
    dp = DomainParticipant(domain)
    listener = Listener(on_publication_matched=lambda _w, st: matched.append(st.total_count))
    writer = DataWriter(dp, Topic(dp, "rt/cmd_vel", Twist_), qos=_qos(16), listener=listener)
    result = run()
    time.sleep(0.3)  # discovery on loopback takes milliseconds
    del writer
    return result, max(matched, default=0)


def test_require_rt_failure_exits_3_before_dds_and_the_banner(build_dir):
    domain = fresh_domain()
    r, matched = node_readers_matched_while(domain, lambda: subprocess.run(
        [str(node_executable(build_dir)), "--domain", str(domain), "--duration", "1", "--backend", "twin",
         "--require-rt", "--cpu", "100000"], env=child_env(), capture_output=True, text=True, timeout=30))
    out = r.stdout + r.stderr
    assert r.returncode == 3, out
    assert matched == 0, "the node created DDS entities before failing"
    assert "CPU 100000" in out
    assert "panda_mobile_hal: backend" not in out  # the "running" banner never printed
    assert "stopped after" not in out  # and no tick ran
    assert "64-row chunk lasts 3.2 s" in out  # the start-up horizon warning (20 Hz, 1 s timeout)


def test_the_observer_does_see_a_node_that_joins(build_dir):
    """The participant check above can fail: a node that starts is seen."""
    domain = fresh_domain()
    r, matched = node_readers_matched_while(domain, lambda: run_node_on(build_dir, domain, "--backend", "twin"))
    assert r.returncode == 0 and matched == 1
