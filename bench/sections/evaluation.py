"""The eval section: openral-eval's episodes per hour with K = 1 and 2 lockstep nodes, and with
one batched policy over B = 2 envs (bench/eval_throughput.py)."""

from __future__ import annotations

import eval_throughput

from sections.context import Run


def run(ctx: Run) -> dict:
    episodes, build = 4 if ctx.quick else 40, str(ctx.build)
    res = [eval_throughput.run(episodes, k, 0, build, "none") for k in (1, 2)]
    res.append(eval_throughput.run(episodes, 1, 0, build, "none", 2, "openral_client.policies:BatchedScriptedPick"))
    for r in res:
        how = f"B = {r['batch_size']} (one batched policy)" if r["batch_size"] > 1 else f"K = {r['robots']}"
        ctx.table.row(f"openral-eval, {how}, {r['episodes']} scripted picks", f"{r['episodes_per_hour']:.0f} episodes/h",
                      f"{r['steps_per_s']:.0f} steps/s, wall {r['command_wall_s']:.0f} s",
                      f"{r['successes']}/{r['episodes']} succeeded")
    return {"eval": res}
