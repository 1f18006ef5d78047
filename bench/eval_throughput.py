"""Episodes per hour of `openral-eval` (the built-in scripted pick, lockstep MuJoCo nodes) with K
robots in parallel, for each K given: the wall time of the whole command, node start-up and
process start included, as a user sees it.

  .venv/bin/python bench/eval_throughput.py [--episodes 8] [--robots 1,2] [--seed 0]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def run(episodes: int, robots: int, seed: int, build: str | None, cameras: str) -> dict:
    with tempfile.TemporaryDirectory(prefix="openral-eval-bench-") as tmp:
        summary = Path(tmp) / "summary.json"
        cmd = [sys.executable, "-m", "openral_client.eval", "--episodes", str(episodes), "--seed", str(seed),
               "--robots", str(robots), "--summary", str(summary), "--no-progress", "--cameras", cameras]
        cmd += ["--build", build] if build else []
        t0 = time.monotonic()
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=3600)
        wall = time.monotonic() - t0
        if r.returncode != 0 or not summary.exists():
            raise RuntimeError(f"openral-eval failed ({r.returncode}): {r.stdout[-1500:]} {r.stderr[-1500:]}")
        s = json.loads(summary.read_text())
    steps = sum(e["steps"] for e in s["episodes"])
    return {"robots": robots, "episodes": s["episodes_run"], "successes": s["successes"], "command_wall_s": wall,
            "episodes_per_hour": s["episodes_run"] / wall * 3600, "eval_wall_s": s["wall_s"],
            "episodes_per_hour_after_start": s["episodes_per_hour"], "steps": steps, "steps_per_s": steps / wall}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--episodes", type=int, default=8)
    ap.add_argument("--robots", default="1,2", help="comma-separated K values")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--build", default=os.environ.get("OPENRAL_BUILD_DIR"))
    ap.add_argument("--cameras", default="none",
                    help="openral-eval --cameras: none (the scripted pick reads no images), auto, or a,b")
    ap.add_argument("--json", type=Path, default=None, help="also write the rows here")
    args = ap.parse_args()
    rows = [run(args.episodes, int(k), args.seed, args.build, args.cameras) for k in args.robots.split(",")]
    print(f"openral-eval throughput: {args.episodes} episodes of the scripted pick, lockstep MuJoCo, cameras "
          f"{args.cameras}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}")
    print("| robots (K) | episodes | successes | wall [s] | episodes/hour | steps/s |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['robots']} | {r['episodes']} | {r['successes']} | {r['command_wall_s']:.1f} | "
              f"{r['episodes_per_hour']:.0f} | {r['steps_per_s']:.0f} |")
    print(f"reproduce: .venv/bin/python bench/eval_throughput.py --episodes {args.episodes} --robots {args.robots} "
          f"--cameras {args.cameras}")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
