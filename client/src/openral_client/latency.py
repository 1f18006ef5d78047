"""Per-trace end-to-end latency from what a run recorded: its statuses (which trace each tick
applied) and when each tick's joint_states arrived. No DDS: the policy link and the pure-Python
client both feed it."""

from __future__ import annotations


def first_tick_stamps(statuses) -> dict[int, int]:
    """Trace id -> sim-time stamp of the first tick whose rows came from it."""
    first: dict[int, int] = {}
    for s in statuses:
        if s.trace_id:
            first.setdefault(s.trace_id, s.sim_time_ns)
    return first


def trace_latencies_ms(sent_at: dict[int, int], first_stamp: dict[int, int], js_arrival: dict[int, int]) -> list:
    """End-to-end latency per trace [ms]: last chunk written (monotonic ns) -> arrival of the
    joint_states stamped with the tick that applied it. Traces never applied are left out."""
    out = []
    for trace, sent in sent_at.items():
        stamp = first_stamp.get(trace)
        if stamp is not None and stamp in js_arrival:
            out.append((js_arrival[stamp] - sent) / 1e6)
    return out
