"""Over the wire: episode reset on a real node, both sim backends. A request on
openral/hal/reset is answered in HalStatus (episode id, request id, result); sim time never goes
back; what the accumulator held is retired and counted; the same seed and the same lockstep
actions give the same per-episode joint_states digest; a real-time node refuses a reset while a
policy drives and performs it once the watchdog holds."""

from __future__ import annotations

import math
import threading
import time

import pytest
from openral_client.process import connected_node, fresh_domain

pytestmark = pytest.mark.timeout(180)

PERIOD_NS = 50_000_000  # --rate 20
BACKENDS = ["mujoco", "twin"]


class Resets:
    """A writer of reset requests with the node's QoS (RELIABLE, KEEP_LAST 8, VOLATILE)."""

    def __init__(self, client):
        import openral_topics as topics
        from cyclonedds.core import Policy, Qos
        from cyclonedds.pub import DataWriter
        from cyclonedds.topic import Topic
        from cyclonedds.util import duration
        from openral_client.client import dds_topic, matched_readers
        from openral_msgs.msg.dds_ import ResetRequest_
        from openral_type_hashes import user_data

        self._type = ResetRequest_
        qos = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)), Policy.History.KeepLast(8),
                  Policy.Durability.Volatile, Policy.DataRepresentation(use_cdrv0_representation=True),
                  Policy.Userdata(user_data(ResetRequest_.__idl_typename__)))
        dp = client.participant
        self.writer = DataWriter(dp, Topic(dp, dds_topic("/", topics.RESET), ResetRequest_), qos=qos)
        end = time.monotonic() + 10
        while matched_readers(self.writer) == 0:
            assert time.monotonic() < end, "the node's reset reader never matched"
            time.sleep(0.01)

    def send(self, request_id: int, seed: int = 0, base=None, arm=None, obj=None) -> None:
        explicit = base is not None
        self.writer.write(self._type(
            request_id=request_id, seed=seed, has_initial_state=explicit,
            base_pose=list(base or [0.0] * 3), arm_joints=list(arm or [0.0] * 7),
            object_pose=list(obj or [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])))


def clock_reader(client):
    """A reader of rt/clock, what ROS 2 tools with use_sim_time follow."""
    import openral_topics as topics
    from cyclonedds.core import Policy, Qos
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic
    from cyclonedds.util import duration
    from openral_client.client import dds_topic
    from rosgraph_msgs.msg.dds_ import Clock_

    qos = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)), Policy.History.KeepLast(1000),
              Policy.Durability.Volatile, Policy.DataRepresentation(use_cdrv0_representation=True))
    dp = client.participant
    return DataReader(dp, Topic(dp, dds_topic("/", topics.CLOCK), Clock_), qos=qos)


def answer(client, request_id: int, timeout: float = 10.0):
    """The status that acknowledges `request_id` (done or refused)."""
    from openral_reset_results import RESULT_NONE

    return client.wait_status(lambda s: s.reset_request_id == request_id and s.last_reset_result != RESULT_NONE,
                              timeout=timeout)


def step(client, trace: int, backend: str, k: int = 0) -> None:
    """One closed-loop lockstep trace (action `k` of the script): send, wait until the node applied it."""
    k %= 7
    if backend == "twin":
        client.send_trace(trace, body_twist=[[0.05 * k, -0.02, 0, 0, 0, 0.1]], gripper=[0.01 * k])
    else:
        client.send_trace(trace, cartesian=[[0.2, -0.1 * (k % 3), 0.1, 0, 0.05, 0]], gripper=[0.03],
                          body_twist=[[0.1, 0.05, 0, 0, 0, -0.2]])
    client.wait_status(lambda s: s.last_applied_trace_id == trace, poll_s=0.0005)


@pytest.fixture(params=BACKENDS)
def lockstep(request, build_dir):
    with connected_node(build_dir, fresh_domain(), "--lockstep", "--lockstep-wait", "2.0", "--backend", request.param,
                        "--rate", "20", first_tick=0) as (client, proc):
        yield client, Resets(client), request.param


def test_reset_is_acknowledged_time_runs_on_and_what_was_pending_is_counted(lockstep):
    from openral_client.client import conserved
    from openral_client.digest import stamp_ns
    from openral_drop_reasons import EPISODE_RESET
    from openral_reset_results import RESULT_DONE

    client, resets, backend = lockstep
    clock = clock_reader(client)
    for trace in range(1, 6):
        step(client, trace, backend)
    before = client.latest_status()
    # A partial trace (one chunk of three): the lockstep node waits for the rest (2 s), so it is
    # still pending when the reset comes.
    client.send_trace(6, gripper=[0.02], chunk_count=3)
    time.sleep(0.3)
    resets.send(77, seed=3)
    s = answer(client, 77)
    assert s.last_reset_result == RESULT_DONE and s.episode_id == 1 and s.reset_request_id == 77
    assert s.resets_refused == 0
    assert s.tick == before.tick + 1 and s.sim_time_ns == before.sim_time_ns + PERIOD_NS  # one step, no jump
    assert s.episode_start_ns == s.sim_time_ns
    assert s.dropped[EPISODE_RESET] == 1 and s.pending == 0 and conserved(s)
    assert s.watchdog_tripped and s.trace_id == 0  # the reset tick holds; no old rows
    # The episode goes on where the node's trace order left off, and time keeps running.
    for trace in range(7, 10):
        step(client, trace, backend)
    last = client.latest_status()
    assert last.episode_id == 1 and last.episode_start_ns == s.episode_start_ns
    assert last.sim_time_ns == s.sim_time_ns + 3 * PERIOD_NS and conserved(last)
    client.wait_joint_state_at(last.sim_time_ns)
    stamps = [stamp_ns(js) for js in client.received["joint_states"].samples if stamp_ns(js) > 0]
    assert stamps == sorted(set(stamps)), "joint_states stamps went back or repeated across the reset"
    assert stamps[-1] == last.sim_time_ns
    end = time.monotonic() + 5
    ticks = []
    while time.monotonic() < end and (not ticks or ticks[-1] < last.sim_time_ns):
        ticks += [c.clock.sec * 1_000_000_000 + c.clock.nanosec for c in clock.take(N=1000)
                  if hasattr(c, "clock")]
        time.sleep(0.01)
    ticks = [t for t in ticks if t > 0]  # the initial state's stamp repeats until the first trace
    assert ticks == sorted(set(ticks)) and s.sim_time_ns in ticks and ticks[-1] == last.sim_time_ns


def episode(client, resets, backend, request_id: int, seed: int, first_trace: int, traces: int = 12):
    """Reset with `seed`, run the fixed action script; @return (digest, ticks, initial joint_states)."""
    from openral_client.digest import stamp_ns, trajectory_digest
    from openral_reset_results import RESULT_DONE

    resets.send(request_id, seed=seed)
    s = answer(client, request_id)
    assert s.last_reset_result == RESULT_DONE
    start = s.episode_start_ns
    for i in range(traces):
        step(client, first_trace + i, backend, k=i)
    end = start + traces * PERIOD_NS
    client.wait_joint_state_at(end)
    js = client.received["joint_states"].samples
    initial = next(m for m in js if stamp_ns(m) == start)
    digest, n = trajectory_digest(js, until_ns=end, since_ns=start)
    return digest, n, list(initial.position)


def test_same_seed_and_actions_give_the_same_episode_digest_another_seed_does_not(lockstep):
    client, resets, backend = lockstep
    step(client, 1, backend)  # some history before the first episode
    step(client, 2, backend)
    a, n_a, initial_a = episode(client, resets, backend, 1, seed=42, first_trace=10)
    b, n_b, initial_b = episode(client, resets, backend, 2, seed=42, first_trace=30)
    c, n_c, initial_c = episode(client, resets, backend, 3, seed=43, first_trace=50)
    assert n_a == n_b == n_c == 13  # the reset tick and one per trace
    assert initial_a == initial_b and a == b
    assert initial_c != initial_a and c != a
    assert client.latest_status().episode_id == 3


def test_explicit_initial_state_is_honoured(lockstep):
    from openral_client.client import joint_position
    from openral_client.digest import stamp_ns
    from openral_reset_results import RESULT_DONE

    client, resets, backend = lockstep
    base = [0.3, -0.2, 0.15]
    arm = [0.2, -0.6, 0.1, -2.2, 0.1, 1.7, 0.6]
    yaw = 0.4
    obj = [0.93, 0.04, 0.60, 0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)]
    resets.send(5, seed=999, base=base, arm=arm, obj=obj)
    s = answer(client, 5)
    assert s.last_reset_result == RESULT_DONE
    js = client.wait_joint_state_at(s.episode_start_ns)
    names = [f"base_{a}" for a in ("x", "y", "yaw")] + [f"panda_joint{i}" for i in range(1, 8)]
    tol = 0.0 if backend == "twin" else 0.01  # the reset tick's one physics step under the hold
    for name, want in zip(names, base + arm):
        assert joint_position(js, name) == pytest.approx(want, abs=tol), name
    if backend == "mujoco":
        pose = client.wait_sample("object_pose", lambda p: stamp_ns(p) == s.episode_start_ns)
        assert [pose.pose.position.x, pose.pose.position.y] == pytest.approx(obj[:2], abs=2e-3)
        assert pose.pose.position.z == pytest.approx(0.60, abs=5e-3)
        assert pose.pose.orientation.z == pytest.approx(obj[5], abs=5e-3)


def test_invalid_requests_are_refused_with_their_code_and_nothing_moves(lockstep):
    from openral_reset_results import REFUSED_INVALID

    client, resets, backend = lockstep
    step(client, 1, backend)
    before = client.latest_status()
    arm_ok = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
    resets.send(8, base=[0.0, 0.0, 0.0], arm=[math.nan] + arm_ok[1:])
    s = answer(client, 8)
    assert s.last_reset_result == REFUSED_INVALID and s.resets_refused == 1
    resets.send(9, base=[0.0, 0.0, 0.0], arm=arm_ok[:3] + [0.5] + arm_ok[4:])  # joint4 <= -0.0698
    s = answer(client, 9)
    assert s.last_reset_result == REFUSED_INVALID and s.resets_refused == 2
    resets.send(0, seed=1)  # request_id 0
    s = client.wait_status(lambda s: s.resets_refused == 3)
    assert s.last_reset_result == REFUSED_INVALID and s.reset_request_id == 0
    assert s.episode_id == 0 and s.tick == before.tick and s.sim_time_ns == before.sim_time_ns  # no tick ran


@pytest.mark.parametrize("backend", BACKENDS)
def test_real_time_reset_is_refused_while_commands_flow_and_done_once_the_watchdog_holds(build_dir, backend):
    from openral_reset_results import REFUSED_NOT_HELD, RESULT_DONE

    with connected_node(build_dir, fresh_domain(), "--backend", backend, "--rate", "20") as (client, _):
        resets = Resets(client)
        streaming = threading.Event()
        streaming.set()

        def policy():
            trace = 1
            while streaming.is_set():
                client.send_trace(trace, body_twist=[[0.1, 0, 0, 0, 0, 0]] * 4)
                trace += 1
                time.sleep(0.02)

        thread = threading.Thread(target=policy)
        thread.start()
        try:
            client.wait_status(lambda s: s.traces_taken > 5 and not s.watchdog_tripped)
            resets.send(1, seed=7)
            s = answer(client, 1)
        finally:
            streaming.clear()
            thread.join()
        assert s.last_reset_result == REFUSED_NOT_HELD and s.resets_refused == 1 and s.episode_id == 0
        assert not s.watchdog_tripped
        held = client.wait_status(lambda h: h.watchdog_tripped and h.tick > s.tick, timeout=5)  # command_timeout 1 s
        resets.send(2, seed=7)
        s = answer(client, 2)
        assert s.last_reset_result == RESULT_DONE and s.episode_id == 1 and s.resets_refused == 1
        assert s.sim_time_ns > held.sim_time_ns and s.episode_start_ns == s.sim_time_ns
