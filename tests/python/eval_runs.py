"""openral-eval as the evaluation tests run it: three episodes from seed 40 without cameras, in a
process of its own, and the part of an episode's result that must not depend on how it ran."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

OUTCOME = ("episode", "seed", "steps", "success", "task_progress", "digest")


def run_eval(build_dir: Path, tmp_path: Path, name: str, *args: str, ok: bool = True, env: dict | None = None) -> dict:
    """`python -m openral_client.eval ... *args`; @return its summary JSON (exit 0 unless not `ok`)."""
    summary = tmp_path / f"{name}.json"
    r = subprocess.run([sys.executable, "-m", "openral_client.eval", "--episodes", "3", "--seed", "40",
                        "--cameras", "none", "--build", str(build_dir), "--no-progress", "--summary", str(summary),
                        *args], capture_output=True, text=True, timeout=200, env=env)
    assert (r.returncode == 0) == ok, r.stdout + r.stderr
    return json.loads(summary.read_text())


def outcomes(summary: dict, keys: tuple = OUTCOME) -> list:
    """Each episode's `keys`, in episode order."""
    return [tuple(e[k] for k in keys) for e in summary["episodes"]]
