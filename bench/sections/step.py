"""The step section: MujocoBackend.step against bare mj_step (bench_backend_step.cpp), and our
20 Hz control step against robosuite's env.step."""

from __future__ import annotations

import cpp_bench

from sections.context import Run
from sections.robosuite_run import robosuite


def backend_step(build) -> dict:
    """bench_backend_step's results by rate ("20Hz", "500Hz")."""
    return {r.pop("rate"): r for r in cpp_bench.results(build / "bench" / "bench_backend_step", "20")}


def run(ctx: Run) -> dict:
    row = ctx.table.row
    b = backend_step(ctx.build)
    for rate, x in b.items():
        row(f"backend step {rate} ({x['substeps']} substeps) med/p99", f"{x['step_med_us']:.0f} / {x['step_p99_us']:.0f} us",
            f"mj_step {x['floor_med_us']:.0f} / {x['floor_p99_us']:.0f} us (held {x['held_med_us']:.0f})",
            f"{x['overhead_pct']:+.1f} % vs floor, {x['overhead_held_pct']:+.1f} % vs held")
    rs = robosuite("step", 100 if ctx.quick else 400)
    ours20 = b["20Hz"]["step_med_us"]
    if rs:
        row("20 Hz control step med/p99 (OSC, 25 substeps)", f"{ours20:.0f} / {b['20Hz']['step_p99_us']:.0f} us",
            f"robosuite {rs['robosuite']} env.step {rs['median_us']:.0f} / {rs['p99_us']:.0f} us",
            f"ours {rs['median_us'] / ours20:.1f}x faster")
    else:
        row("20 Hz control step (robosuite peer)", f"{ours20:.0f} us", "no .venv-robosuite: bash bench/setup_peers.sh",
            "SKIPPED")
    return {"backend_step": b, "robosuite_step": rs}
