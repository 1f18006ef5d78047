"""Running a C++ benchmark of bench/ and reading its results: one JSON object a line on its
stderr (bench/json_line.hpp); its table on stdout is for people and is not parsed."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path


def results(exe: Path, *args: str, timeout: float = 900) -> list[dict]:
    """Every JSON line `exe args` printed to stderr. @raises RuntimeError if it failed or printed none."""
    r = subprocess.run([str(exe), *args], capture_output=True, text=True, timeout=timeout)
    rows = [json.loads(line) for line in r.stderr.splitlines() if line.startswith("{")]
    if r.returncode != 0 or not rows:
        raise RuntimeError(f"{exe.name} {' '.join(args)}: exit {r.returncode}, {len(rows)} results:\n"
                           + r.stdout[-2000:] + r.stderr[-2000:])
    return rows
