"""The episode section: the closed-loop pick (demo/pick_demo.py, lockstep, policy over DDS) twice,
its speed against a plain robosuite loop and its trajectory digest against its own second run."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from sections.context import Run
from sections.robosuite_run import robosuite

REPO = Path(__file__).resolve().parents[2]


def lockstep_episode(build: Path, domain: int, out: Path) -> dict:
    """The demo's summary-mujoco.json of one lockstep run."""
    r = subprocess.run([sys.executable, str(REPO / "demo" / "pick_demo.py"), "--lockstep", "--build", str(build),
                        "--domain", str(domain), "--out", str(out), "--no-plot", "--no-frames", "--no-gifs"],
                       capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        raise RuntimeError("lockstep demo failed:\n" + r.stdout[-3000:] + r.stderr[-2000:])
    return json.loads((out / "summary-mujoco.json").read_text())


def run(ctx: Run) -> dict:
    row = ctx.table.row
    ep = lockstep_episode(ctx.build, ctx.domain, ctx.out / "lockstep")
    again = lockstep_episode(ctx.build, ctx.domain, ctx.out / "lockstep-again")
    e = ep["episode"]
    rse = robosuite("episode", 400)
    row("closed-loop pick episode (policy over DDS)",
        f"{e['ticks_per_s']:.0f} ticks/s = {e['speed_x_real_time']:.1f}x RT",
        f"robosuite loop {rse['ticks_per_s']:.0f} ticks/s = {rse['speed_x_real_time']:.1f}x RT" if rse else "SKIPPED",
        f"{'>= 10x RT: met' if e['speed_x_real_time'] >= 10 else '< 10x RT: NOT met'}; {ep['result']}"
        + (f"; robosuite lift {rse['lift_m'] * 100:.0f} cm" if rse else ""))
    same = ep["joint_states_sha256"] == again["joint_states_sha256"]
    row("lockstep joint_states sha256, two runs", ep["joint_states_sha256"]["digest"][:16] + "...",
        f"{again['joint_states_sha256']['digest'][:16]}... ({ep['joint_states_sha256']['ticks']} ticks)",
        "identical" if same else "DIFFERENT")
    return {"lockstep_episode": ep, "lockstep_episode_again": again, "robosuite_episode": rse}
