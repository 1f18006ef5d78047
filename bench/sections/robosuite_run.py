"""robosuite 1.5.2 PandaOmron, the peer of the step and episode sections: bench/robosuite_peer.py
in robosuite's own venv (bench/setup_peers.sh)."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def robosuite(mode: str, steps: int) -> dict | None:
    """robosuite_peer.py `mode` ("step" or "episode")'s JSON line; None without robosuite's venv."""
    py = Path(os.environ.get("OPENRAL_ROBOSUITE_VENV", REPO / ".venv-robosuite")) / "bin" / "python"
    if not py.exists():
        return None
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["MUJOCO_GL"] = "disable"
    r = subprocess.run([str(py), str(REPO / "bench" / "robosuite_peer.py"), mode, "--steps", str(steps)],
                       capture_output=True, text=True, env=env, timeout=900)
    if r.returncode != 0:
        raise RuntimeError(f"robosuite_peer {mode} failed:\n{r.stderr[-3000:]}")
    return json.loads(r.stdout.strip().splitlines()[-1])
