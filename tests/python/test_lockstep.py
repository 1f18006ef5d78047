"""Over the wire: a --lockstep node ticks once per ready trace, never on the wall clock; a
partial trace still flushes after max_wait of wall time; silence trips the watchdog only when
asked for (--lockstep-watchdog): by default the sim waits for a slow policy."""

from __future__ import annotations

import time

import pytest
from openral_client.process import connected_node, fresh_domain

pytestmark = pytest.mark.timeout(120)

PERIOD_NS = 50_000_000  # --rate 20


def lockstep_node(build_dir, *extra):
    # 0.5 s for a trace's missing chunks: a loaded CI host must not split a trace into a partial one.
    return connected_node(build_dir, fresh_domain(), "--lockstep", "--lockstep-wait", "0.5", "--backend", "twin",
                          "--rate", "20", *extra, first_tick=0)


@pytest.fixture
def lockstep(build_dir):
    with lockstep_node(build_dir) as node:
        yield node


@pytest.fixture
def lockstep_watchdog(build_dir):
    with lockstep_node(build_dir, "--lockstep-watchdog", "1.0") as node:
        yield node


def test_no_tick_without_a_trace_then_exactly_one_per_trace(lockstep):
    from openral_client.client import conserved
    from openral_client.digest import stamp_ns

    client, _ = lockstep
    time.sleep(0.6)  # twelve wall-clock periods
    client.poll()
    assert {s.tick for s in client.received["status"].samples} == {0}
    t0 = time.monotonic()
    for trace in range(1, 41):
        client.send_trace(trace, cartesian=[[0.1, 0, 0, 0, 0, 0]], gripper=[0.04], body_twist=[[0.2, 0, 0, 0, 0, 0]])
        client.wait_status(lambda s, t=trace: s.last_applied_trace_id == t, poll_s=0.0005)
    wall = time.monotonic() - t0
    statuses = [s for s in client.received["status"].samples if s.tick > 0]
    assert [s.tick for s in statuses] == list(range(1, 41))  # one tick per trace, none between
    for s in statuses:
        assert s.trace_id == s.tick and s.sim_time_ns == s.tick * PERIOD_NS and s.physics_steps == s.tick
        assert conserved(s) and not s.watchdog_tripped
    last = statuses[-1]
    assert last.applied == 120 and last.partial_flushes == 0 and sum(last.dropped) == 0
    assert wall < 40 * PERIOD_NS / 1e9  # 2 s of sim time in less wall time, even on a loaded CI host
    client.wait_joint_state_at(40 * PERIOD_NS)  # topics arrive independently: status 40 may come first
    stamps = {stamp_ns(js) for js in client.received["joint_states"].samples}
    assert stamps == {k * PERIOD_NS for k in range(0, 41)}


def test_partial_trace_flushes_after_the_lockstep_wait_of_wall_time(lockstep):
    client, _ = lockstep
    client.send_trace(1, gripper=[0.04], body_twist=[[0.1, 0, 0, 0, 0, 0]])
    client.wait_status(lambda s: s.last_applied_trace_id == 1)
    t0 = time.monotonic()
    client.send_trace(2, cartesian=[[0.2, 0, 0, 0, 0, 0]], gripper=[0.03], chunk_count=3)  # one chunk missing
    s = client.wait_status(lambda s: s.last_applied_trace_id == 2, timeout=5)
    assert time.monotonic() - t0 >= 0.45
    assert s.partial_flushes == 1 and s.applied == 4 and s.pending == 0
    # Like the real-time node with max_wait one tick: the partial trace waits one tick, then goes.
    assert s.tick == 3


def test_a_slow_policy_is_waited_for_by_default(lockstep):
    """A policy thinking longer than command_timeout (a VLA on a CPU) must not see the sim move on
    its own: the trajectory would then depend on how long it thought."""
    client, _ = lockstep
    client.send_trace(1, body_twist=[[0.3, 0, 0, 0, 0, 0]] * 20)
    client.wait_status(lambda s: s.last_applied_trace_id == 1)
    time.sleep(1.6)  # command_timeout is 1 s (node.yaml)
    client.poll()
    assert max(s.tick for s in client.received["status"].samples) == 1
    client.send_trace(2, body_twist=[[0.1, 0, 0, 0, 0, 0]])
    s = client.wait_status(lambda s: s.last_applied_trace_id == 2)
    assert s.tick == 2 and not s.watchdog_tripped


def test_silence_steps_the_watchdog_command_and_says_so(lockstep_watchdog):
    client, proc = lockstep_watchdog
    client.send_trace(1, body_twist=[[0.3, 0, 0, 0, 0, 0]] * 20)
    client.wait_status(lambda s: s.last_applied_trace_id == 1)
    t0 = time.monotonic()
    s = client.wait_status(lambda s: s.watchdog_tripped and s.tick > 1, timeout=5)
    assert time.monotonic() - t0 > 0.8  # --lockstep-watchdog 1.0 s of wall time
    assert s.tick == 2  # one watchdog tick, not a burst
    js = client.latest_joint_state()
    assert js.velocity[0] == pytest.approx(0.0)  # the twin's base stopped though rows remained
    client.send_trace(2, body_twist=[[0.1, 0, 0, 0, 0, 0]])
    s = client.wait_status(lambda s: s.last_applied_trace_id == 2)
    assert not s.watchdog_tripped
    proc.terminate()
    out, _ = proc.communicate(timeout=10)
    assert "lockstep: no trace for 1.000 s of wall time: stepping with the watchdog command" in out
