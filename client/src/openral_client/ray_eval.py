"""`openral-eval --ray [ADDRESS]`: the evaluation on a Ray cluster (docs/evaluation.md).

Env actors: each starts its own lockstep node on its own host's loopback, on a DDS domain it
reserves on that host (openral_client.domains), so DDS never crosses hosts and two actors on
one host never share a domain. The driver hands out episodes from one queue (episode i: seed
S + i) and gets back each one's result, trajectory digest, host and actor, and with --record
its MCAP bag's bytes, written under the driver's --record directory.

Policy: a per-observation policy runs in every env actor (an instance each). A batched policy
(`batched = True`) with --batch-size B runs once, in a policy actor (--policy-resources, e.g.
'{"GPU": 1}'), behind an openral_client.batcher for the B env actors: each step's observations
reach it as one batch, its actions go back. Ray restarts it if its process dies.

Faults: a node that dies or hangs is restarted by its actor, which reruns the episode
(openral_client.episodes). An actor that dies (its process killed, its host lost) is replaced by
a new one, which Ray places anywhere in the cluster, and its episode goes back to the front of
the queue; the policy actor is told (end) so that the others' batches go on. Either way the
episode is counted once, with `retries` and `faults`.
"""

from __future__ import annotations

import json
import os
import shutil
import socket
import tempfile
import time
from collections import deque
from pathlib import Path

from openral_client.episodes import MAX_RETRIES, PolicyError
from openral_client.errors import NodeError


def resources(spec: str) -> dict:
    """--policy-resources JSON -> Ray actor options (CPU and GPU by their own names)."""
    try:
        res = json.loads(spec)
    except json.JSONDecodeError as e:
        raise SystemExit(f"openral-eval: --policy-resources {spec!r} is not JSON: {e}") from e
    if not isinstance(res, dict) or not all(isinstance(v, (int, float)) and v >= 0 for v in res.values()):
        raise SystemExit(f"openral-eval: --policy-resources {spec!r}: expected an object of amounts >= 0")
    res = dict(res)
    out = {"num_cpus": res.pop("CPU", 1), "num_gpus": res.pop("GPU", 0)}
    if res:
        out["resources"] = res
    return out


def _check_resources(cluster: dict, policy: dict | None) -> None:
    """Refuse what the cluster cannot place (Ray would wait for it for ever): an env actor needs
    a CPU, the policy actor its --policy-resources."""
    need = {"CPU": 1.0}
    if policy is not None:
        need = {"CPU": max(1.0, policy["num_cpus"]), "GPU": policy["num_gpus"], **policy.get("resources", {})}
    short = {k: v for k, v in need.items() if v > 0 and cluster.get(k, 0.0) < v}
    if short:
        raise SystemExit(f"openral-eval --ray: the cluster has {', '.join(f'{k} {cluster.get(k, 0.0):g}' for k in short)}"
                         f", not the {', '.join(f'{k} {v:g}' for k, v in short.items())} needed "
                         "(an env actor takes one CPU; the policy actor its --policy-resources)")


def _absolute(spec: str) -> str:
    """A file.py:callable policy as an absolute path: an actor's working directory is Ray's."""
    module, _, attr = spec.rpartition(":")
    return f"{Path(module).resolve()}:{attr}" if module.endswith(".py") else spec


class PolicyActorImpl:
    """The batched policy, once, for `size` env actors (openral_client.batcher)."""

    def __init__(self, spec: str, size: int) -> None:
        from openral_client.batcher import Batcher
        from openral_client.eval import load_policy

        self.batcher = Batcher(load_policy(spec), size)

    def begin(self, k: int, seed: int) -> None:
        self.batcher.begin(k, seed)

    def end(self, k: int) -> None:
        self.batcher.end(k)

    def act(self, k: int, obs: dict):
        # The error as data: a PolicyError raised here would reach the env actor wrapped in
        # Ray's own exception types.
        try:
            return "ok", self.batcher.act(k, obs)
        except PolicyError as e:
            return "error", str(e), e.trace

    def info(self) -> dict:
        return {"host": socket.gethostname(), "pid": os.getpid(), "calls": self.batcher.calls}


class EnvActorImpl:
    """Env actor `slot`: one node on this host and the episodes the driver gives it."""

    def __init__(self, slot: int, cfg: dict, policy_actor=None) -> None:
        import ray

        from openral_client import domains, process
        from openral_client.env import OpenRalEnv
        from openral_client.episodes import EnvSlot
        from openral_client.eval import _env_kwargs, load_policy, policy_calls

        process.use_loopback_dds()
        if cfg.get("node"):
            os.environ["OPENRAL_NODE_EXE"] = cfg["node"]
        self.cfg = cfg
        self.reservation = domains.reserve()
        kw = _env_kwargs(cfg | {"domain": self.reservation.id})
        self.slot = EnvSlot(lambda: OpenRalEnv(namespace=f"/robot{slot + 1}", **kw))
        if policy_actor is not None:
            def call(method, *args):
                # Waited for, one by one: a threaded actor runs calls in any order. A lost policy
                # actor is a fault of the machinery, not the policy's failure.
                try:
                    return ray.get(method.remote(slot, *args))
                except ray.exceptions.RayActorError as e:
                    raise NodeError(f"the policy actor is lost: {e}") from e

            def act(obs):
                got = call(policy_actor.act, obs)
                if got[0] != "ok":
                    raise PolicyError(got[1], got[2])
                return got[1]

            self.calls = (act, lambda seed: call(policy_actor.begin, seed), lambda: call(policy_actor.end))
        else:
            self.calls = policy_calls(load_policy(cfg["policy"]))
        self.where = {"host": f"{socket.gethostname()} ({ray.util.get_node_ip_address()})",
                      "ray_node": ray.get_runtime_context().get_node_id(), "actor": f"env{slot} pid {os.getpid()}"}
        self.slot.get()  # the node starts with the actor, not in its first episode

    def info(self) -> dict:
        return self.where | {"pid": os.getpid(), "node_pid": self.slot.node_pid(), "domain": self.reservation.id}

    def run(self, index: int, seed: int, retries: int) -> dict:
        from openral_client.episodes import run_episode

        tmp = Path(tempfile.mkdtemp(prefix="openral-eval-bag-")) if self.cfg["record"] else None
        try:
            r = run_episode(self.slot, index, seed, *self.calls, record_dir=tmp, retries=retries)
            if tmp is not None and "bag" in r:
                bag = Path(r.pop("bag"))
                r["bag_files"] = {str(f.relative_to(bag)): f.read_bytes() for f in sorted(bag.rglob("*"))
                                  if f.is_file()}
        finally:
            if tmp is not None:
                shutil.rmtree(tmp, ignore_errors=True)
        return r | self.where

    def close(self) -> None:
        self.slot.close()
        self.reservation.release()


def evaluate_ray(args) -> dict:
    import ray

    from openral_client.eval import _progress, _report, _tick, is_batched, policy_object

    spec = _absolute(args.policy)
    obj = policy_object(spec)
    remote_policy = is_batched(obj)  # a batched policy is never called per observation
    n_env = max(1, min(args.batch_size if args.batch_size > 1 else args.robots, args.episodes))
    cfg = {"policy": spec, "build": str(Path(args.build).resolve()) if args.build else None,
           "node": os.environ.get("OPENRAL_NODE_EXE"), "backend": args.backend, "rate": args.rate, "task": args.task,
           "cameras": args.cameras, "base_response": args.base_response, "record": bool(args.record)}
    if args.task and Path(args.task).suffix:
        cfg["task"] = str(Path(args.task).resolve())
    if args.record:
        Path(args.record).mkdir(parents=True, exist_ok=True)
    t_init = time.monotonic()
    ray.init(address=args.ray, logging_level="WARNING", log_to_driver=False)
    try:
        _check_resources(ray.cluster_resources(), resources(args.policy_resources) if remote_policy else None)
        env_cls = ray.remote(num_cpus=1, max_restarts=0, max_task_retries=0)(EnvActorImpl)
        policy = None
        if remote_policy:
            # Restarted by Ray if its process dies: the calls in flight fail, so each env actor's
            # attempt is a fault and reruns from its start (begin) on the new instance.
            policy = ray.remote(PolicyActorImpl).options(max_concurrency=n_env + 4, max_restarts=MAX_RETRIES + 1,
                                                         **resources(args.policy_resources)).remote(spec, n_env)

        def new_actor(slot: int):
            return env_cls.options(scheduling_strategy="SPREAD").remote(slot, cfg, policy)

        t0 = time.monotonic()
        actors = {k: new_actor(k) for k in range(n_env)}
        pending = deque((i, 0) for i in range(args.episodes))
        inflight: dict = {}
        idle = set(actors)
        episodes, fatal, lost_faults = [], [], {}
        failures_in_a_row = 0
        first_result = None
        bar = _progress(args)
        while pending or inflight:
            while idle and pending:
                slot = min(idle)
                idle.discard(slot)
                index, retries = pending.popleft()
                inflight[actors[slot].run.remote(index, args.seed + index, retries)] = (slot, index, retries)
            ready, _ = ray.wait(list(inflight), num_returns=1, timeout=1.0)
            for ref in ready:
                slot, index, retries = inflight.pop(ref)
                try:
                    r = ray.get(ref)
                except (ray.exceptions.RayActorError, ray.exceptions.RayTaskError) as e:
                    failures_in_a_row += 1
                    lost_faults.setdefault(index, []).append(f"env actor {slot} lost: {type(e).__name__}: "
                                                             f"{str(e)[-1200:]}")
                    ray.kill(actors[slot], no_restart=True)
                    if policy is not None:
                        ray.get(policy.end.remote(slot))  # the other env actors' batches go on
                    if failures_in_a_row > 2 * (MAX_RETRIES + 1) * n_env:
                        fatal.append({"robot": slot, "fatal": f"env actors keep failing: {lost_faults[index][-1]}"})
                        pending.clear()
                        continue
                    actors[slot] = new_actor(slot)
                    if retries < MAX_RETRIES:
                        pending.appendleft((index, retries + 1))
                    else:
                        episodes.append({"episode": index, "seed": args.seed + index, "success": False,
                                         "kind": "fault", "error": lost_faults[index][-1], "retries": retries,
                                         "faults": lost_faults.pop(index)})
                else:
                    failures_in_a_row = 0
                    r["faults"] = lost_faults.pop(index, []) + r.get("faults", [])
                    files = r.pop("bag_files", None)
                    if files is not None:
                        bag = Path(args.record) / f"episode-{index:04d}"
                        shutil.rmtree(bag, ignore_errors=True)
                        for rel, data in files.items():
                            (bag / rel).parent.mkdir(parents=True, exist_ok=True)
                            (bag / rel).write_bytes(data)
                        r["bag"] = str(bag)
                    episodes.append(r)
                    _tick(bar, episodes)
                    if first_result is None:  # actors placed, nodes started, one episode run
                        first_result, cpu_first = time.monotonic() - t0, time.process_time()
                idle.add(slot)
        wall = time.monotonic() - t0
        if bar is not None:
            bar.close()
        extra = {"ray": args.ray, "ray_nodes": sum(1 for n in ray.nodes() if n.get("Alive")),
                 "ray_connect_s": t0 - t_init, "first_result_s": first_result,
                 # The driver's steady cost: its CPU time per episode after the first result.
                 "driver_cpu_ms_per_episode": (time.process_time() - cpu_first) / (len(episodes) - 1) * 1e3
                 if first_result is not None and len(episodes) > 1 else None,
                 "policy_actor": ray.get(policy.info.remote()) if policy is not None else None}
        for a in actors.values():
            try:
                ray.get(a.close.remote(), timeout=30)
            except ray.exceptions.RayError:
                pass  # the actor is gone already: its node went with its process group
        return _report(args, None, n_env, episodes, fatal, wall, batch_size=n_env if remote_policy else 1, **extra)
    finally:
        ray.shutdown()
