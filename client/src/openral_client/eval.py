"""`openral-eval`: run a policy for N episodes on K lockstep nodes in parallel, report the success
rate with its 95 % Wilson interval, and write a summary JSON (and one MCAP bag per episode).

  openral-eval --episodes 20 --seed 0                                   # the built-in scripted pick
  openral-eval --episodes 50 --seed 0 --policy my_pkg.policy:Policy --robots 2 --record out/eval

--policy module:callable (or file.py:callable) names either a function obs -> 12-D action or a
class whose instances are one (made once per robot; its `reset(seed)`, if any, runs before every episode). Episode i
uses seed S + i, whichever robot runs it, so a run's episodes do not depend on K or the batch size.

--robots K > 1: each robot is a process of its own with its own node under /robot<k> on one
DDS domain (K = 1 runs in the command's own process). --batch-size B: one process drives B
nodes, a thread each, and calls one policy instance on the B observations at once, stacked with
a leading B, if the policy says it is batched (`batched = True`; its `reset_env(index, seed)`,
if any, starts env `index`'s episode; openral_client.batcher); a per-observation policy gets an
instance per env, called once per observation, as with --robots. --ray [ADDRESS]: the same on a
Ray cluster (openral_client.ray_eval, docs/evaluation.md).

A node that dies or hangs is restarted and its episode run again from the start (a worker
process that dies: the episode goes to a new one), up to openral_client.episodes.MAX_RETRIES
times; the summary counts it once, with its `retries` and `faults`. Such faults of the
machinery are listed apart (`faults`, `episodes_lost`) and never scored; a policy that raises
ends its episode as a failure with its traceback (`errors`). The domain (no --domain) is one
reserved on this host (openral_client.domains).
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
import signal
import socket
import sys
import threading
import time
import traceback
from pathlib import Path

from openral_client.episodes import MAX_RETRIES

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
    obj = policy_object(spec)
    policy = obj() if isinstance(obj, type) else obj
    if not callable(policy):
        raise SystemExit(f"openral-eval: --policy {spec!r} is not callable")
    return policy


def policy_object(spec: str):
    """What --policy names, not yet instantiated (a class says `batched` before any weights load)."""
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
    return obj


def is_batched(policy) -> bool:
    """A policy that maps a batch of observations (a leading B) to (B, 12) actions."""
    return bool(getattr(policy, "batched", False))


def _env_kwargs(args: dict) -> dict:
    cams = args["cameras"]
    cameras = "auto" if cams == "auto" else () if cams == "none" else cams.split(",")
    return {"build_dir": args["build"], "domain": args["domain"], "backend": args["backend"], "rate": args["rate"],
            "lockstep": True, "task": args["task"], "cameras": cameras, "base_response": args["base_response"]}


def policy_calls(policy):
    """(act, begin, end) of a per-observation policy for openral_client.episodes.run_episode."""
    reset = getattr(policy, "reset", None)
    return policy, (lambda seed: reset(seed)) if reset is not None else (lambda seed: None), lambda: None


def _where(robot: str) -> dict:
    return {"robot": robot, "host": socket.gethostname(), "actor": f"pid {os.getpid()}"}


def _worker(robot: int, args: dict, jobs, results) -> None:
    """One robot: its node and env, episodes (index, retries) from `jobs` until it is empty; the
    parent hears of each episode before it starts, so a worker that dies loses none."""
    from openral_client import process

    process.use_loopback_dds()
    try:
        from openral_client.env import OpenRalEnv
        from openral_client.episodes import EnvSlot, run_episode

        act, begin, end = policy_calls(load_policy(args["policy"]))
        kw = _env_kwargs(args)
        slot = EnvSlot(lambda: OpenRalEnv(namespace=f"/robot{robot}", **kw))
        slot.get()
    except Exception as e:  # noqa: BLE001 (reported to the parent, which owns the output)
        results.put({"robot": robot, "fatal": f"{type(e).__name__}: {e}", "trace": traceback.format_exc()})
        return
    try:
        while True:
            try:
                index, retries = jobs.get_nowait()
            except queue.Empty:
                break
            results.put({"robot": robot, "started": index, "retries": retries, "node_pid": slot.node_pid()})
            r = run_episode(slot, index, args["seed"] + index, act, begin, end,
                            Path(args["record"]) if args["record"] else None, retries)
            results.put(r | _where(f"/robot{robot}"))
    finally:
        slot.close()
        results.put({"robot": robot, "done": True})


def run_batched(args: dict, episodes: int, on_result) -> list[dict]:
    """Every episode on `args["batch_size"]` nodes driven from this process, a thread each (their
    links release the GIL); a batched policy is one instance behind an openral_client.batcher
    (see the module doc). on_result(summary) as each episode ends. @return fatal errors (an env
    that could not start at all)."""
    from openral_client.batcher import Batcher
    from openral_client.env import OpenRalEnv
    from openral_client.episodes import EnvSlot, run_episode

    b = args["batch_size"]
    kw = _env_kwargs(args)
    first = load_policy(args["policy"])
    batcher = Batcher(first, b) if is_batched(first) else None
    jobs: queue.Queue = queue.Queue()
    for i in range(episodes):
        jobs.put(i)
    lock = threading.Lock()
    fatal: list[dict] = []
    record = Path(args["record"]) if args["record"] else None

    def robot(k: int) -> None:
        slot = EnvSlot(lambda: OpenRalEnv(namespace=f"/robot{k + 1}", **kw))
        try:
            if batcher is not None:
                calls = (lambda obs: batcher.act(k, obs), lambda seed: batcher.begin(k, seed), lambda: batcher.end(k))
            else:
                calls = policy_calls(first if k == 0 else load_policy(args["policy"]))
            slot.get()  # before the first episode, so a node that cannot start is fatal, not a fault
            while True:
                try:
                    index = jobs.get_nowait()
                except queue.Empty:
                    break
                r = run_episode(slot, index, args["seed"] + index, *calls, record_dir=record)
                with lock:
                    on_result(r | _where(f"/robot{k + 1}"))
        except Exception as e:  # noqa: BLE001 (reported in the summary; the other robots go on)
            with lock:
                fatal.append({"robot": k + 1, "fatal": f"{type(e).__name__}: {e}", "trace": traceback.format_exc()})
        finally:
            slot.close()

    threads = [threading.Thread(target=robot, args=(k,), name=f"openral-eval-robot{k + 1}") for k in range(b)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return fatal


def evaluate(args) -> dict:
    from openral_client import process

    process.use_loopback_dds()  # inherited by the workers
    cpu0 = time.process_time()
    s = _evaluate(args)
    s["driver_cpu_s"] = time.process_time() - cpu0  # this process' threads: with --ray, the driver's cost
    return s


def _evaluate(args) -> dict:
    from openral_client import domains

    if args.ray is not None:
        from openral_client.ray_eval import evaluate_ray

        return evaluate_ray(args)
    reservation = domains.reserve() if args.domain is None else None
    domain = args.domain if reservation is None else reservation.id
    try:
        if args.batch_size > 1 or args.robots == 1 or args.episodes == 1:
            # One process is enough for one robot (or a batch): the links release the GIL, and a
            # worker process would only add its start-up.
            return _evaluate_batched(args, domain)
        return _evaluate_pool(args, domain)
    finally:
        if reservation is not None:
            reservation.release()


def _evaluate_pool(args, domain: int) -> dict:
    robots = max(1, min(args.robots, args.episodes))
    ctx = mp.get_context("spawn")  # no fork of a process that holds DDS threads
    jobs, results = ctx.Queue(), ctx.Queue()
    for i in range(args.episodes):
        jobs.put((i, 0))
    shared = _shared(args, domain)
    t0 = time.monotonic()

    def spawn(k: int):
        w = ctx.Process(target=_worker, args=(k, shared, jobs, results), daemon=True)
        w.start()
        return w

    workers = {k: spawn(k) for k in range(1, robots + 1)}
    running: dict[int, tuple[int, int, int | None]] = {}  # robot -> (episode, retries, node pid) it started
    next_robot = robots + 1
    episodes, fatal, lost, done = [], [], [], set()
    bar = _progress(args)
    while len(done) < len(workers):
        try:
            r = results.get(timeout=1.0)
        except queue.Empty:
            for k, w in list(workers.items()):
                if k not in done and not w.is_alive():  # died without a word (SIGKILL, OOM)
                    w.join()
                    done.add(k)
                    got = running.pop(k, None)
                    lost.append({"robot": f"/robot{k}", "error": f"the worker process exited with {w.exitcode}",
                                 "episode": got[0] if got else None})
                    if got is not None:
                        _kill_orphan(got[2])  # it would answer the new worker's traces too
                        if got[1] < MAX_RETRIES:
                            jobs.put((got[0], got[1] + 1))
                            # Its episode, from the start, on a new worker under a new namespace.
                            workers[next_robot] = spawn(next_robot)
                            next_robot += 1
            continue
        if r.get("done"):
            done.add(r["robot"])
        elif "fatal" in r:
            fatal.append(r)
            done.add(r["robot"])
        elif "started" in r:
            running[r["robot"]] = (r["started"], r["retries"], r["node_pid"])
        else:
            running.pop(int(r["robot"].removeprefix("/robot")), None)
            episodes.append(r)
            _tick(bar, episodes)
    wall = time.monotonic() - t0
    for w in workers.values():
        w.join(timeout=10)
    if bar is not None:
        bar.close()
    for e in episodes:  # a rerun after a lost worker carries its count; the loss is a fault too
        e["faults"] = [f["error"] for f in lost if f["episode"] == e["episode"]] + e.get("faults", [])
    return _report(args, domain, robots, episodes, fatal, wall)


def _kill_orphan(pid: int | None) -> None:
    """SIGKILL the node a dead worker started, if that pid is still a panda_mobile_hal."""
    try:
        if pid is not None and Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")[0].endswith(b"panda_mobile_hal"):
            os.kill(pid, signal.SIGKILL)
    except (OSError, IndexError):
        pass  # gone already


def _shared(args, domain: int) -> dict:
    if args.record:
        Path(args.record).mkdir(parents=True, exist_ok=True)
    return {"policy": args.policy, "build": args.build, "domain": domain, "backend": args.backend,
            "rate": args.rate, "task": args.task, "seed": args.seed, "record": args.record, "cameras": args.cameras,
            "base_response": args.base_response, "batch_size": max(1, min(args.batch_size, args.episodes))}


def _tick(bar, episodes: list) -> None:
    if bar is not None:
        bar.update(1)
        bar.set_postfix_str(f"success {sum(e['success'] for e in episodes)}/{len(episodes)}")


def _evaluate_batched(args, domain: int) -> dict:
    shared = _shared(args, domain)
    bar = _progress(args)
    episodes: list[dict] = []

    def done(r: dict) -> None:
        episodes.append(r)
        _tick(bar, episodes)

    t0 = time.monotonic()
    fatal = run_batched(shared, args.episodes, done)
    wall = time.monotonic() - t0
    if bar is not None:
        bar.close()
    return _report(args, domain, shared["batch_size"], episodes, fatal, wall, batch_size=shared["batch_size"])


def _report(args, domain, robots: int, episodes: list, fatal: list, wall: float, batch_size: int = 1,
            **extra) -> dict:
    """The summary. Scored: the episodes that ran to their end, and those the policy ended by
    raising (its failure); an episode lost to the machinery after every rerun is a fault, listed
    apart and never counted against the policy."""
    episodes.sort(key=lambda e: e["episode"])
    scored = [e for e in episodes if e.get("kind") != "fault"]
    n, ok = len(scored), sum(e["success"] for e in scored)
    lo, hi = wilson_interval(ok, n)
    return {
        "policy": args.policy, "task": args.task, "backend": args.backend, "rate_hz": args.rate, "cameras": args.cameras,
        "base_response": args.base_response,
        "seed": args.seed, "robots": robots, "batch_size": batch_size, "domain": domain, **extra,
        "episodes_requested": args.episodes, "episodes_run": n, "successes": ok,
        "success_rate": ok / n if n else 0.0, "wilson_95": [lo, hi],
        "errors": [{k: e[k] for k in ("episode", "seed", "kind", "error", "traceback") if k in e}
                   for e in episodes if e.get("kind") == "policy"]
        + [{k: f[k] for k in ("robot", "fatal")} for f in fatal],
        "faults": [{"episode": e["episode"], "seed": e["seed"], "fault": f, "rerun": e.get("kind") != "fault",
                    "host": e.get("host"), "actor": e.get("actor")} for e in episodes for f in e.get("faults", [])],
        "episodes_lost": [e["episode"] for e in episodes if e.get("kind") == "fault"],
        "retried": sum(1 for e in episodes if e.get("retries")),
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
    ap.add_argument("--ray", nargs="?", const="auto", default=None, metavar="ADDRESS",
                    help="run on a Ray cluster (auto, or a head's host:port): --robots K env actors, each with its "
                    "own node; with --batch-size B and a batched policy, B env actors and one policy actor "
                    "(docs/evaluation.md)")
    ap.add_argument("--policy-resources", default='{"CPU": 1}', metavar="JSON",
                    help='--ray: the policy actor\'s Ray resources, e.g. \'{"GPU": 1}\' (default: one CPU)')
    args = ap.parse_args(argv)
    if args.episodes < 1 or args.robots < 1 or args.batch_size < 1:
        ap.error("--episodes, --robots and --batch-size must be >= 1")
    if args.robots > 1 and args.batch_size > 1 and args.ray is None:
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
