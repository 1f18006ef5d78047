"""`pick_demo.py --robots N`: N namespaced HAL nodes (/robot1 .. /robotN) on one DDS domain,
each with its own policy client picking its own kettle, and one combined summary.

Every robot runs the single-robot demo (`run_demo`) in a thread of its own with a copy of the
arguments that differs only in the namespace and the output folder, so the namespaces are the
only thing keeping the robots apart: a command to one reaching another, or their joint_states
interleaving, would make the per-robot pick fail.
"""

from __future__ import annotations

import copy
import json
import threading
import time
from pathlib import Path

import pick_demo


def run_fleet(args, run_demo) -> int:
    if args.no_node or args.namespace not in ("", "/"):
        raise SystemExit("pick_demo: --robots N starts its own nodes under /robot1../robotN "
                         "(no --no-node, no --namespace)")
    out = Path(args.out)
    results: dict[str, int] = {}
    errors: dict[str, str] = {}

    # Every client is made here, one after the other, before any node exists: a participant made
    # in one thread while another's discovery listener fires can deadlock the cyclonedds binding
    # (its calls keep the GIL), and nothing matches before the nodes start.
    from hal_client import HalClient
    clients = {i: HalClient(args.domain, namespace=f"/robot{i}") for i in range(1, args.robots + 1)}

    def one(i: int) -> None:
        a = copy.copy(args)
        a.robots = 1
        a.namespace = f"/robot{i}"
        a.out = str(out / f"robot{i}")
        a.plot = None if args.no_plot else str(Path(a.out) / f"pick-{args.backend}.png")
        a.frames = False  # one GL renderer per robot would only slow the fleet down
        a.record = None if not args.record else str(Path(args.record).with_name(f"{Path(args.record).name}-robot{i}"))
        pick_demo._log_prefix.value = f"[/robot{i}] "
        try:
            results[a.namespace] = run_demo(a, clients[i])
        except Exception as exc:  # a robot's failure is reported in the summary, not a crash
            errors[a.namespace] = repr(exc)
            results[a.namespace] = 1

    t0 = time.monotonic()
    threads = [threading.Thread(target=one, args=(i,), name=f"robot{i}") for i in range(1, args.robots + 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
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
    pick_demo._log_prefix.value = ""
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
