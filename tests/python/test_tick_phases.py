"""Over the wire: status carries when each phase of its tick happened (TickPhases), on the
client's own CLOCK_MONOTONIC, so an e2e latency can be split into its parts
(bench/e2e_breakdown.py). The node and the client run on one host, so the stamps compare.
"""

from __future__ import annotations

import time

import pytest
from openral_client.process import connected_node, fresh_domain

pytestmark = pytest.mark.timeout(120)

CHAIN = ("tick_start_ns", "step_start_ns", "step_end_ns", "record_queued_ns",
         "joint_states_write_ns", "joint_states_written_ns")


def drive(client, traces: int, period_s: float) -> dict:
    """One trace at a time; trace -> monotonic ns before its first chunk was written (on
    loopback the node may queue a chunk before the writer's dds_write has returned)."""
    first = client.latest_status().last_applied_trace_id + 1
    sent = {}
    for trace in range(first, first + traces):
        sent[trace] = time.monotonic_ns()
        client.send_trace(trace, cartesian=[[0.1, 0, 0, 0, 0, 0]], gripper=[0.04], body_twist=[[0.0, 0, 0, 0, 0, 0]])
        client.wait_status(lambda s, t=trace: s.last_applied_trace_id == t)
        time.sleep(period_s)
    return sent


def applying(client, sent: dict) -> dict:
    first = {}
    for s in client.received["status"].samples:
        if s.trace_id in sent:
            first.setdefault(s.trace_id, s)
    assert set(first) == set(sent)
    return first


def test_periodic_tick_phases_are_ordered_and_start_after_the_chunks_were_queued(build_dir):
    domain = fresh_domain()
    with connected_node(build_dir, domain, "--backend", "twin", "--rate", "50") as (client, _):
        sent = drive(client, 8, 0.03)
        for trace, s in applying(client, sent).items():
            assert s.tick_deadline_ns > 0
            # A wake-up can be late, never early; generous bound for a loaded host.
            assert 0 <= s.tick_start_ns - s.tick_deadline_ns < 1_000_000_000
            chain = [getattr(s, f) for f in CHAIN]
            assert chain == sorted(chain) and chain[0] > 0, dict(zip(CHAIN, chain))
            # The reader queued the trace's last chunk after the client began writing, before the tick drained.
            assert sent[trace] <= s.input_queued_ns <= s.tick_start_ns
        # A tick stamps input_queued_ns exactly when it drained chunks (its `received` grew).
        by_tick = {s.tick: s for s in client.received["status"].samples}
        took = {t: s.received > by_tick[t - 1].received for t, s in by_tick.items() if t - 1 in by_tick}
        assert any(took.values()) and not all(took.values())
        assert all((by_tick[t].input_queued_ns > 0) == drained for t, drained in took.items())


def test_lockstep_ticks_have_no_deadline_but_every_other_phase(build_dir):
    domain = fresh_domain()
    with connected_node(build_dir, domain, "--lockstep", "--backend", "twin", "--rate", "20", first_tick=0) as (client, _):
        sent = drive(client, 5, 0.0)
        for trace, s in applying(client, sent).items():
            assert s.tick_deadline_ns == 0
            chain = [getattr(s, f) for f in CHAIN]
            assert chain == sorted(chain) and chain[0] > 0
            assert sent[trace] <= s.input_queued_ns <= s.tick_start_ns


def test_breakdown_parts_add_up_to_the_measured_latency():
    from e2e_breakdown import PARTS, breakdown

    # sent, arrival, previous start, then deadline, start, queued, step start/end, record, js write/written
    rows = [[100, 5400, 90, 5000, 5050, 150, 5060, 5070, 5080, 5090, 5300],
            [200, 5500, 10, 5000, 5010, 260, 5020, 5030, 5040, 5050, 5450]]
    b = breakdown(rows, 10_000)
    assert set(b["parts"]) == {name for name, _, _ in PARTS}
    assert sum(p["mean_us"] for p in b["parts"].values()) == pytest.approx(b["e2e_mean_us"])
    assert b["e2e_mean_us"] == pytest.approx(5.3)
    assert b["missed_previous_tick"] == 0
    late = breakdown([[100, 15400, 120, 15000, 15050, 10150, 15060, 15070, 15080, 15090, 15300]], 10_000)
    assert late["missed_previous_tick"] == 1 and late["missed_written_before_us"] == [pytest.approx(0.02)]
