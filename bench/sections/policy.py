"""The policy section: OpenRalEnv.step and the K = 2 vector env against the in-process floors
(bench/env_step.py)."""

from __future__ import annotations

import env_step

from sections.context import Run


def run(ctx: Run) -> dict:
    row = ctx.table.row
    r = env_step.measure(ctx.build, 100 if ctx.quick else 300, 1 if ctx.quick else 3)
    m = r["median_steps_per_s"]
    row("OpenRalEnv.step, no cameras (PolicyLink)", f"{m['env']:.0f} steps/s",
        f"MujocoBackend.step in-process {m['floor']:.0f} steps/s",
        f"{r['env_vs_floor']:.2f} of the floor ({'>= 0.7: met' if r['env_vs_floor'] >= 0.7 else '< 0.7: NOT met'})")
    row(f"OpenRalEnv.step, {r['cameras']} x 128² cameras", f"{m['env_cameras']:.0f} steps/s",
        f"physics + render floor {r['render_floor_steps_per_s']:.0f} steps/s",
        f"{r['env_cameras_vs_render_floor']:.2f} of the floor "
        f"({'>= 0.6: met' if r['env_cameras_vs_render_floor'] >= 0.6 else '< 0.6: NOT met'})")
    row("OpenRalVectorEnv K = 2, total", f"{m['vector2']:.0f} steps/s", f"one env beside it {m['env_beside_vector']:.0f}",
        f"{r['vector2_vs_one_env']:.2f}x ({'>= 1.6x: met' if r['vector2_vs_one_env'] >= 1.6 else '< 1.6x: NOT met'})")
    row("its 2 PolicyLinks alone (no env)", f"{m['links2']:.0f} steps/s", f"one link beside them {m['link_beside_links']:.0f}",
        f"{r['links2_vs_one_link']:.2f}x (the transport's ceiling for the row above)")
    return {"policy_loop": r}
