"""The flood section: bench/flood_bench.py's measurement, shorter: a 100 Hz twin node idle, then
flooded by a back-pressured KEEP_ALL writer at 100x nominal (run_flood_bench.sh's default) and
flat out."""

from __future__ import annotations

import tempfile
from pathlib import Path

import flood_bench

from sections.context import Run


def run(ctx: Run) -> dict:
    seconds = 3.0 if ctx.quick else 10.0
    domain = ctx.domain + 5
    exe = ctx.build / "hal_node" / "panda_mobile_hal"
    with tempfile.TemporaryDirectory() as tmp:
        config = flood_bench.node_config(Path(tmp), 100)
        idle = flood_bench.idle_status(exe, config, domain, seconds)
        res = {"lateness_p99_idle_us": idle.lateness_p99_ns / 1e3}
        for name, rate in (("100x", 30000.0), ("flat_out", 0.0)):
            f = res[name] = flood_bench.flood(exe, ctx.build, config, domain + 1, seconds, 100, rate)
            ratio = f["lateness_p99_flood_us"] / max(res["lateness_p99_idle_us"], 1e-3)
            ctx.table.row(
                f"flood {seconds:.0f} s -> 100 Hz node, {'100x nominal' if rate else 'flat out'}",
                f"{f['received_per_s']:.0f} chunks/s received, written {'==' if f['exact'] else '!='} received "
                f"({f['node_received']})",
                f"lateness p99 idle {res['lateness_p99_idle_us']:.0f} -> {f['lateness_p99_flood_us']:.0f} us "
                f"({ratio:.2f}x), RSS drift {f['rss_drift_mib']:.2f} MiB",
                f"{'exact' if f['exact'] else 'NOT exact'}, conservation {'ok' if f['conserved'] else 'BROKEN'}; "
                f"drops {f['dropped']}")
    return {"flood": res}
