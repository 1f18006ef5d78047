"""`pick_demo.py --robots N`: N namespaced HAL nodes (/robot1 .. /robotN) on one DDS domain,
each with its own policy client picking its own kettle, and one combined summary.

Every robot runs the single-robot demo (`pick_demo.py --namespace /robotI`) as a process of its
own with the same arguments but the namespace and the output folder, so the namespaces are the
only thing keeping the robots apart: a command to one reaching another, or their joint_states
interleaving, would make the per-robot pick fail or its node's accounting disagree.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import pick_demo


def run_fleet(args) -> int:
    if args.no_node or args.namespace not in ("", "/"):
        raise SystemExit("pick_demo: --robots N starts its own nodes under /robot1../robotN "
                         "(no --no-node, no --namespace)")
    out = Path(args.out)
    # One process per robot, each the single-robot demo with its own client: the cyclonedds
    # Python binding is not safe with several participants driven from threads of one process
    # (shared serializer buffers, and a hang seen under CI), and separate policies are what a
    # fleet runs anyway.
    script = Path(__file__).resolve().parent / "pick_demo.py"
    results: dict[str, int] = {}
    errors: dict[str, str] = {}
    t0 = time.monotonic()
    procs = {}
    for i in range(1, args.robots + 1):
        cmd = [sys.executable, str(script), "--backend", args.backend, "--build", args.build, "--domain",
               str(args.domain), "--rate", str(args.rate), "--namespace", f"/robot{i}", "--out", str(out / f"robot{i}"),
               "--no-frames", "--no-gifs", "--max-seconds", str(args.max_seconds)]
        cmd += ["--no-plot"] if args.no_plot else []
        cmd += ["--lockstep"] if getattr(args, "lockstep", False) else []
        cmd += ["--record", f"{args.record}-robot{i}"] if args.record else []
        procs[f"/robot{i}"] = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    for ns, proc in procs.items():
        try:
            text, _ = proc.communicate(timeout=args.max_seconds + 60)
        except subprocess.TimeoutExpired:
            proc.kill()
            text, _ = proc.communicate()
            errors[ns] = "timed out"
        for line in text.splitlines():
            pick_demo.log(f"[{ns}] {line}")
        results[ns] = proc.returncode
    wall = time.monotonic() - t0

    rows = []
    for i in range(1, args.robots + 1):
        ns = f"/robot{i}"
        path = out / f"robot{i}" / f"summary-{args.backend}-robot{i}.json"
        s = json.loads(path.read_text()) if path.exists() else {}
        # A fleet robot succeeds when it picked up its kettle and its node accounted for exactly
        # the chunks its own policy sent (cross-talk would break that). A trace superseded because
        # a loaded host delayed the policy is reported, not failed: it is the HAL's receding-horizon
        # rule at work, not a fleet problem.
        lifted = (s.get("lift_m") or {}).get("after_drive_back", 0.0) >= pick_demo.LIFT_REQUIRED
        exact = s.get("chunks_sent") == s.get("chunks_received") and bool(s.get("conserved"))
        success = lifted and exact and bool(s.get("one_physics_step_per_tick")) if args.backend == "mujoco" \
            else results.get(ns) == 0
        rows.append({"namespace": ns, "success": success, "result": s.get("result", errors.get(ns, "?")),
                     "lift_cm": round((s.get("lift_m") or {}).get("after_drive_back", 0.0) * 100, 1),
                     "chunks_sent": s.get("chunks_sent"), "chunks_received": s.get("chunks_received"),
                     "chunks_applied": s.get("chunks_applied"), "dropped": s.get("dropped"),
                     "conserved": s.get("conserved"), "ticks": s.get("ticks")})
    ok = all(r["success"] for r in rows)
    pick_demo.log("=" * 78)
    pick_demo.log(f"FLEET RESULT: {'SUCCESS' if ok else 'FAILURE'} - {sum(r['success'] for r in rows)}/{len(rows)} "
                  f"robots picked up their kettle, one domain ({args.domain}), {wall:.1f} s wall")
    for r in rows:
        pick_demo.log(f"  {r['namespace']:9s} {'ok  ' if r['success'] else 'FAIL'} lift {r['lift_cm']:5.1f} cm, chunks sent "
                      f"{r['chunks_sent']} received {r['chunks_received']} applied {r['chunks_applied']} dropped "
                      f"{r['dropped'] or 0}, conservation {'ok' if r['conserved'] else 'BROKEN'} - {r['result']}")
    (out / f"summary-fleet-{args.backend}.json").write_text(json.dumps({"success": ok, "robots": rows,
                                                                         "wall_s": round(wall, 1)}, indent=2))
    return 0 if ok else 1
