"""`openral-eval`: run a policy for N episodes on K lockstep nodes in parallel, report the success
rate with its 95 % Wilson interval, and write a summary JSON (and one MCAP bag per episode).

  openral-eval --episodes 20 --seed 0                                   # the built-in scripted pick
  openral-eval --episodes 50 --seed 0 --policy my_pkg.policy:Policy --robots 2 --record out/eval

--policy module:callable (or file.py:callable) names either a function obs -> 12-D action or a
class whose instances are one (made once per robot; its `reset(seed)`, if any, runs before every episode). Episode i
uses seed S + i, whichever robot runs it, so a run's episodes do not depend on K or the batch size.

--robots K > 1: each robot is a process of its own with its own node under /robot<k> on one
DDS domain (K = 1 runs in the command's own process). --batch-size B: one process drives B
nodes through B links (openral_hal.PolicyLink, every trace sent, then every tick awaited) and
calls one policy instance on the B observations at once, stacked with a leading B, if the policy
says it is batched (`batched = True`; its `reset_env(index, seed)`, if any, starts env
`index`'s episode); a per-observation policy gets an instance per env, called once per
observation, as with --robots.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import json
import math
import multiprocessing as mp
import os
import queue
import sys
import time
import traceback
from pathlib import Path

DEFAULT_POLICY = "openral_client.policies:ScriptedPick"


def wilson_interval(successes: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion (95 % for the default z); (0, 1) for n = 0."""
    if n <= 0:
        return 0.0, 1.0
    if not 0 <= successes <= n:
        raise ValueError(f"{successes} successes out of {n}")
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)


def load_policy(spec: str):
    """'module:callable' or 'path/to/file.py:callable' -> a policy: the callable itself, or an
    instance if it is a class."""
    module, sep, attr = spec.rpartition(":")
    if not sep or not module or not attr:
        raise SystemExit(f"openral-eval: --policy {spec!r}: expected module:callable")
    if module.endswith(".py"):
        # A file: loaded as a module of its own, so a policy next to the user needs no install.
        path = Path(module).resolve()
        if not path.exists():
            raise SystemExit(f"openral-eval: --policy {spec!r}: no file {path}")
        loaded = importlib.util.spec_from_file_location(path.stem, path)
        obj = importlib.util.module_from_spec(loaded)
        loaded.loader.exec_module(obj)
    else:
        obj = importlib.import_module(module)
    for part in attr.split("."):
        obj = getattr(obj, part)
    policy = obj() if isinstance(obj, type) else obj
    if not callable(policy):
        raise SystemExit(f"openral-eval: --policy {spec!r} is not callable")
    return policy


def is_batched(policy) -> bool:
    """A policy that maps a batch of observations (a leading B) to (B, 12) actions."""
    return bool(getattr(policy, "batched", False))


def run_episode(env, policy, seed: int, recorder=None) -> dict:
    """One episode: reset(seed), then policy(obs) -> step until terminated or truncated."""
    t0 = time.monotonic()
    if hasattr(policy, "reset"):
        policy.reset(seed)
    env.recorder = recorder
    obs, info = env.reset(seed=seed)
    steps, dropped = 0, {}
    terminated = truncated = False
    while not (terminated or truncated):
        obs, _, terminated, truncated, info = env.step(policy(obs))
        steps += 1
        for k, v in info["dropped"].items():
            dropped[k] = dropped.get(k, 0) + v
    env.recorder = None
    return _summary({}, info, seed, steps, truncated, dropped, t0)


def _worker(robot: int, args: dict, jobs, results) -> None:
    """One robot: its node and env, episodes from `jobs` until it is empty."""
    from openral_client import process

    process.use_loopback_dds()
    try:
        from openral_client.env import OpenRalEnv

        policy = load_policy(args["policy"])
        cams = args["cameras"]
        cameras = "auto" if cams == "auto" else () if cams == "none" else cams.split(",")
        env = OpenRalEnv(build_dir=args["build"], domain=args["domain"], namespace=f"/robot{robot}",
                         backend=args["backend"], rate=args["rate"], lockstep=True, task=args["task"], cameras=cameras,
                         base_response=args["base_response"])
    except Exception as e:  # noqa: BLE001 (reported to the parent, which owns the output)
        results.put({"robot": robot, "fatal": f"{type(e).__name__}: {e}", "trace": traceback.format_exc()})
        return
    try:
        while True:
            try:
                index = jobs.get_nowait()
            except queue.Empty:
                break
            seed = args["seed"] + index
            recorder = bag = None
            if args["record"]:
                from openral_client.bag import BagRecorder

                bag = Path(args["record"]) / f"episode-{index:04d}"
                recorder = BagRecorder(bag, storage="mcap")
            try:
                r = run_episode(env, policy, seed, recorder)
            except Exception as e:  # noqa: BLE001 (an episode that errs is reported, the rest go on)
                r = {"seed": seed, "success": False, "error": f"{type(e).__name__}: {e}"}
            finally:
                if recorder is not None:
                    recorder.close()
            r.update({"episode": index, "robot": f"/robot{robot}"})
            if bag is not None:
                r["bag"] = str(bag)
            results.put(r)
            if "error" in r and "NodeError" in r["error"]:
                break  # the node is gone or stuck: its remaining episodes go to the other robots
    finally:
        env.close()
        results.put({"robot": robot, "done": True})


def _summary(episode: dict, info: dict, seed: int, steps: int, truncated: bool, dropped: dict, t0: float) -> dict:
    return {"seed": seed, "success": bool(info.get("success")), "failure": bool(info.get("failure")),
            "truncated": bool(truncated), "steps": steps, "sim_s": info["episode_time_ns"] / 1e9,
            "wall_s": time.monotonic() - t0, "dropped": dropped, "stale_images": info["stale_images"],
            "task_progress": info.get("task_progress", {}), **episode}


def run_batched(args: dict, episodes: int, on_result) -> list[dict]:
    """Every episode on `args["batch_size"]` nodes driven from this process (see the module
    doc); on_result(summary) as each episode ends. @return fatal errors (env start-up)."""
    from concurrent.futures import ThreadPoolExecutor

    import numpy as np

    from openral_client.env import OpenRalEnv

    b = args["batch_size"]
    cams = args["cameras"]
    cameras = "auto" if cams == "auto" else () if cams == "none" else cams.split(",")
    kw = {"build_dir": args["build"], "domain": args["domain"], "backend": args["backend"], "rate": args["rate"],
          "lockstep": True, "task": args["task"], "cameras": cameras, "base_response": args["base_response"]}
    with ThreadPoolExecutor(max_workers=b) as pool:  # the nodes start side by side
        futures = [pool.submit(OpenRalEnv, namespace=f"/robot{k}", **kw) for k in range(1, b + 1)]
    envs, fatal = [], []
    for k, f in enumerate(futures, 1):
        try:
            envs.append(f.result())
        except Exception as e:  # noqa: BLE001 (reported in the summary)
            fatal.append({"robot": k, "fatal": f"{type(e).__name__}: {e}"})
    if fatal:
        for e in envs:
            e.close()
        return fatal
    first = load_policy(args["policy"])
    batched = is_batched(first)
    policies = [first] * b if batched else [first] + [load_policy(args["policy"]) for _ in range(b - 1)]
    pending = list(range(episodes))
    slots: list[dict | None] = [None] * b  # the episode each env runs
    obs: list = [None] * b
    try:
        while True:
            starting = []
            for i in range(b):
                if slots[i] is None and pending:
                    index = pending.pop(0)
                    seed = args["seed"] + index
                    recorder = None
                    if args["record"]:
                        from openral_client.bag import BagRecorder

                        bag = Path(args["record"]) / f"episode-{index:04d}"
                        recorder = BagRecorder(bag, storage="mcap")
                    slots[i] = {"index": index, "seed": seed, "recorder": recorder, "t0": time.monotonic(),
                                "steps": 0, "dropped": {}}
                    p = policies[i]
                    if batched and hasattr(p, "reset_env"):
                        p.reset_env(i, seed)
                    elif not batched and hasattr(p, "reset"):
                        p.reset(seed)
                    envs[i].recorder = recorder
                    envs[i]._send_reset(seed, None)
                    starting.append(i)
            for i in starting:
                obs[i], _ = envs[i]._await_reset()
            active = [i for i in range(b) if slots[i] is not None]
            if not active:
                break
            if batched:
                # Every env's observation, stacked (an idle env's last one: its action is not sent).
                actions = np.asarray(policies[0]({k: np.stack([o[k] for o in obs]) for k in obs[active[0]]}))
            else:
                actions = [policies[i](obs[i]) if slots[i] is not None else None for i in range(b)]
            for i in active:
                envs[i]._send_step(actions[i])
            for i in active:
                s = slots[i]
                obs[i], _, terminated, truncated, info = envs[i]._await_step()
                s["steps"] += 1
                for k, v in info["dropped"].items():
                    s["dropped"][k] = s["dropped"].get(k, 0) + v
                if terminated or truncated:
                    envs[i].recorder = None
                    if s["recorder"] is not None:
                        s["recorder"].close()
                    r = _summary({"episode": s["index"], "robot": f"/robot{i + 1}"}, info, s["seed"], s["steps"],
                                 truncated, s["dropped"], s["t0"])
                    if s["recorder"] is not None:
                        r["bag"] = str(Path(args["record"]) / f"episode-{s['index']:04d}")
                    on_result(r)
                    slots[i] = None
    finally:
        for s in slots:
            if s is not None and s["recorder"] is not None:
                s["recorder"].close()
        for e in envs:
            e.close()
    return []


def evaluate(args) -> dict:
    from openral_client import process

    process.use_loopback_dds()  # inherited by the workers
    domain = args.domain if args.domain is not None else process.fresh_domain()
    if args.batch_size > 1 or args.robots == 1 or args.episodes == 1:
        # One process is enough for one robot (or a batch): the links release the GIL, and a
        # worker process would only add its start-up.
        return _evaluate_batched(args, domain)
    robots = max(1, min(args.robots, args.episodes))
    ctx = mp.get_context("spawn")  # no fork of a process that holds DDS threads
    jobs, results = ctx.Queue(), ctx.Queue()
    for i in range(args.episodes):
        jobs.put(i)
    shared = {"policy": args.policy, "build": args.build, "domain": domain, "backend": args.backend,
              "rate": args.rate, "task": args.task, "seed": args.seed, "record": args.record, "cameras": args.cameras,
              "base_response": args.base_response}
    if args.record:
        Path(args.record).mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()
    workers = [ctx.Process(target=_worker, args=(k, shared, jobs, results), daemon=True)
               for k in range(1, robots + 1)]
    for w in workers:
        w.start()
    episodes, fatal, done = [], [], 0
    bar = _progress(args)
    while done < robots:
        try:
            r = results.get(timeout=1.0)
        except queue.Empty:
            if not any(w.is_alive() for w in workers):
                break
            continue
        if r.get("done"):
            done += 1
        elif "fatal" in r:
            fatal.append(r)
            done += 1
        else:
            episodes.append(r)
            if bar is not None:
                bar.update(1)
                bar.set_postfix_str(f"success {sum(e['success'] for e in episodes)}/{len(episodes)}")
    wall = time.monotonic() - t0
    for w in workers:
        w.join(timeout=10)
    if bar is not None:
        bar.close()
    return _report(args, domain, robots, episodes, fatal, wall)


def _evaluate_batched(args, domain: int) -> dict:
    shared = {"policy": args.policy, "build": args.build, "domain": domain, "backend": args.backend,
              "rate": args.rate, "task": args.task, "seed": args.seed, "record": args.record, "cameras": args.cameras,
              "base_response": args.base_response, "batch_size": max(1, min(args.batch_size, args.episodes))}
    if args.record:
        Path(args.record).mkdir(parents=True, exist_ok=True)
    bar = _progress(args)
    episodes: list[dict] = []

    def done(r: dict) -> None:
        episodes.append(r)
        if bar is not None:
            bar.update(1)
            bar.set_postfix_str(f"success {sum(e['success'] for e in episodes)}/{len(episodes)}")

    t0 = time.monotonic()
    try:
        fatal = run_batched(shared, args.episodes, done)
    except Exception as e:  # noqa: BLE001 (a node that dies mid-run: the episodes so far are reported)
        fatal = [{"robot": 0, "fatal": f"{type(e).__name__}: {e}", "trace": traceback.format_exc()}]
    wall = time.monotonic() - t0
    if bar is not None:
        bar.close()
    return _report(args, domain, shared["batch_size"], episodes, fatal, wall, batch_size=shared["batch_size"])


def _report(args, domain: int, robots: int, episodes: list, fatal: list, wall: float, batch_size: int = 1) -> dict:
    episodes.sort(key=lambda e: e["episode"])
    n, ok = len(episodes), sum(e["success"] for e in episodes)
    lo, hi = wilson_interval(ok, n)
    return {
        "policy": args.policy, "task": args.task, "backend": args.backend, "rate_hz": args.rate, "cameras": args.cameras,
        "base_response": args.base_response,
        "seed": args.seed, "robots": robots, "batch_size": batch_size, "domain": domain,
        "episodes_requested": args.episodes, "episodes_run": n, "successes": ok,
        "success_rate": ok / n if n else 0.0, "wilson_95": [lo, hi],
        "errors": [e for e in episodes if "error" in e] + [{k: f[k] for k in ("robot", "fatal")} for f in fatal],
        "wall_s": wall, "episodes_per_hour": n / wall * 3600 if wall > 0 else 0.0,
        "record": args.record, "episodes": episodes,
    }


def _progress(args):
    if args.no_progress:
        return None
    from tqdm import tqdm

    return tqdm(total=args.episodes, unit="episode", desc="openral-eval", file=sys.stderr)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="openral-eval", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--episodes", type=int, required=True)
    ap.add_argument("--seed", type=int, default=0, help="episode i is reset with seed S + i")
    ap.add_argument("--policy", default=DEFAULT_POLICY,
                    help=f"module:callable or file.py:callable, obs dict -> 12-D action (default: {DEFAULT_POLICY})")
    ap.add_argument("--robots", type=int, default=1, help="namespaced lockstep nodes run in parallel, a process each")
    ap.add_argument("--batch-size", type=int, default=1, metavar="B",
                    help="B nodes driven from one process; a batched policy gets the B observations at once")
    ap.add_argument("--record", default=None, metavar="DIR", help="one MCAP bag per episode: DIR/episode-NNNN")
    ap.add_argument("--summary", default=None, metavar="PATH",
                    help="summary JSON (default: DIR/summary.json with --record, else eval-summary.json)")
    ap.add_argument("--task", default="pick_kettle", help="a task file, or a name in config/panda_mobile/tasks")
    ap.add_argument("--cameras", default="auto",
                    help="auto (node.yaml's selection: every image in the observation and the bags), none, or a,b")
    ap.add_argument("--base-response", choices=["direct", "robosuite"], default="direct",
                    help="robosuite: apply robosuite's Omron base dead band to the base action (OpenRalEnv)")
    ap.add_argument("--backend", choices=["mujoco", "twin"], default="mujoco")
    ap.add_argument("--rate", type=int, default=20, help="tick rate [Hz]")
    ap.add_argument("--build", default=None,
                    help="the node's build directory (default: OPENRAL_BUILD_DIR, else the checkout's build/ if built)")
    ap.add_argument("--node", default=None, metavar="PATH",
                    help="the node's executable (default: --build's, else panda_mobile_hal on PATH)")
    ap.add_argument("--domain", type=int, default=None, help="DDS domain (default: a fresh one)")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = ap.parse_args(argv)
    if args.episodes < 1 or args.robots < 1 or args.batch_size < 1:
        ap.error("--episodes, --robots and --batch-size must be >= 1")
    if args.robots > 1 and args.batch_size > 1:
        ap.error("--robots K runs a process per robot, --batch-size B one process: choose one")
    os.environ.setdefault("PYTHONUNBUFFERED", "1")
    if args.node:  # process.node_executable's first choice, inherited by the workers
        os.environ["OPENRAL_NODE_EXE"] = str(Path(args.node).resolve())
    s = evaluate(args)
    summary = Path(args.summary or (Path(args.record) / "summary.json" if args.record else "eval-summary.json"))
    summary.parent.mkdir(parents=True, exist_ok=True)
    summary.write_text(json.dumps(s, indent=2))
    lo, hi = s["wilson_95"]
    print(f"success {s['successes']}/{s['episodes_run']} = {s['success_rate'] * 100:.1f} % "
          f"(95 % Wilson interval {lo * 100:.1f}-{hi * 100:.1f} %); {s['robots']} robot(s), batch {s['batch_size']}, "
          f"{s['wall_s']:.1f} s wall, {s['episodes_per_hour']:.0f} episodes/hour; summary {summary}")
    for e in s["errors"]:
        print(f"  error: {e}", file=sys.stderr)
    return 0 if s["episodes_run"] == args.episodes and not s["errors"] else 1


if __name__ == "__main__":
    sys.exit(main())
