"""Rendered frames of the MuJoCo scene at the grasp and at the lift, through the headless
renderer tool (sim_backend/tools, `panda_mobile_render`: EGL or OSMesa, no X server)."""

from __future__ import annotations

import subprocess
from pathlib import Path

import openral_joints  # idl/joints.json: the wire's joints, the order of a tick's position

REPO = Path(__file__).resolve().parents[1]


def _pick(run, phase: str, last: bool):
    rows = [k for k in run.ticks if k.phase == phase]
    if not rows:
        return None
    return rows[-1] if last else rows[len(rows) // 2]


def render_at_phases(args, run, out_dir: Path) -> dict:
    exe = Path(args.build) / "sim_backend" / "tools" / "panda_mobile_render"
    if not exe.exists():
        return {"rendered": False, "why": f"{exe} not built"}
    frames = {"grasp": _pick(run, "CLOSE", last=True), "lift": _pick(run, "HOLD", last=False)}
    csv = out_dir / "frames.csv"
    header = ["name", *openral_joints.NAMES, "obj_x", "obj_y", "obj_z", "obj_qx", "obj_qy", "obj_qz", "obj_qw"]
    lines = [",".join(header)]
    for name, tick in frames.items():
        if tick is not None:
            lines.append(",".join([name, *(f"{v:.6f}" for v in tick.position + tick.object_pose)]))
    csv.write_text("\n".join(lines) + "\n")
    model = REPO / "sim_backend" / "models" / "panda_mobile.xml"
    cmd = [str(exe), "--model", str(model), "--states", str(csv), "--out", str(out_dir), "--check"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        return {"rendered": False, "why": (r.stderr or r.stdout).strip()[-400:]}
    return {"rendered": True, **{n: str(out_dir / f"{n}.png") for n, t in frames.items() if t is not None}}
