"""Where the end-to-end latency goes: one trace's path from the policy's write to the arrival of
the joint_states of the tick that applied it, split at the node's own timestamps (status
fields tick_*_ns ... joint_states_written_ns, CLOCK_MONOTONIC, the same clock as the client's on
one host). The parts add up to the e2e figure exactly, trace by trace.

A row (bench/e2e_client.cpp prints them, node_latency.end_to_end builds them from a link's
history) is, in ns:
  sent, arrival, previous tick's start, then the applying tick's phases in PHASES order.
"""

from __future__ import annotations

import statistics

PHASES = ("tick_deadline_ns", "tick_start_ns", "input_queued_ns", "step_start_ns", "step_end_ns",
          "record_queued_ns", "joint_states_write_ns", "joint_states_written_ns")

# (name, from, to) over the row's columns: 0 sent, 1 arrival, 2 previous start, 3.. PHASES
_COL = {"sent": 0, "arrival": 1, "prev_start": 2, **{p: 3 + i for i, p in enumerate(PHASES)}}
PARTS = (
    ("DDS in: write -> queued by the node's reader", "sent", "input_queued_ns"),
    ("wait for the tick's deadline (phase, ~T/2)", "input_queued_ns", "tick_deadline_ns"),
    ("tick wake-up lateness", "tick_deadline_ns", "tick_start_ns"),
    ("tick: drain queue, accumulator, pack", "tick_start_ns", "step_start_ns"),
    ("tick: backend step (physics + limiter)", "step_start_ns", "step_end_ns"),
    ("tick: snapshot, counters, hand-off", "step_end_ns", "record_queued_ns"),
    ("publisher thread wake-up", "record_queued_ns", "joint_states_write_ns"),
    ("joint_states dds_write", "joint_states_write_ns", "joint_states_written_ns"),
    ("DDS out + client wake-up and take", "joint_states_written_ns", "arrival"),
)


def rows_from(sent: dict, first_tick: dict, ticks: dict, js_arrival: dict) -> list:
    """sent: trace -> ns; first_tick: trace -> applying tick; ticks: tick -> (stamp, phases);
    js_arrival: stamp -> ns. Traces without the applying or previous tick's status are left out."""
    out = []
    for trace, t_sent in sent.items():
        tick = first_tick.get(trace)
        if tick is None or tick not in ticks or tick - 1 not in ticks:
            continue
        stamp, phases = ticks[tick]
        if stamp in js_arrival:
            out.append([t_sent, js_arrival[stamp], ticks[tick - 1][1][1], *phases])
    return out


def breakdown(rows: list, period_ns: float) -> dict:
    """Median and mean [us] of each part; the parts' means add up to the e2e mean."""
    if not rows:
        return {}
    us = lambda a, b: [(r[_COL[b]] - r[_COL[a]]) / 1e3 for r in rows]  # noqa: E731
    parts = {name: {"median_us": statistics.median(v), "mean_us": statistics.fmean(v)}
             for name, a, b in PARTS for v in [us(a, b)]}
    e2e = us("sent", "arrival")
    # Everything but the phase wait: what the goal p50 <= T/2 + 2 RTT leaves 2 RTT for.
    overhead = [t - w for t, w in zip(e2e, us("input_queued_ns", "tick_deadline_ns"))]
    # Written before the previous tick started draining, yet not taken by it: a whole tick lost.
    missed = [(r[_COL["prev_start"]] - r[_COL["sent"]]) / 1e3 for r in rows if r[_COL["sent"]] < r[_COL["prev_start"]]]
    return {"n": len(rows), "period_us": period_ns / 1e3, "parts": parts,
            "e2e_median_us": statistics.median(e2e), "e2e_mean_us": statistics.fmean(e2e),
            "overhead_median_us": statistics.median(overhead), "overhead_mean_us": statistics.fmean(overhead),
            "missed_previous_tick": len(missed),
            "missed_written_before_us": sorted(missed)}


def print_breakdown(title: str, b: dict, rtt_p50_us: float) -> None:
    if not b:
        print(f"  {title}: no rows")
        return
    print(f"  {title} (n={b['n']}, T={b['period_us']:.0f} us): median / mean [us]")
    for name, v in b["parts"].items():
        print(f"      {name:48s} {v['median_us']:9.1f} / {v['mean_us']:9.1f}")
    print(f"      {'= e2e':48s} {b['e2e_median_us']:9.1f} / {b['e2e_mean_us']:9.1f}")
    print(f"      {'e2e minus the phase wait (goal slack 2 RTT = %.0f)' % (2 * rtt_p50_us):48s} "
          f"{b['overhead_median_us']:9.1f} / {b['overhead_mean_us']:9.1f}")
    m = b["missed_written_before_us"]
    print(f"      written before the previous tick began, not taken by it: {len(m)}"
          + (f" (written {m[0]:.0f}..{m[-1]:.0f} us before it)" if m else ""))
