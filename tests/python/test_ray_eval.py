"""openral-eval --ray on a real two-node Ray cluster on loopback (tests/python/ray_cluster.py):
the same episodes, bit for bit, as a plain run, K = 2 and --batch-size 2; env actors on both
nodes; a batched policy in one policy actor; bags back to the driver; an env actor SIGKILLed
mid-episode, or only its node, loses no episode (rerun from its start, counted once with
retries 1) and leaves no node behind; a policy that raises is an episode error with its
traceback."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from eval_runs import outcomes, run_eval

pytestmark = pytest.mark.timeout(300)
FAULTS = Path(__file__).with_name("fault_policies.py")
BATCHED = "openral_client.policies:BatchedScriptedPick"


@pytest.fixture(scope="module")
def cluster(build_dir, tmp_path_factory):
    from ray_cluster import LocalCluster

    marks = tmp_path_factory.mktemp("fault-marks")
    c = LocalCluster({"OPENRAL_FAULT_MARKS": str(marks), "OPENRAL_BUILD_DIR": str(build_dir)})
    try:
        import ray

        ray.init(address=c.address, logging_level="WARNING", log_to_driver=False)
        try:
            alive = [n for n in ray.nodes() if n["Alive"]]
            assert len(alive) == 2 and {n["NodeManagerAddress"] for n in alive} == {"127.0.0.1"}
        finally:
            ray.shutdown()
        yield c
    finally:
        c.stop()


def _ray(cluster, build_dir, tmp_path, name: str, *args: str, ok: bool = True) -> dict:
    from openral_client import eval as openral_eval

    summary = tmp_path / f"{name}.json"
    rc = openral_eval.main(["--episodes", "3", "--seed", "40", "--cameras", "none", "--build", str(build_dir),
                            "--no-progress", "--summary", str(summary), "--ray", cluster.address, *args])
    assert (rc == 0) == ok
    return json.loads(summary.read_text())


def _plain(build_dir, tmp_path, name: str, *args: str) -> dict:
    return run_eval(build_dir, tmp_path, name, *args)


_outcomes = outcomes


@pytest.fixture(scope="module")
def plain(build_dir, tmp_path_factory):
    return _plain(build_dir, tmp_path_factory.mktemp("plain"), "plain")


def test_every_way_of_running_gives_the_same_episodes(cluster, build_dir, tmp_path, plain):
    k2 = _plain(build_dir, tmp_path, "k2", "--robots", "2")
    b2 = _plain(build_dir, tmp_path, "b2", "--batch-size", "2", "--policy", BATCHED)
    on_ray = _ray(cluster, build_dir, tmp_path, "ray", "--robots", "2")
    assert _outcomes(plain) == _outcomes(k2) == _outcomes(b2) == _outcomes(on_ray)
    assert all(e["success"] for e in plain["episodes"])
    assert on_ray["ray_nodes"] == 2 and on_ray["robots"] == 2 and on_ray["policy_actor"] is None
    assert len({e["ray_node"] for e in on_ray["episodes"]}) == 2  # the env actors were spread over both nodes
    assert all(e["host"] and e["actor"].startswith("env") for e in on_ray["episodes"])


def test_a_batched_policy_runs_once_in_a_policy_actor_and_bags_come_back(cluster, build_dir, tmp_path, plain):
    rec = tmp_path / "bags"
    s = _ray(cluster, build_dir, tmp_path, "policy-actor", "--batch-size", "2", "--policy", BATCHED,
             "--policy-resources", '{"CPU": 1}', "--record", str(rec))
    assert _outcomes(s) == _outcomes(plain)
    assert s["batch_size"] == 2 and s["policy_actor"]["calls"] >= max(e["steps"] for e in s["episodes"])
    for e in s["episodes"]:
        assert Path(e["bag"]).parent == rec and list(Path(e["bag"]).glob("*.mcap"))


@pytest.mark.parametrize("policy", ["KillSelfOnce", "KillNodeOnce"])
def test_a_lost_env_actor_or_node_loses_no_episode(cluster, build_dir, tmp_path, plain, policy):
    s = _ray(cluster, build_dir, tmp_path, policy, "--robots", "2", "--policy", f"{FAULTS}:{policy}")
    assert _outcomes(s) == _outcomes(plain)
    assert [e["retries"] for e in s["episodes"]] == [0, 1, 0]
    assert s["retried"] == 1 and s["successes"] == 3 and s["episodes_lost"] == [] and not s["errors"]
    assert [f["episode"] for f in s["faults"]] == [1]
    assert ("env actor" in s["faults"][0]["fault"]) == (policy == "KillSelfOnce")
    assert cluster.processes(b"panda_mobile_hal") == []  # the killed actor's node went with it


def test_an_env_actor_lost_under_the_policy_actor_holds_no_batch_up(cluster, build_dir, tmp_path, plain):
    s = _ray(cluster, build_dir, tmp_path, "actor-batched", "--batch-size", "2", "--policy",
             f"{FAULTS}:BatchedKillEnvActorOnce")
    assert _outcomes(s) == _outcomes(plain)  # the other env's episode went on, unchanged
    assert [e["retries"] for e in s["episodes"]] == [0, 1, 0] and s["retried"] == 1
    assert [f["episode"] for f in s["faults"]] == [1] and "env actor" in s["faults"][0]["fault"]
    assert cluster.processes(b"panda_mobile_hal") == []


def test_a_lost_policy_actor_is_restarted_and_the_episodes_in_flight_rerun(cluster, build_dir, tmp_path, plain):
    s = _ray(cluster, build_dir, tmp_path, "policy-lost", "--batch-size", "2", "--policy",
             f"{FAULTS}:BatchedKillSelfOnce")
    assert _outcomes(s) == _outcomes(plain)
    assert s["episodes"][1]["retries"] == 1 and s["retried"] >= 1 and not s["errors"] and s["episodes_lost"] == []
    assert all("policy actor is lost" in f["fault"] for f in s["faults"])


def test_a_policy_that_raises_on_ray_is_an_episode_error(cluster, build_dir, tmp_path):
    s = _ray(cluster, build_dir, tmp_path, "raises", "--robots", "2", "--policy", f"{FAULTS}:Raises", ok=False)
    assert s["episodes_run"] == 3 and s["successes"] == 2 and s["episodes_lost"] == []
    (err,) = s["errors"]
    assert err["episode"] == 1 and "a policy bug" in err["error"] and "fault_policies.py" in err["traceback"]


def test_what_the_cluster_cannot_place_is_refused_not_waited_for(cluster, build_dir, tmp_path):
    with pytest.raises(SystemExit, match="GPU 0, not the GPU 1 needed"):
        _ray(cluster, build_dir, tmp_path, "gpu", "--batch-size", "2", "--policy", BATCHED,
             "--policy-resources", '{"GPU": 1}')


def test_env_actors_that_cannot_start_end_the_run_with_a_fatal_error(cluster, build_dir, tmp_path, monkeypatch):
    monkeypatch.setenv("OPENRAL_NODE_EXE", "")  # --node sets it in this process: undone after
    s = _ray(cluster, build_dir, tmp_path, "no-node", "--robots", "1", "--node", str(tmp_path / "no-such-node"),
             ok=False)
    assert s["episodes_run"] == 0 and any("keep failing" in e.get("fatal", "") for e in s["errors"])
    assert "no-such-node" in json.dumps(s["errors"]) or "no-such-node" in json.dumps(s["faults"])
