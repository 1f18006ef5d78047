"""One evaluation episode on one env, run again from its start when the machinery fails.

A fault of the machinery (the node died, hung or refused: openral_client.errors.NodeError) is
never the policy's failure: the env's node is restarted (a fresh OpenRalEnv from `make`) and the
episode runs again, up to MAX_RETRIES times; the result says how often (`retries`) and why
(`faults`). A policy that raises ends its episode as an error of kind "policy" with its
traceback. An episode still faulted after MAX_RETRIES reruns is an error of kind "fault", which
the summary lists apart from the scored episodes.

The policy is given as three callables, so that the same loop serves a policy in this process
and one behind openral_client.batcher (in this process or in a Ray actor):
begin(seed) before the episode's reset, act(obs) -> action, end() after its last step (or when
the attempt is abandoned).
"""

from __future__ import annotations

import contextlib
import shutil
import time
import traceback
from pathlib import Path

from openral_client.digest import ObservationDigest
from openral_client.errors import NodeError

MAX_RETRIES = 2


class PolicyError(Exception):
    """The policy raised; `trace` is its traceback as text (it may have crossed processes)."""

    def __init__(self, message: str, trace: str) -> None:
        super().__init__(message)
        self.trace = trace


def policy_error(e: BaseException) -> PolicyError:
    return e if isinstance(e, PolicyError) else PolicyError(f"{type(e).__name__}: {e}", traceback.format_exc())


class EnvSlot:
    """An env made on first use and made again after a fault (its node restarted)."""

    def __init__(self, make) -> None:
        self._make = make
        self.env = None
        self.restarts = 0

    def get(self):
        if self.env is None:
            self.env = self._make()
        return self.env

    def restart(self) -> None:
        self.close()
        self.restarts += 1

    def close(self) -> None:
        if self.env is not None:
            with contextlib.suppress(Exception):  # a dead node's env closes what it can
                self.env.close()
            self.env = None

    def node_pid(self) -> int | None:
        proc = getattr(self.env, "_proc", None)
        return proc.pid if proc is not None else None


def _guarded(call, *args):
    try:
        return call(*args)
    except (PolicyError, NodeError):
        raise
    except Exception as e:  # noqa: BLE001 (whatever the policy raises is the policy's error)
        raise policy_error(e) from e


def run_attempt(env, seed: int, act, begin, recorder=None) -> dict:
    """One attempt from reset(seed) until terminated or truncated. @raise NodeError (a fault),
    PolicyError (the policy raised)."""
    t0 = time.monotonic()
    _guarded(begin, seed)
    env.recorder = recorder
    try:
        obs, info = env.reset(seed=seed)
        digest = ObservationDigest()
        digest.update(obs)
        steps, dropped = 0, {}
        terminated = truncated = False
        while not (terminated or truncated):
            obs, _, terminated, truncated, info = env.step(_guarded(act, obs))
            digest.update(obs)
            steps += 1
            for k, v in info["dropped"].items():
                dropped[k] = dropped.get(k, 0) + v
    finally:
        env.recorder = None
    return {"seed": seed, "success": bool(info.get("success")), "failure": bool(info.get("failure")),
            "truncated": bool(truncated), "steps": steps, "sim_s": info["episode_time_ns"] / 1e9,
            "wall_s": time.monotonic() - t0, "dropped": dropped, "stale_images": info["stale_images"],
            "task_progress": info.get("task_progress", {}), "digest": digest.hexdigest()}


def run_episode(slot: EnvSlot, index: int, seed: int, act, begin=lambda seed: None, end=lambda: None,
                record_dir: Path | None = None, retries: int = 0, max_retries: int = MAX_RETRIES) -> dict:
    """Episode `index` (seed `seed`) on `slot`'s env, rerun on a restarted node after a fault.
    `retries`: reruns spent on it already (elsewhere: another actor). With record_dir, its bag
    is record_dir/episode-NNNN (an abandoned attempt's bag is replaced)."""
    faults: list[str] = []
    while True:
        recorder = bag = None
        try:
            env = slot.get()
            if record_dir is not None:
                from openral_client.bag import BagRecorder

                bag = Path(record_dir) / f"episode-{index:04d}"
                shutil.rmtree(bag, ignore_errors=True)
                recorder = BagRecorder(bag, storage="mcap")
            r = run_attempt(env, seed, act, begin, recorder)
            r.update({"episode": index, "retries": retries, "faults": faults})
            if bag is not None:
                r["bag"] = str(bag)
            return r
        except PolicyError as e:
            return {"episode": index, "seed": seed, "success": False, "kind": "policy", "error": str(e),
                    "traceback": e.trace, "retries": retries, "faults": faults}
        except NodeError as e:
            faults.append(f"{type(e).__name__}: {e}"[-1500:])
            slot.restart()
            if retries >= max_retries:
                return {"episode": index, "seed": seed, "success": False, "kind": "fault",
                        "error": faults[-1], "retries": retries, "faults": faults}
            retries += 1
        finally:
            with contextlib.suppress(NodeError):  # a lost policy actor: this attempt's fault already
                end()
            if recorder is not None:
                with contextlib.suppress(Exception):
                    recorder.close()
