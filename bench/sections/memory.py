"""The memory section: RSS of a lockstep MuJoCo node and its heap calls per tick, all threads
(bench/alloc_counter.c, LD_PRELOAD)."""

from __future__ import annotations

import os
import re
from pathlib import Path

import node_latency
import openral_hal
from openral_client import process

from sections.context import Run


def node_memory(build: Path, domain: int, out: Path, ticks: int) -> dict:
    count_file = out / "node-allocs.bin"
    count_file.unlink(missing_ok=True)
    env = dict(os.environ, LD_PRELOAD=str(build / "bench" / "alloc_counter.so"), OPENRAL_ALLOC_COUNT_FILE=str(count_file))
    # Without history a link keeps a bounded window of ticks: this process stays flat too.
    link = openral_hal.PolicyLink(domain, robot_yaml=str(node_latency.ROBOT_YAML))
    proc = process.start_node(build, domain, "--lockstep", "--backend", "mujoco", env=env)
    try:
        if not link.wait_matched(15.0) or link.wait_status("any", 0, 15.0) is None:
            raise TimeoutError("the link found no lockstep node, or no status of it")

        def run(first: int, n: int) -> None:
            for t in range(first, first + n):
                # The arm's z delta flips sign every 20 traces, so the episode moves and stays in reach.
                link.send([0.0, 0, 0, 0, 0, 0.05 * ((t // 20) % 2 * 2 - 1), 0, 0, 0, 0.04], t)
                if link.wait_status("applied", t, 10.0) is None:
                    raise TimeoutError(f"trace {t} not applied within 10 s")

        run(1, 50)  # warm-up: DDS buffers and caches reach their steady size
        c0 = int.from_bytes(count_file.read_bytes()[:8], "little")
        run(51, ticks)
        c1 = int.from_bytes(count_file.read_bytes()[:8], "little")
        status = Path(f"/proc/{proc.pid}/status").read_text()
        kib = {k: int(re.search(rf"{k}:\s+(\d+)", status).group(1)) for k in ("VmRSS", "VmHWM")}
        return {"ticks": ticks, "allocs_per_tick": (c1 - c0) / ticks, "rss_kib": kib["VmRSS"], "hwm_kib": kib["VmHWM"]}
    finally:
        link.close()
        node_latency.stop_node(proc)


def run(ctx: Run) -> dict:
    mem = node_memory(ctx.build, ctx.domain + 6, ctx.out, 100 if ctx.quick else 500)
    ctx.table.row("node RSS (lockstep MuJoCo episode)", f"{mem['rss_kib'] / 1024:.1f} MiB (peak {mem['hwm_kib'] / 1024:.1f})")
    ctx.table.row("heap calls per tick, whole node process", f"{mem['allocs_per_tick']:.1f}",
                  "tick thread itself: 0 (openral_tick_alloc_test)", "DDS de/serialization in the I/O threads")
    return {"node_memory": mem}
