"""The end-to-end latency goal at a tick rate, from the ddsperf round trip measured beside it:
p50 <= T/2 + 2 RTT p50 and p99 <= T + 4 RTT p99 (a chunk waits on average half a tick for the
tick that applies it; the rest is the trip there and back). Standard library only: run_all and
write_figures both judge by it."""

from __future__ import annotations


def goals(rate: int, rtt_p50_us: float, rtt_p99_us: float) -> tuple[float, float]:
    """(p50, p99) goal [ms] at `rate` [Hz] for a ddsperf round trip of p50, p99 [us]."""
    t_ms = 1000 / rate
    return t_ms / 2 + 2 * rtt_p50_us / 1e3, t_ms + 4 * rtt_p99_us / 1e3
