"""openral_client.episodes through a plain `openral-eval` (no Ray) on real lockstep nodes: a node
SIGKILLed mid-episode is restarted and its episode rerun from the start; a worker process
SIGKILLed mid-episode has its episode rerun by a new worker (its orphaned node killed first); a
node killed under a batched policy leaves the other env's episode as it was. Each rerun episode is
counted once, with retries 1, and has the clean run's trajectory digest. A policy that raises
ends its episode as a scored failure with its traceback; the run goes on."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from eval_runs import outcomes, run_eval

pytestmark = pytest.mark.timeout(240)
FAULTS = Path(__file__).with_name("fault_policies.py")


def _eval(build_dir, tmp_path, name: str, *args: str, ok: bool = True) -> dict:
    marks = tmp_path / f"marks-{name}"
    marks.mkdir()
    return run_eval(build_dir, tmp_path, name, *args, ok=ok, env={**os.environ, "OPENRAL_FAULT_MARKS": str(marks)})


_outcomes = outcomes


@pytest.fixture(scope="module")
def clean(build_dir, tmp_path_factory):
    return _eval(build_dir, tmp_path_factory.mktemp("clean"), "clean")


@pytest.mark.parametrize("name, args", [
    ("node", ("--policy", f"{FAULTS}:KillNodeOnce")),
    ("worker", ("--robots", "2", "--policy", f"{FAULTS}:KillSelfOnce")),
    ("batched", ("--batch-size", "2", "--policy", f"{FAULTS}:BatchedKillNodeOnce")),
])
def test_an_episode_lost_to_the_machinery_is_rerun_and_counted_once(build_dir, tmp_path, clean, name, args):
    s = _eval(build_dir, tmp_path, name, *args)
    assert _outcomes(s) == _outcomes(clean)  # the rerun is the episode a clean run has, bit for bit
    assert [e["retries"] for e in s["episodes"]] == [0, 1, 0]  # seed 41 (fault_policies.SEED) was rerun
    assert s["retried"] == 1 and s["episodes_run"] == 3 and s["successes"] == 3 and s["episodes_lost"] == []
    assert [f["episode"] for f in s["faults"]] == [1] and s["faults"][0]["rerun"]
    assert not s["errors"]


def test_a_policy_that_raises_is_an_episode_error_with_its_traceback(build_dir, tmp_path, clean):
    s = _eval(build_dir, tmp_path, "raises", "--policy", f"{FAULTS}:Raises", ok=False)
    assert s["episodes_run"] == 3 and s["successes"] == 2 and s["faults"] == []  # scored: the policy's failure
    (err,) = s["errors"]
    assert err["episode"] == 1 and err["kind"] == "policy" and "a policy bug at step 40" in err["error"]
    assert "fault_policies.py" in err["traceback"]
    assert _outcomes({"episodes": [e for e in s["episodes"] if e["episode"] != 1]}) == \
        [o for o in _outcomes(clean) if o[0] != 1]
