"""The memory section: RSS of a lockstep MuJoCo node and its heap calls per tick, all threads
(bench/alloc_counter.c, LD_PRELOAD)."""

from __future__ import annotations

import os
import re
from pathlib import Path

import node_latency
from openral_client import process
from openral_client.client import HalClient

from sections.context import Run


def node_memory(build: Path, domain: int, out: Path, ticks: int) -> dict:
    count_file = out / "node-allocs.bin"
    count_file.unlink(missing_ok=True)
    env = dict(os.environ, LD_PRELOAD=str(build / "bench" / "alloc_counter.so"), OPENRAL_ALLOC_COUNT_FILE=str(count_file))
    proc = process.start_node(build, domain, "--lockstep", "--backend", "mujoco", env=env)
    try:
        client = HalClient(domain)
        client.wait_matched(timeout=15)
        client.wait_status(lambda s: s.tick == 0)

        def run(first: int, n: int) -> None:
            for t in range(first, first + n):
                client.send_trace(t, cartesian=[[0.0, 0, 0.05 * ((t // 20) % 2 * 2 - 1), 0, 0, 0]], gripper=[0.04],
                                  body_twist=[[0.0, 0, 0, 0, 0, 0]])
                client.wait_status(lambda s, t=t: s.last_applied_trace_id == t, poll_s=0.0002)
                client.received["status"].samples.clear()
                client.received["joint_states"].samples.clear()

        run(1, 50)  # warm-up: DDS buffers and caches reach their steady size
        c0 = int.from_bytes(count_file.read_bytes()[:8], "little")
        run(51, ticks)
        c1 = int.from_bytes(count_file.read_bytes()[:8], "little")
        status = Path(f"/proc/{proc.pid}/status").read_text()
        kib = {k: int(re.search(rf"{k}:\s+(\d+)", status).group(1)) for k in ("VmRSS", "VmHWM")}
        return {"ticks": ticks, "allocs_per_tick": (c1 - c0) / ticks, "rss_kib": kib["VmRSS"], "hwm_kib": kib["VmHWM"]}
    finally:
        node_latency.stop_node(proc)


def run(ctx: Run) -> dict:
    mem = node_memory(ctx.build, ctx.domain + 6, ctx.out, 100 if ctx.quick else 500)
    ctx.table.row("node RSS (lockstep MuJoCo episode)", f"{mem['rss_kib'] / 1024:.1f} MiB (peak {mem['hwm_kib'] / 1024:.1f})")
    ctx.table.row("heap calls per tick, whole node process", f"{mem['allocs_per_tick']:.1f}",
                  "tick thread itself: 0 (openral_tick_alloc_test)", "DDS de/serialization in the I/O threads")
    return {"node_memory": mem}
