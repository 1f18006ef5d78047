"""The motion section: one open-loop 12-D action sequence on robosuite PandaOmron and on
OpenRalEnv, segment by segment (bench/robosuite_motion.py)."""

from __future__ import annotations

import robosuite_motion
from openral_client.process import use_loopback_dds

from sections.context import Run


def run(ctx: Run) -> dict:
    use_loopback_dds()
    venv = robosuite_motion.robosuite_venv()
    if not (venv / "bin" / "python").exists():
        ctx.table.row("same actions, same motion as robosuite", "no .venv-robosuite: bash bench/setup_peers.sh", "",
                      "SKIPPED")
        return {}
    rows = robosuite_motion.compare(venv, str(ctx.build))
    checked = [r for r in rows if r["checked"]]
    bad = [r["segment"] for r in checked if not (r["sign_ok"] and r["magnitude_ok"])]
    signs = sum(r["sign_ok"] for r in checked)
    ctx.table.row("same actions as robosuite: segments within ±20 %", f"{len(checked) - len(bad)}/{len(checked)}",
                  f"sign agrees in {signs}/{len(checked)}", ("outside: " + ", ".join(bad)) if bad else "all")
    return {"robosuite_motion": rows}
