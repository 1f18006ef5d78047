"""The e2e section: the C++ and Python clients' end-to-end latency against the ddsperf round
trip, at 100 and 500 Hz, each split into its parts (bench/e2e_breakdown.py); the same with the
node spinning, with idle CPUs polling, and with the tick on a CPU of its own."""

from __future__ import annotations

import json
import os
import statistics
import subprocess
from pathlib import Path

import node_latency
from e2e_breakdown import breakdown, print_breakdown
from e2e_goal import goals

from sections.context import Run
from sections.lateness import SPIN_US

# Over the time a timer wake-up from a halted vCPU takes on the measured host (docs/benchmarks.md):
# no tick of the tick-core rows sleeps into it.
TICK_CORE_SPIN_US = 100
# The tick-core layout: the tick thread alone on one CPU, the node's DDS threads and the policy on the other.
TICK_CPU, REST_CPU = 1, 0


def e2e_cpp(build: Path, domain: int, rate: int, traces: int, node: tuple = (), client: str = "", chunks: int = 3,
            prefix: tuple = ()) -> dict:
    """bench/e2e_client (or `client`) against a twin node: its JSON line, with per-trace rows.
    `node` = (executable, *extra args) replaces the build's node with its default options;
    `chunks` 3 = a trace of three typed chunks, 1 = one CARTESIAN_DELTA chunk; `prefix` runs
    both node and client under it (e.g. taskset)."""
    exe, *extra = node or (build / "hal_node" / "panda_mobile_hal",)
    proc = node_latency.start_node(Path(exe), domain, rate, *extra, prefix=prefix)
    try:
        r = subprocess.run([*prefix, client or str(build / "bench" / "e2e_client"), "--domain", str(domain), "--rate", str(rate),
                            "--traces", str(traces), "--chunks", str(chunks)], capture_output=True, text=True, timeout=300)
        return json.loads(r.stdout.strip().splitlines()[-1])
    finally:
        node_latency.stop_node(proc)


def run(ctx: Run) -> dict:
    row, build, domain = ctx.table.row, ctx.build, ctx.domain
    traces = 100 if ctx.quick else 400
    res: dict = {}
    rtt_med, rtt_p99 = node_latency.ddsperf_floor(10, domain + 1)
    res["ddsperf_rtt_us"] = {"p50": rtt_med, "p99": rtt_p99}
    row("ddsperf round trip p50/p99", "", f"{rtt_med:.0f} / {rtt_p99:.0f} us", "RTT of the goal")
    ws_med, ws_p99 = node_latency.ddsperf_floor(10, domain + 1, "waitset")
    res["ddsperf_rtt_waitset_us"] = {"p50": ws_med, "p99": ws_p99}
    row("ddsperf round trip p50/p99, waitset mode", "", f"{ws_med:.0f} / {ws_p99:.0f} us",
        "an app thread wakes per sample, as in node and clients")
    res["e2e"] = {}
    blocks = []
    # The C++ client stratifies its phases over the tick grid (bench/e2e_client.cpp), and takes 5x
    # the traces, so its p50 is not a draw of a few hundred phases.
    cpp_traces = 5 * traces

    def cpp_run(domain: int, rate: int, *node_args: str, chunks: int = 3, prefix: tuple = ()) -> dict:
        """e2e_cpp against the build's node with `node_args`, its rows split by e2e_breakdown."""
        node = (build / "hal_node" / "panda_mobile_hal", *node_args) if node_args else ()
        r = e2e_cpp(build, domain, rate, cpp_traces, node, chunks=chunks, prefix=prefix)
        r["breakdown"] = breakdown(r.pop("rows", []), 1e9 / rate)
        return r

    def report(label: str, r: dict, rate: int, rtt: tuple) -> None:
        """One table row for client run `r` (p50_ms, p99_ms, n, breakdown), judged against the
        goals of round trip `rtt`, and its breakdown block."""
        goal50, goal99 = goals(rate, *rtt)
        met50, met99 = r["p50_ms"] <= goal50, r["p99_ms"] <= goal99
        b = r["breakdown"]
        row(f"{label} p50/p99", f"{r['p50_ms']:.2f} / {r['p99_ms']:.2f} ms (n={r['n']})",
            f"goal {goal50:.2f} / {goal99:.2f} ms",
            ("met" if met50 and met99 else f"p50 {'met' if met50 else 'NOT met'}, p99 {'met' if met99 else 'NOT met'}")
            + (f"; lateness {b['parts']['tick wake-up lateness']['median_us']:.0f} us, beyond the phase wait "
               f"{b['overhead_median_us']:.0f} us (2 RTT = {2 * rtt[0]:.0f})" if b else ""))
        blocks.append((label, b, rtt[0]))

    def tick_core(domain: int, held_rtt: tuple) -> None:
        """The real-time layout (docs/realtime.md) on 2 CPUs: the tick alone on CPU 1,
        spinning to its deadline; the node's DDS threads and the policy on CPU 0; idle CPUs poll."""
        for ping, pong in ((REST_CPU, REST_CPU), (REST_CPU, TICK_CPU)):
            with node_latency.cpu_dma_latency(0):
                r = node_latency.ddsperf_floor(10, domain, cpus=(ping, pong))
            res[f"ddsperf_rtt_cpu_dma_latency_0_cpus_{ping}{pong}_us"] = {"p50": r[0], "p99": r[1]}
            row(f"ddsperf round trip p50/p99, polling, ping/pong on CPUs {ping}/{pong}",
                "", f"{r[0]:.0f} / {r[1]:.0f} us", "context; the rows below take the unpinned RTT")
        for rate in (100, 500):
            r = res["e2e"][f"{rate}_tick_core"] = cpp_run(
                domain, rate, "--cpu", str(TICK_CPU), "--spin-us", str(TICK_CORE_SPIN_US), "--cpu-dma-latency-us", "0",
                prefix=("taskset", "-c", str(REST_CPU)))
            report(f"e2e {rate} Hz, C++ client, tick alone on CPU {TICK_CPU}, rest on CPU {REST_CPU}", r, rate, held_rtt)

    rtt = (rtt_med, rtt_p99)
    for rate in (100, 500):
        cpp = cpp_run(domain + 2, rate)
        py_rows: list = []
        py = node_latency.end_to_end(build / "hal_node" / "panda_mobile_hal", domain + 3, rate, traces, rows=py_rows)
        py_r = {"n": len(py), "p50_ms": statistics.median(py), "p99_ms": node_latency.percentile(py, 0.99),
                "breakdown": breakdown(py_rows, 1e9 / rate)}
        goal50, goal99 = goals(rate, *rtt)
        res["e2e"][rate] = {"cpp": cpp, "python": py_r, "goal_p50_ms": goal50, "goal_p99_ms": goal99}
        report(f"e2e {rate} Hz, C++ client", cpp, rate, rtt)
        report(f"e2e {rate} Hz, Python client (PolicyLink)", py_r, rate, rtt)
    # The tick's wake-up lateness spun away (--spin-us): what it buys with the policy on the same 2 cores.
    spin = res["e2e"]["500_spin"] = cpp_run(domain + 7, 500, "--spin-us", str(SPIN_US))
    report(f"e2e 500 Hz, C++ client, node --spin-us {SPIN_US}", spin, 500, rtt)
    # Idle CPUs held to poll (the node's --cpu-dma-latency-us 0, cyclictest's default): no wake-up
    # from a halted vCPU on either side. The goal's RTT is measured under the same hold.
    with node_latency.cpu_dma_latency(0) as held:
        held_rtt = node_latency.ddsperf_floor(10, domain + 1) if held else None
    if held_rtt is None:
        row("e2e, node --cpu-dma-latency-us 0", "", "", "skipped: /dev/cpu_dma_latency not writable (needs root)")
    else:
        res["ddsperf_rtt_cpu_dma_latency_0_us"] = {"p50": held_rtt[0], "p99": held_rtt[1]}
        row("ddsperf round trip p50/p99, idle CPUs polling", "", f"{held_rtt[0]:.0f} / {held_rtt[1]:.0f} us",
            "RTT of the goal of the rows below")
        # Three typed chunks are three packets into the node's receive thread; a single-surface
        # policy (one chunk per trace) sends one, as ddsperf does.
        for chunks, rate in ((3, 100), (3, 500), (1, 100), (1, 500)):
            r = res["e2e"][f"{rate}_{chunks}chunk_cpu_dma_latency_0"] = cpp_run(
                domain + 8, rate, "--cpu-dma-latency-us", "0", chunks=chunks)
            report(f"e2e {rate} Hz, C++ client, {chunks}-chunk traces, node --cpu-dma-latency-us 0", r, rate, held_rtt)
        if (os.cpu_count() or 1) >= 2:
            tick_core(domain + 9, held_rtt)
        else:
            row("e2e, the tick on a core of its own", "", "", "skipped: needs 2 CPUs")
    print("  where the e2e time goes (bench/e2e_breakdown.py):")
    for title, b, rtt_p50 in blocks:
        print_breakdown(title, b, rtt_p50)
    return res
