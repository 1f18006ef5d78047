"""Episodes per hour of `openral-eval` (the built-in scripted pick, lockstep MuJoCo nodes) with K
robots in parallel, for each K given: the wall time of the whole command, node start-up and
process start included, as a user sees it.

  .venv/bin/python bench/eval_throughput.py [--episodes 8] [--robots 1,2] [--seed 0] [--batch-sizes 2]
  # paired against another checkout's client (e.g. the parent commit's, `git worktree add`), on
  # this build's node, or on that checkout's own build (its node and module: the commit as a whole):
  .venv/bin/python bench/eval_throughput.py --robots 1 --pairs 3 --baseline /tmp/parent/client/src [--floor]
  .venv/bin/python bench/eval_throughput.py --robots 1 --pairs 3 --baseline /tmp/parent-wt/client/src \
      --baseline-build /tmp/parent-wt/build
  # also on a local Ray cluster of 1 and of 2 nodes (tests/python/ray_cluster.py), 2 env actors:
  .venv/bin/python bench/eval_throughput.py --robots 1,2 --ray-nodes 1,2 --ray-actors 2 --ray-batch-sizes 2

driver CPU: the openral-eval process' own CPU time (all its threads) per episode; with --ray that
is the driver's whole cost, the episodes running in the actors. Ray rows: also the time to connect
(ray.init) and from then to the first episode's result (actors placed, nodes started).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def run(episodes: int, robots: int, seed: int, build: str | None, cameras: str, batch_size: int = 1,
        policy: str | None = None, pythonpath: str | None = None, ray: str | None = None) -> dict:
    """One openral-eval command: K robots (processes) or, batch_size > 1, one process with that many
    nodes; `policy` its --policy; `pythonpath` first on the command's PYTHONPATH (another
    checkout's client, for a paired A/B)."""
    with tempfile.TemporaryDirectory(prefix="openral-eval-bench-") as tmp:
        summary = Path(tmp) / "summary.json"
        cmd = [sys.executable, "-m", "openral_client.eval", "--episodes", str(episodes), "--seed", str(seed),
               "--robots", str(robots), "--summary", str(summary), "--no-progress", "--cameras", cameras]
        cmd += ["--build", build] if build else []
        cmd += ["--batch-size", str(batch_size)] if batch_size > 1 else []
        cmd += ["--policy", policy] if policy else []
        cmd += ["--ray", ray] if ray else []
        env = dict(os.environ)
        if build:
            env["OPENRAL_BUILD_DIR"] = str(build)
        if pythonpath:
            env["PYTHONPATH"] = pythonpath + os.pathsep + env.get("PYTHONPATH", "")
        t0 = time.monotonic()
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=3600, env=env)
        wall = time.monotonic() - t0
        if r.returncode != 0 or not summary.exists():
            raise RuntimeError(f"openral-eval failed ({r.returncode}): {r.stdout[-1500:]} {r.stderr[-1500:]}")
        s = json.loads(summary.read_text())
    steps = sum(e["steps"] for e in s["episodes"])
    return {"robots": robots, "batch_size": batch_size, "policy": policy or "ScriptedPick",
            "episodes": s["episodes_run"], "successes": s["successes"], "command_wall_s": wall,
            "episodes_per_hour": s["episodes_run"] / wall * 3600, "eval_wall_s": s["wall_s"],
            "episodes_per_hour_after_start": s["episodes_per_hour"], "steps": steps, "steps_per_s": steps / wall,
            # An older client's summary (a --baseline) may not say it.
            "driver_cpu_ms_per_episode": (s["driver_cpu_s"] / max(1, s["episodes_run"]) * 1e3
                                          if "driver_cpu_s" in s else None),
            "driver_loop_cpu_ms_per_episode": s.get("driver_cpu_ms_per_episode"),
            "episode_steps": [e["steps"] for e in sorted(s["episodes"], key=lambda e: e["episode"])],
            "ray_nodes": s.get("ray_nodes", 0), "ray_connect_s": s.get("ray_connect_s"),
            "first_result_s": s.get("first_result_s"), "load": os.getloadavg()[0]}


def in_process_floor(episode_steps: list[int], seed: int) -> dict:
    """The same episodes without a node or a client: openral_hal.MujocoBackend reset to each seed's
    draw (EpisodeRules, bit for bit the node's), the built-in scripted pick on its snapshot, as
    many steps as the command's episode took. What no client can beat on this host."""
    import openral_hal as hal
    from openral_client.env import LAYOUT, ROBOT_YAML

    d = hal.RobotDescription.load(str(ROBOT_YAML))
    backend = hal.MujocoBackend(d, LAYOUT, 50_000_000)
    rules, packer = hal.EpisodeRules(d), hal.Packer(d, LAYOUT)
    t0 = time.monotonic()
    for i, steps in enumerate(episode_steps):
        backend.reset(*rules.draw(seed + i))
        script = hal.ScriptedPick()
        for _ in range(steps):
            backend.step(packer.pack(script.next(backend.snapshot())))
    wall = time.monotonic() - t0
    return {"episodes": len(episode_steps), "wall_s": wall, "episodes_per_hour": len(episode_steps) / wall * 3600}


def run_on_ray(nodes: int, actors: int, args, batch_size: int = 1) -> dict:
    """One openral-eval --ray on a fresh local cluster of `nodes` nodes (started and stopped
    here, outside the timing); batch_size > 1: that many env actors and the batched scripted pick
    in a policy actor."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
    from ray_cluster import LocalCluster

    cluster = LocalCluster({"OPENRAL_BUILD_DIR": args.build or ""}, nodes=nodes)
    try:
        if batch_size > 1:
            return run(args.episodes, 1, args.seed, args.build, args.cameras, batch_size,
                       "openral_client.policies:BatchedScriptedPick", ray=cluster.address)
        return run(args.episodes, actors, args.seed, args.build, args.cameras, ray=cluster.address)
    finally:
        cluster.stop()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--episodes", type=int, default=8)
    ap.add_argument("--robots", default="1,2", help="comma-separated K values")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--build", default=os.environ.get("OPENRAL_BUILD_DIR"))
    ap.add_argument("--cameras", default="none",
                    help="openral-eval --cameras: none (the scripted pick reads no images), auto, or a,b")
    ap.add_argument("--json", type=Path, default=None, help="also write the rows here")
    ap.add_argument("--batch-sizes", default="", help="comma-separated B values: also one process with B nodes, "
                    "the batched scripted pick")
    ap.add_argument("--baseline", default=None, metavar="SRC",
                    help="a client source tree (.../client/src) to run in turn with this one, K = 1")
    ap.add_argument("--baseline-build", default=None, metavar="BUILD",
                    help="with --baseline: that checkout's own build tree (its node and its openral_hal module, "
                    "first on the PYTHONPATH), so the baseline is that commit as a whole; default: this build")
    ap.add_argument("--pairs", type=int, default=1, help="with --baseline: rounds of (baseline, this)")
    ap.add_argument("--floor", action="store_true", help="with --baseline: after each pair, the same episodes "
                    "in-process (no node, no client: the physics and the script), the bound on any client's ratio")
    ap.add_argument("--ray-nodes", default="", help="comma-separated node counts: also openral-eval --ray on a "
                    "local cluster of that many nodes")
    ap.add_argument("--ray-actors", type=int, default=2, help="with --ray-nodes: env actors (--robots)")
    ap.add_argument("--ray-batch-sizes", default="", help="comma-separated B values: also --ray --batch-size B "
                    "(the batched scripted pick in a policy actor) on a local cluster of 2 nodes")
    args = ap.parse_args()
    rows, floors = [], []
    for _ in range(args.pairs if args.baseline else 1):
        if args.baseline:
            base_build = args.baseline_build or args.build
            base_path = args.baseline + (os.pathsep + str(Path(args.baseline_build) / "python")
                                         if args.baseline_build else "")
            base = run(args.episodes, 1, args.seed, base_build, args.cameras, pythonpath=base_path)
            rows.append(base | {"variant": "baseline"})
        rows += [run(args.episodes, int(k), args.seed, args.build, args.cameras) | {"variant": "this"}
                 for k in args.robots.split(",")]
        if args.baseline and args.floor:
            floors.append(in_process_floor(rows[-1]["episode_steps"], args.seed))
    rows += [run(args.episodes, 1, args.seed, args.build, args.cameras, int(b),
                 "openral_client.policies:BatchedScriptedPick") | {"variant": "this"}
             for b in args.batch_sizes.split(",") if b]
    rows += [run_on_ray(int(n), args.ray_actors, args) | {"variant": "this"} for n in args.ray_nodes.split(",") if n]
    rows += [run_on_ray(2, int(b), args, int(b)) | {"variant": "this"} for b in args.ray_batch_sizes.split(",") if b]
    print(f"openral-eval throughput: {args.episodes} episodes of the scripted pick, lockstep MuJoCo, cameras "
          f"{args.cameras}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}")
    print("| client | Ray nodes | robots (K) | batch | episodes | successes | wall [s] | episodes/hour | steps/s "
          "| driver CPU [ms/episode] | after the first [ms/episode] | ray.init [s] | first result [s] | load |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        ray_s = [f"{r[k]:.1f}" if r.get(k) is not None else "–"
                 for k in ("driver_cpu_ms_per_episode", "driver_loop_cpu_ms_per_episode", "ray_connect_s",
                           "first_result_s")]
        print(f"| {r['variant']} | {r['ray_nodes'] or '–'} | {r['robots']} | {r['batch_size']} | {r['episodes']} | "
              f"{r['successes']} | {r['command_wall_s']:.1f} | {r['episodes_per_hour']:.0f} | {r['steps_per_s']:.0f} | "
              f"{' | '.join(ray_s)} | {r['load']:.1f} |")
    if args.baseline:
        ratios = [this["episodes_per_hour"] / base["episodes_per_hour"] for base, this in
                  zip([r for r in rows if r["variant"] == "baseline"],
                      [r for r in rows if r["variant"] == "this" and r["robots"] == 1 and r["batch_size"] == 1])]
        print("this / baseline at K = 1, pair by pair: " + ", ".join(f"{x:.2f}" for x in ratios) +
              f" (median {statistics.median(ratios):.2f})")
        if floors:
            bases = [r for r in rows if r["variant"] == "baseline"]
            print("in-process floor (the same episodes, no node or client, no start-up) [episodes/h]: " +
                  ", ".join(f"{f['episodes_per_hour']:.0f}" for f in floors) + "; floor / baseline, the most any "
                  "client could reach: " + ", ".join(f"{f['episodes_per_hour'] / b['episodes_per_hour']:.2f}"
                                                     for f, b in zip(floors, bases)))
    print("reproduce: .venv/bin/python bench/eval_throughput.py " + " ".join(sys.argv[1:]))
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
