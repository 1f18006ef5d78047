"""The lateness section: the tick's wake-up lateness at 500 Hz and 1 kHz, idle and under
stress-ng on every CPU, and at 500 Hz with the node spinning to its deadline."""

from __future__ import annotations

import os
import shutil
import subprocess
import time
from pathlib import Path

import node_latency

from sections.context import Run

# The node's --spin-us of the spinning rows (here and in the e2e section): somewhat over the
# tick's median wake-up lateness on the measured host (docs/benchmarks.md).
SPIN_US = 60


def lateness(build: Path, domain: int, rate: int, seconds: int, load: bool, extra: tuple = ()) -> dict:
    stress = None
    if load:
        stress = subprocess.Popen(["stress-ng", "--cpu", str(os.cpu_count()), "--timeout", f"{seconds + 10}s", "--quiet"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(1)
    try:
        return node_latency.lateness(build / "hal_node" / "panda_mobile_hal", domain, rate, seconds, list(extra))
    finally:
        if stress:
            stress.terminate()
            stress.wait(timeout=15)


def run(ctx: Run) -> dict:
    row = ctx.table.row
    seconds = 5 if ctx.quick else 30
    res = {}
    have_stress = shutil.which("stress-ng") is not None
    spin = ("--spin-us", str(SPIN_US))
    for key, rate, load, extra in (("500", 500, False, ()), ("500_loaded", 500, True, ()),
                                   ("1000", 1000, False, ()), ("1000_loaded", 1000, True, ()),
                                   ("500_spin", 500, False, spin)):
        if load and not have_stress:
            row(f"tick lateness {rate} Hz, loaded", "no stress-ng: bash bench/setup_peers.sh", "", "SKIPPED")
            continue
        r = res[key] = lateness(ctx.build, ctx.domain + 4, rate, seconds, load, extra)
        row(f"tick lateness {rate} Hz x {seconds} s, {'stress-ng all CPUs' if load else 'idle'}"
            + (f", --spin-us {SPIN_US}" if extra else ""),
            f"p50 {r['p50_us']:.0f} p99 {r['p99_us']:.0f} max {r['max_us']:.0f} us",
            f"overruns {r['overruns']}, missed {r['missed']}", f"work p99 {r['work_p99_us']:.0f} us"
            + (f"; the spin costs {SPIN_US * rate / 1e4:.0f} % of a core" if extra else ""))
    return {"lateness": res}
