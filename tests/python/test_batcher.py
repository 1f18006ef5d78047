"""openral_client.batcher: a batched policy runs once all envs in an episode have handed in
their observation, so each env's actions do not depend on the others' pace; an env that ends
(or faults) releases the others; a policy that raises is a PolicyError for every env of the batch."""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest
from openral_client.batcher import Batcher
from openral_client.episodes import PolicyError


class Counter:
    """Batched: env k's action is (its seed, its steps so far), so a batch that ran without an
    active env, or ran an env's row twice, shows in the numbers."""

    batched = True

    def __init__(self) -> None:
        self.seeds, self.steps, self.batches = {}, {}, []

    def reset_env(self, k, seed):
        self.seeds[k], self.steps[k] = seed, 0

    def __call__(self, obs):
        self.batches.append(obs["x"].copy())
        out = np.zeros((len(obs["x"]), 2))
        for k in range(len(obs["x"])):
            self.steps[k] = self.steps.get(k, 0) + 1
            out[k] = (self.seeds.get(k, -1), self.steps[k])
        return out


def _env(b: Batcher, k: int, steps: int, delay: float, out: list) -> None:
    for i in range(steps):
        time.sleep(delay)  # envs of different pace
        out.append(tuple(b.act(k, {"x": np.array([k, i], dtype=float)})))
    b.end(k)


def test_each_env_gets_its_own_actions_whatever_the_pace():
    policy = Counter()
    b = Batcher(policy, 2)
    got: dict[int, list] = {0: [], 1: []}
    b.begin(0, 7)
    b.begin(1, 9)  # both in their episodes before either acts
    threads = [threading.Thread(target=_env, args=(b, 0, 5, 0.0, got[0])),
               threading.Thread(target=_env, args=(b, 1, 3, 0.01, got[1]))]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=10)
    assert got[0] == [(7, i) for i in range(1, 6)]
    assert got[1] == [(9, i) for i in range(1, 4)]
    # The fast env 0 waited for env 1 while it was in its episode: env 1's three steps rode in
    # env 0's first three batches, whatever the threads' timing.
    assert len(policy.batches) == 5
    assert [list(batch[1]) for batch in policy.batches[:3]] == [[1, 0], [1, 1], [1, 2]]


def test_an_env_that_ends_mid_wait_releases_the_other():
    b = Batcher(Counter(), 2)
    b.begin(0, 1)
    b.begin(1, 2)
    out = []
    t = threading.Thread(target=lambda: out.append(b.act(0, {"x": np.zeros(2)})))
    t.start()
    t.join(timeout=0.2)
    assert t.is_alive()  # env 1 is in an episode and has not acted
    b.end(1)  # e.g. its node died: it leaves the batch
    t.join(timeout=10)
    assert not t.is_alive() and tuple(out[0]) == (1, 1)


def test_a_policy_that_raises_is_a_policy_error_with_its_traceback():
    class Broken:
        batched = True

        def __call__(self, obs):
            raise ZeroDivisionError("in the policy")

    b = Batcher(Broken(), 1)
    b.begin(0, 0)
    with pytest.raises(PolicyError) as e:
        b.act(0, {"x": np.zeros(2)})
    assert "ZeroDivisionError: in the policy" in str(e.value) and "Traceback" in e.value.trace
    with pytest.raises(RuntimeError):
        b.act(3, {"x": np.zeros(2)})  # never began
