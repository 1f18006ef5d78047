"""One batched policy (`batched = True`: B stacked observations -> (B, 12) actions) for B envs
that each run their own episode loop, in threads of this process or in Ray env actors
(openral_client.ray_eval's policy actor wraps one).

The policy runs once every env that is in an episode has handed in its observation: a batch is
never missing an active env, so each env's actions are the ones a lockstep loop over the B envs
would get, whatever their pace. Row k of a batch is env k's observation; an env between episodes
contributes its last one, and its action is dropped (its state in the policy is set again by
begin(), through the policy's `reset_env(index, seed)`).

begin(k, seed) before env k's episode, act(k, obs) for each of its steps (blocks until the
batch ran), end(k) when its episode ends or is abandoned (a fault): end lets the others go on.
"""

from __future__ import annotations

import threading
import traceback

import numpy as np

from openral_client.episodes import PolicyError


class Batcher:
    def __init__(self, policy, size: int) -> None:
        self.policy, self.size = policy, size
        self._cond = threading.Condition()
        self._active: set[int] = set()
        self._pending: dict[int, dict] = {}
        self._last: dict[int, dict] = {}
        self._results: dict[int, object] = {}
        self.calls = 0

    def begin(self, k: int, seed: int) -> None:
        with self._cond:
            if hasattr(self.policy, "reset_env"):
                self.policy.reset_env(k, seed)
            self._active.add(k)

    def end(self, k: int) -> None:
        with self._cond:
            self._active.discard(k)
            self._pending.pop(k, None)
            self._results.pop(k, None)
            self._run_if_ready()

    def act(self, k: int, obs: dict):
        with self._cond:
            if k not in self._active:
                raise RuntimeError(f"env {k} acts outside an episode (begin() first)")
            self._pending[k] = self._last[k] = obs
            self._run_if_ready()
            while k not in self._results:
                self._cond.wait()
            got = self._results.pop(k)
        if isinstance(got, PolicyError):
            raise got
        return got

    def _run_if_ready(self) -> None:
        """Under the lock: the batch, once every active env has an observation in."""
        if not self._pending or not self._active <= self._pending.keys():
            return
        some = next(iter(self._pending.values()))
        rows = [self._pending.get(k) or self._last.get(k) or some for k in range(self.size)]
        try:
            actions = np.asarray(self.policy({key: np.stack([r[key] for r in rows]) for key in some}))
            if actions.shape[0] != self.size:
                raise ValueError(f"a batched policy returned {actions.shape[0]} actions for {self.size} envs")
            out = {k: actions[k] for k in self._pending}
        except Exception as e:  # noqa: BLE001 (the policy's error, given to every env of the batch)
            err = PolicyError(f"{type(e).__name__}: {e}", traceback.format_exc())
            out = dict.fromkeys(self._pending, err)
        self.calls += 1
        self._results.update(out)
        self._pending.clear()
        self._cond.notify_all()
