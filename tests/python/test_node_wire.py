"""Over the wire: the real node process, the PyPI cyclonedds binding, loopback DDS.

Each test gets its own DDS domain and its own node process.
"""

from __future__ import annotations

import random
import re
import signal
import subprocess
import time
from dataclasses import dataclass

import pytest
from conftest import child_env
from openral_client.client import joint_position  # noqa: E402
from openral_client.digest import stamp_ns  # noqa: E402
from openral_client.process import connected_node, fresh_domain, hal_node, node_executable

pytestmark = pytest.mark.timeout(120)

PERIOD_NS = 20_000_000  # --rate 50


@pytest.fixture
def twin(build_dir):
    """A twin-backend node at 50 Hz and a connected client."""
    with connected_node(build_dir, fresh_domain(), "--backend", "twin", "--rate", "50") as node:
        yield node


def test_three_chunks_in_any_order_make_exactly_one_step_per_tick(twin):
    from openral_client.client import conserved

    client, _ = twin
    rng = random.Random(7)
    first = client.latest_status().last_applied_trace_id + 1
    for trace in range(first, first + 25):
        order = ["cartesian", "gripper", "body_twist"]
        rng.shuffle(order)
        client.send_trace(trace, cartesian=[[0.1, 0, 0, 0, 0, 0]], gripper=[0.04],
                          body_twist=[[0.1, 0, 0, 0, 0, 0]], order=order)
        # One trace per tick or slower, like a policy: two in one tick would supersede.
        client.wait_status(lambda s, t=trace: s.last_applied_trace_id == t)
    last = client.wait_status(lambda s: s.last_applied_trace_id == first + 24)
    statuses = client.received["status"].samples
    assert len(statuses) > 25
    for s in statuses:
        assert s.physics_steps == s.tick  # exactly one Backend::step per tick, never 3
        assert s.sim_time_ns == s.tick * s.period_ns
        assert conserved(s)
    assert last.applied == 75 and last.traces_taken == 25
    assert last.partial_flushes == 0
    assert sum(last.dropped) == 0


def test_trace_missing_a_chunk_is_flushed_partial_after_max_wait(twin):
    client, _ = twin
    trace = client.latest_status().last_applied_trace_id + 1
    client.send_trace(trace, cartesian=[[0.2, 0, 0, 0, 0, 0]], gripper=[0.03], chunk_count=3)
    s = client.wait_status(lambda s: s.last_applied_trace_id == trace)
    assert s.partial_flushes == 1
    assert s.applied == 2 and s.pending == 0
    assert list(s.last_cartesian_delta)[0] == pytest.approx(0.2)


def drop_events(client, count, timeout=5.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end and len(client.received["drops"].samples) < count:
        client.poll()
        time.sleep(0.01)
    return client.received["drops"].samples


def test_stale_duplicate_and_wrong_width_chunks_are_typed_drops_that_never_move_the_robot(twin):
    from openral_client.client import MODES, conserved

    client, _ = twin
    trace = client.latest_status().last_applied_trace_id + 10
    client.send_trace(trace, gripper=[0.05])
    client.wait_status(lambda s: s.last_applied_trace_id == trace)
    time.sleep(0.1)
    before = client.latest_joint_state()

    client.send_trace(trace - 3, gripper=[0.01])                     # STALE
    stamp = time.time_ns()
    client.send_trace(trace + 1, gripper=[0.02], chunk_count=2, stamp_ns=stamp)  # pending...
    client.send_trace(trace + 1, gripper=[0.01], chunk_count=2, stamp_ns=stamp)  # ...DUPLICATE
    client.send_legacy(trace + 2, MODES["GRIPPER_POSITION"], 2, [0.0, 0.0])       # WRONG_WIDTH
    client.send_legacy(trace + 3, MODES["JOINT_POSITION"], 8, [0.0] * 8)         # WRONG_WIDTH
    client.send_legacy(trace + 4, 9, 6, [0.0] * 6)                                # UNKNOWN_MODE
    events = drop_events(client, 5)
    reasons = sorted(e.reason_name for e in events)
    assert reasons == ["DUPLICATE", "STALE", "UNKNOWN_MODE", "WRONG_WIDTH", "WRONG_WIDTH"]
    widths = {(e.mode, e.expected_width, e.received_width) for e in events if e.reason_name == "WRONG_WIDTH"}
    assert (MODES["GRIPPER_POSITION"], 1, 2) in widths
    stale = next(e for e in events if e.reason_name == "STALE")
    assert stale.trace_id == trace - 3

    # The pending partial trace (+1) flushes with its first gripper row (0.02): the refused
    # ones (0.01 stale / duplicate, zeros of the wrong widths) never reach the robot.
    s = client.wait_status(lambda s: s.last_applied_trace_id == trace + 1)
    time.sleep(0.3)  # the twin's gripper travels 0.03 m at 0.9 x 0.2 m/s
    after = client.latest_joint_state()
    assert joint_position(after, "panda_gripper") == pytest.approx(0.02)
    for name in ["base_x", "base_y", "panda_joint1", "panda_joint4"]:
        assert joint_position(after, name) == pytest.approx(joint_position(before, name))
    assert conserved(client.latest_status())
    assert s.dropped[9] == 1 and s.dropped[10] == 1  # STALE, DUPLICATE counters


def test_cmd_vel_moves_the_base_and_expires(twin):
    client, _ = twin
    x0 = joint_position(client.latest_joint_state(), "base_x")
    client.send_cmd_vel(vx=0.5)
    active = client.wait_status(lambda s: s.cmd_vel_active)
    time.sleep(0.3)
    moving = joint_position(client.latest_joint_state(), "base_x")
    assert moving - x0 > 0.05
    client.wait_status(lambda s: s.tick > active.tick and not s.cmd_vel_active, timeout=3)
    time.sleep(0.1)
    x1 = joint_position(client.latest_joint_state(), "base_x")
    time.sleep(0.3)
    x2 = joint_position(client.latest_joint_state(), "base_x")
    assert x2 == pytest.approx(x1)  # expired: the base has stopped
    assert x1 - x0 == pytest.approx(0.5 * 0.5, abs=0.05)  # cmd_vel_timeout = 0.5 s


def test_watchdog_stops_the_base_when_commands_stop(twin):
    client, _ = twin
    x0 = joint_position(client.latest_joint_state(), "base_x")
    trace = client.latest_status().last_applied_trace_id + 1
    # 64 rows = 1.28 s of driving at 50 Hz, but the watchdog (command_timeout 1 s) cuts it.
    client.send_trace(trace, body_twist=[[0.3, 0, 0, 0, 0, 0]] * 64)
    taken = client.wait_status(lambda s: s.last_applied_trace_id == trace)
    assert not taken.watchdog_tripped
    tripped = client.wait_status(lambda s: s.watchdog_tripped and s.tick > taken.tick, timeout=5)
    assert (tripped.tick - taken.tick) * PERIOD_NS == pytest.approx(1e9, abs=2 * PERIOD_NS)
    time.sleep(0.6)
    x = joint_position(client.latest_joint_state(), "base_x")
    assert x - x0 == pytest.approx(0.3 * 1.0, abs=0.03)


def test_joint_states_carry_11_names_readable_by_a_ros2_defined_reader(build_dir):
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic
    from openral_client.client import _qos
    from ros2_types import JointState

    domain = fresh_domain()
    with hal_node(build_dir, domain, "--backend", "twin", "--rate", "50"):
        dp = DomainParticipant(domain)
        reader = DataReader(dp, Topic(dp, "rt/joint_states", JointState), qos=_qos(100))
        got = []
        end = time.monotonic() + 10
        while len(got) < 5 and time.monotonic() < end:
            got.extend(reader.take(N=10))
            time.sleep(0.02)
    assert len(got) >= 5
    js = got[-1]
    assert list(js.name) == [
        "base_x", "base_y", "base_yaw", *[f"panda_joint{i}" for i in range(1, 8)], "panda_gripper"]
    assert len(js.position) == len(js.velocity) == len(js.effort) == 11
    stamps = [stamp_ns(m) for m in got]
    assert all(b - a == PERIOD_NS for a, b in zip(stamps, stamps[1:]))  # sim time, one tick apart


def test_sigterm_stops_the_node_cleanly_within_a_second(build_dir):
    from openral_client.client import HalClient

    domain = fresh_domain()
    with hal_node(build_dir, domain, "--backend", "twin", "--rate", "50") as proc:
        client = HalClient(domain)
        client.wait_status(lambda s: s.tick > 5)
        start = time.monotonic()
        proc.send_signal(signal.SIGTERM)
        code = proc.wait(timeout=5)
        elapsed = time.monotonic() - start
        out = proc.stdout.read()
    assert code == 0, out
    assert elapsed < 1.0
    assert "stopped after" in out and "conservation ok" in out
    final_tick = int(re.search(r"stopped after (\d+) ticks", out).group(1))
    final = client.wait_status(lambda s: s.tick == final_tick, timeout=2)  # the final status went out
    assert final.physics_steps == final_tick


@dataclass
class Bad:
    args: list
    needle: str


@pytest.mark.parametrize("bad", [
    Bad(["--rate", "fast"], "--rate"),
    Bad(["--backend", "gazebo"], "--backend"),
    Bad(["--no-such-flag"], "--no-such-flag"),
    Bad(["--config", "/nonexistent/node.yaml"], "/nonexistent/node.yaml"),
    Bad(["--rate", "0"], "not in range"),
    Bad(["--require-rt", "--cpu", "100000", "--duration", "1"], "CPU 100000"),
], ids=lambda b: " ".join(b.args))
def test_bad_flags_exit_nonzero_naming_the_problem(build_dir, bad):
    r = subprocess.run([str(node_executable(build_dir)), *bad.args], env=child_env(),
                       capture_output=True, text=True, timeout=20)
    assert r.returncode != 0
    assert bad.needle in r.stdout + r.stderr


def test_bad_config_files_exit_nonzero_naming_the_field(build_dir, tmp_path, robot_yaml):
    node_yaml = tmp_path / "node.yaml"
    node_yaml.write_text(f"robot_description: {robot_yaml}\nrate_hz: 20\nmax_wait: soon\n")
    r = subprocess.run([str(node_executable(build_dir)), "--config", str(node_yaml)], env=child_env(),
                       capture_output=True, text=True, timeout=20)
    assert r.returncode == 2 and "'max_wait'" in r.stdout + r.stderr

    broken_robot = tmp_path / "robot.yaml"
    broken_robot.write_text(robot_yaml.read_text().replace(
        "../../sim_backend/models/panda_mobile.xml", "/nonexistent/model.xml"))
    node_yaml.write_text(f"robot_description: {broken_robot}\n")
    r = subprocess.run([str(node_executable(build_dir)), "--config", str(node_yaml)], env=child_env(),
                       capture_output=True, text=True, timeout=20)
    assert r.returncode == 2 and "/nonexistent/model.xml" in r.stdout + r.stderr


def test_watchdog_stops_a_base_driven_by_a_10_wide_joint_target_on_mujoco(build_dir):
    with connected_node(build_dir, fresh_domain(), "--backend", "mujoco", "--rate", "20") as (client, _):
        js = client.latest_joint_state()
        target = list(js.position[:10])
        target[0] = 5.0  # far away: the base would drive for seconds
        trace = client.latest_status().last_applied_trace_id + 1
        client.send_trace(trace, joints=[target])
        taken = client.wait_status(lambda s: s.last_applied_trace_id == trace)
        tripped = client.wait_status(lambda s: s.watchdog_tripped and s.tick > taken.tick, timeout=5)
        time.sleep(0.6)  # let the velocity servo bring it to rest
        x1 = joint_position(client.latest_joint_state(), "base_x")
        time.sleep(0.5)
        x2 = joint_position(client.latest_joint_state(), "base_x")
    assert tripped.tick - taken.tick == 20  # command_timeout 1 s at 20 Hz
    assert abs(x2 - x1) < 0.01, "the base kept driving after the watchdog tripped"
    assert x2 < 2.0


@pytest.mark.parametrize("args", [["--rate", "0.5"], ["--rate", "20"]], ids=["0.5Hz", "20Hz"])
def test_sigterm_is_prompt_even_at_slow_rates(build_dir, args):
    domain = fresh_domain()
    with hal_node(build_dir, domain, "--backend", "twin", *args) as proc:
        time.sleep(0.5)
        start = time.monotonic()
        proc.send_signal(signal.SIGTERM)
        code = proc.wait(timeout=5)
        assert code == 0 and time.monotonic() - start < 1.0


def test_a_duration_shorter_than_a_tick_still_ends(build_dir):
    r = subprocess.run([str(node_executable(build_dir)), "--backend", "twin", "--domain", str(fresh_domain()),
                        "--duration", "0.01"], env=child_env(), capture_output=True, text=True, timeout=10)
    assert r.returncode == 0 and "stopped after 1 ticks" in r.stdout + r.stderr
