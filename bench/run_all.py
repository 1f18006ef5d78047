"""Every benchmark figure in one run, peers side by side: one table on stdout, one JSON file.

  bash bench/run_all.sh [--quick] [--json out/bench.json]

Figures (bench/README.md explains each): backend step vs bare mj_step; robosuite 1.5.2
PandaOmron env.step; closed-loop episode throughput (lockstep node over DDS vs a plain
robosuite loop); end-to-end latency from C++ and Python vs the ddsperf round trip; tick
lateness at 500 Hz and 1 kHz, idle and under stress-ng; flood throughput; RSS and heap calls
per tick of the node process; rendered cameras; openral-eval's episodes per hour; OpenRalEnv.step
and the K = 2 vector env against the in-process floors; the same 12-D actions on robosuite
PandaOmron and on OpenRalEnv.
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
os.environ["CYCLONEDDS_URI"] = (REPO / "config" / "cyclonedds-loopback.xml").as_uri()

from sections.context import Run  # noqa: E402
from sections.table import Table  # noqa: E402

# --only's names -> the module of bench/sections that measures them, in the order they run. A
# section is imported only when it runs: some need what others do not (robosuite's venv, gymnasium).
SECTIONS = {"step": "step", "episode": "episode", "memory": "memory", "e2e": "e2e", "lateness": "lateness",
            "flood": "flood", "cameras": "cameras", "eval": "evaluation", "policy": "policy", "motion": "motion"}


def machine() -> dict:
    cpu = next((line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                if line.startswith("model name")), platform.processor())
    git = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    return {"cpu": cpu, "cores": os.cpu_count(), "kernel": platform.release(),
            "preempt_rt": "PREEMPT_RT" in platform.version(), "python": platform.python_version(),
            "load_avg_at_start": os.getloadavg(), "git": git, "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.environ.get("OPENRAL_BUILD_DIR", str(REPO / "build")))
    ap.add_argument("--domain", type=int, default=180)
    ap.add_argument("--json", default=str(REPO / "out" / "bench.json"))
    ap.add_argument("--quick", action="store_true", help="short runs (lateness 5 s, 100 traces): a smoke test")
    ap.add_argument("--only", default="", help="comma list of sections to run: " + ",".join(SECTIONS))
    a = ap.parse_args()
    only = [s for s in a.only.split(",") if s]
    unknown = [s for s in only if s not in SECTIONS]
    if unknown:
        ap.error(f"--only: no section {', '.join(unknown)} (sections: {','.join(SECTIONS)})")
    out = Path(a.json).parent
    out.mkdir(parents=True, exist_ok=True)
    ctx = Run(build=Path(a.build), domain=a.domain, quick=a.quick, out=out, table=Table())
    res: dict = {"machine": machine(), "command": " ".join(["bash bench/run_all.sh", *(["--quick"] if a.quick else []),
                                                              *([f"--only {a.only}"] if a.only else [])])}
    print(f"# openral HAL benchmark - {res['machine']['cpu']}, {res['machine']['cores']} cores, "
          f"kernel {res['machine']['kernel']}, load {res['machine']['load_avg_at_start'][0]:.1f}")
    ctx.table.header()
    for name, module in SECTIONS.items():
        if not only or name in only:
            res.update(importlib.import_module(f"sections.{module}").run(ctx))
    res["table"] = ctx.table.as_json()
    Path(a.json).write_text(json.dumps(res, indent=2, default=str))
    print(f"wrote {a.json}; reproduce: {res['command']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
