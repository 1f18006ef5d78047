"""openral_hal.PolicyLink against real nodes (Cyclone DDS on loopback, MuJoCo and the twin),
checked against the independent pure-Python client (HalClient on the PyPI cyclonedds binding):
the C++ slot inverse sends what the Python dispatcher sends, bit for bit; the tick the link
returns is the one the node published; resets, drops, images, recording and threads."""

from __future__ import annotations

import subprocess
import sys
import threading
import time

import numpy as np
import openral_hal
import pytest
from conftest import ROBOT_YAML
from hypothesis import given
from hypothesis import strategies as st
from openral_client.client import HalClient
from openral_client.digest import stamp_ns
from openral_client.dispatcher import Dispatcher, DispatchError
from openral_client.process import fresh_domain, hal_node

pytestmark = pytest.mark.timeout(120)

LAYOUTS = ("robosuite_panda_omron", "adr_panda_mobile")
LOCKSTEP = ("--backend", "mujoco", "--rate", "20", "--lockstep", "--lockstep-wait", "1.0")


def _link(domain: int, namespace: str = "/", layout: str = "robosuite_panda_omron", **kw) -> openral_hal.PolicyLink:
    link = openral_hal.PolicyLink(domain, namespace=namespace, robot_yaml=str(ROBOT_YAML), layout=layout,
                                  check_constants=False, **kw)
    assert link.wait_matched(10.0), "the link's chunk writers matched no node"
    return link


def _action(arm=(0, 0, 0, 0, 0, 0), base=(0, 0, 0), gripper=-1.0) -> np.ndarray:
    return np.array([*arm, 0.0, *base, gripper, -1.0])


# --- the slot inverse: the dispatcher's algorithm in C++ ---------------------------------------
values = st.one_of(st.floats(-1.5, 1.5, allow_nan=False), st.sampled_from([0.0, -0.0, 1.0, -1.0, 0.5, 1e-300]))


@pytest.mark.parametrize("layout", LAYOUTS)
@given(data=st.data())
def test_slot_inverse_is_the_dispatchers_inverse_bit_for_bit(description, layout, data):
    hal_layout = description.layout(layout)
    inverse = openral_hal.SlotInverse(hal_layout, check_constants=False)
    dispatcher = Dispatcher.from_robot_yaml(ROBOT_YAML, layout, check_constants=False)
    row = data.draw(st.lists(values, min_size=inverse.size, max_size=inverse.size))
    trace = dispatcher.dispatch(row)
    got = inverse.invert(row)
    assert got.exact == trace.exact
    if trace.cartesian is not None:
        assert got.cartesian.tobytes() == np.array(trace.cartesian[0]).tobytes()
    if trace.body_twist is not None:
        assert got.body_twist.tobytes() == np.array(trace.body_twist[0]).tobytes()
    if trace.gripper is not None:
        assert np.float64(got.gripper).tobytes() == np.float64(trace.gripper[0]).tobytes()


def test_slot_inverse_refuses_what_the_dispatcher_refuses(description):
    layout = description.layout("robosuite_panda_omron")
    strict = openral_hal.SlotInverse(layout, check_constants=True)
    dispatcher = Dispatcher.from_robot_yaml(ROBOT_YAML, "robosuite_panda_omron")
    torso = _action()
    torso[6] = 0.5
    for bad, match in ((torso, "constant"), (_action() * np.nan, "not finite")):
        with pytest.raises(DispatchError):
            dispatcher.dispatch(bad)
        with pytest.raises(ValueError, match=match):
            strict.invert(bad)
    with pytest.raises(ValueError, match=r"expected \(12,\)"):
        strict.invert(np.zeros(11))


# --- against a node -----------------------------------------------------------------------------
@pytest.fixture
def lockstep_node(build_dir):
    domain = fresh_domain()
    with hal_node(build_dir, domain, *LOCKSTEP) as proc:
        yield domain, proc


def test_a_step_is_the_tick_that_applied_the_trace_as_the_python_client_sees_it(lockstep_node):
    domain, _ = lockstep_node
    link = _link(domain)
    witness = HalClient(domain)  # the independent implementation reads the same tick
    # Matched before the first trace: a lockstep node re-sends its initial tick only until then.
    witness.wait_status(lambda s: True, timeout=10.0)
    first = link.wait_status("any", 0, 10.0)
    assert first is not None
    trace = first.last_applied_trace_id
    for _ in range(5):
        trace += 1
        got = link.step(_action(arm=(0, 0, 0.5, 0, 0, 0), base=(0.3, 0, 0), gripper=1.0), trace, 10.0)
        assert got is not None
        status, tick = got
        assert status.last_applied_trace_id == status.trace_id == trace
        assert tick.stamp_ns == status.sim_time_ns == status.tick * status.period_ns
    js = witness.wait_joint_state_at(tick.stamp_ns, timeout=5.0)
    assert list(tick.position) == list(js.position)  # the wire order of robot.yaml, as published
    assert list(tick.velocity) == list(js.velocity)
    ee = witness.wait_sample("ee_pose", lambda m: stamp_ns(m) == tick.stamp_ns, 5.0).pose
    assert list(tick.ee) == [ee.position.x, ee.position.y, ee.position.z,
                             ee.orientation.x, ee.orientation.y, ee.orientation.z, ee.orientation.w]
    assert tick.obj is not None and link.has_object
    assert status.conserved() and status.pending == 0 and status.dropped.sum() == 0
    assert status.applied == 5 * 3  # three chunks a trace: cartesian, gripper, base
    assert tick.position[0] > 0.02 and tick.position[10] < 0.08  # drove forward, gripper closing
    link.close()


def test_the_link_sends_what_the_python_dispatcher_sends(lockstep_node):
    """The node applies the same env action from both clients: its status echoes the OSC
    delta it packed, bit for bit."""
    domain, _ = lockstep_node
    link = _link(domain)
    dispatcher = Dispatcher.from_robot_yaml(ROBOT_YAML, "robosuite_panda_omron", check_constants=False)
    action = _action(arm=(0.3, -0.1 / 3, 1e-17, 0.25, 0.7, -0.9), base=(0.1, 0.2, 0.3), gripper=0.37)
    trace = link.wait_status("any", 0, 10.0).last_applied_trace_id + 1
    status, _ = link.step(action, trace, 10.0)
    expected = dispatcher.dispatch(action)
    assert list(status.last_cartesian_delta) == expected.cartesian[0]
    link.close()


def test_reset_request_starts_the_episode_the_link_waits_for(lockstep_node):
    domain, _ = lockstep_node
    link = _link(domain)
    status = link.wait_status("any", 0, 10.0)
    assert link.send_reset(status.reset_request_id + 1, 5)
    done = link.wait_status("reset", status.reset_request_id + 1, 10.0)
    assert done is not None and done.last_reset_result == 1 and done.episode_id == status.episode_id + 1
    tick = link.wait_tick(done.episode_start_ns, 10.0)
    assert tick is not None and tick.stamp_ns == done.episode_start_ns
    arm = [0.05, -0.7, 0.02, -2.3, 0.0, 1.6, 0.8]
    assert link.send_reset(done.reset_request_id + 1, 0, {"base_pose": [0.02, -0.03, 0.05], "arm_joints": arm,
                                                          "object_pose": [0.95, 0.02, 0.6, 0, 0, 0, 1]})
    given_state = link.wait_status("reset", done.reset_request_id + 1, 10.0)
    tick = link.wait_tick(given_state.episode_start_ns, 10.0)
    np.testing.assert_allclose(tick.position[3:10], arm, atol=1e-3)
    with pytest.raises(ValueError, match="arm_joints"):
        link.send_reset(99, 0, {"arm_joints": [0.0] * 6})
    link.close()


def test_bad_actions_raise_and_send_nothing(lockstep_node):
    domain, _ = lockstep_node
    link = _link(domain)
    status = link.wait_status("any", 0, 10.0)
    infinite = _action()
    infinite[2] = np.inf
    with pytest.raises(ValueError, match="not finite"):
        link.send(infinite, status.last_applied_trace_id + 1)
    with pytest.raises(ValueError, match="shape"):
        link.send(np.zeros(7), status.last_applied_trace_id + 1)
    with pytest.raises(ValueError, match="rows"):
        link.send(np.zeros((65, 12)), status.last_applied_trace_id + 1)
    after, _ = link.step(_action(), status.last_applied_trace_id + 1, 10.0)
    assert after.received == status.received + 3  # only the good trace's chunks reached the node
    assert after.dropped.sum() == 0 and link.take_drops() == []
    link.close()


def test_drops_of_a_stale_trace_are_counted_and_reported(lockstep_node):
    domain, _ = lockstep_node
    link = _link(domain)
    trace = link.wait_status("any", 0, 10.0).last_applied_trace_id + 1
    link.step(_action(), trace, 10.0)
    link.send(_action(), trace)  # the same id again: STALE, three chunks
    trace += 1
    status, _ = link.step(_action(), trace, 10.0)
    drops = []
    for _ in range(50):
        drops += link.take_drops()
        if len(drops) >= 3:
            break
        time.sleep(0.05)
    assert [d[3] for d in drops] == [9, 9, 9] and {d[1] for d in drops} == {trace - 1}
    assert status.dropped[9] == 3 and status.conserved()
    link.close()


def test_images_are_the_frames_of_the_tick_without_a_copy(build_dir):
    domain = fresh_domain()
    with hal_node(build_dir, domain, *LOCKSTEP, cameras="robot0_eye_in_hand,robot0_agentview_left"):
        link = _link(domain)
        from openral_client.cameras import CameraReader

        witness = HalClient(domain)
        readers = {n: CameraReader(witness.participant, n) for n in ("robot0_agentview_left", "robot0_eye_in_hand")}
        status = link.wait_status("any", 0, 10.0)
        assert sorted(status.camera_names) == sorted(readers)
        link.open_cameras(sorted(readers))
        assert link.cameras == sorted(readers)
        for _ in range(1000):  # both clients matched (the node re-sends its initial frames until the first trace)
            for r in readers.values():
                r.poll()
            if all(r.frames.images for r in readers.values()) and link.wait_tick(status.sim_time_ns, 0.01, False, 0.0):
                break
            time.sleep(0.01)
        trace = status.last_applied_trace_id
        for _ in range(3):
            trace += 1
            status, tick = link.step(_action(arm=(0, 0, 0.5, 0, 0, 0), base=(0.3, 0, 0)), trace, 10.0)
        assert tick is not None and tick.stale_images == 0
        # Per camera, in camera_names' order: the node's counts, and the frames this link took.
        assert len(status.camera_frames_rendered) == len(status.camera_names) == 2
        assert sum(status.camera_frames_rendered) == status.frames_rendered
        assert list(status.camera_frames_skipped) == [0, 0]
        received = link.frames_received
        assert len(received) == 2 and all(n >= 4 for n in received), received  # tick 0 and the 3 steps
        images = tick.images
        for name, img in zip(link.cameras, images):
            assert img.shape == (128, 128, 3) and img.dtype == np.uint8
            assert not img.flags.writeable and not img.flags.owndata  # the frame's own buffer
            assert img.std() > 5
            theirs = None
            for _ in range(200):
                theirs = readers[name].image_at(tick.stamp_ns)
                if theirs is not None:
                    break
                time.sleep(0.02)
            np.testing.assert_array_equal(img, theirs)
        again = tick.images[0]
        assert again.__array_interface__["data"][0] == images[0].__array_interface__["data"][0]
        link.close()
        del tick
        assert images[0].sum() >= 0  # the array keeps its frame alive after the link is gone


def test_recording_gives_each_samples_cdr_and_the_chunks_sent(lockstep_node):
    from openral_client.bag import typestore

    store = typestore()
    domain, _ = lockstep_node
    link = _link(domain)
    link.recording = True
    assert link.recording
    trace = link.wait_status("any", 0, 10.0).last_applied_trace_id
    for _ in range(3):
        trace += 1
        status, _ = link.step(_action(base=(0.2, 0, 0)), trace, 10.0)
    link.wait_status("after_tick", 10**18, 0.2)
    recorded = link.take_recorded()
    keys = {k for k, *_ in recorded}
    assert {"joint_states", "status", "ee_pose", "object_pose", "cartesian_delta", "gripper_position",
            "body_twist"} <= keys
    js = [(s, cdr) for k, s, _, cdr in recorded if k == "joint_states" and s == status.sim_time_ns]
    msg = store.deserialize_cdr(js[0][1], "sensor_msgs/msg/JointState")
    assert msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec == status.sim_time_ns
    twists = [store.deserialize_cdr(cdr, "openral_msgs/msg/BodyTwistChunk")
              for k, _, _, cdr in recorded if k == "body_twist"]
    assert [m.header.trace_id for m in twists] == [trace - 2, trace - 1, trace]
    assert all(m.rows[0].twist[0] == 0.2 for m in twists)
    link.recording = False
    assert link.take_recorded() == []
    link.close()


def test_threads_drive_two_links_at_once_and_share_one(build_dir):
    """Two namespaced nodes on one domain, a thread stepping each link while a third thread
    reads both links' state: every trace applied, nothing dropped, no thread waits for another's
    GIL-free wait."""
    domain = fresh_domain()
    with hal_node(build_dir, domain, *LOCKSTEP, "--namespace", "/robot1"), \
            hal_node(build_dir, domain, *LOCKSTEP, "--namespace", "/robot2"):
        links = [_link(domain, f"/robot{k}") for k in (1, 2)]
        results, errors = {}, []
        stop = threading.Event()

        def drive(k: int) -> None:
            try:
                link = links[k]
                trace = link.wait_status("any", 0, 10.0).last_applied_trace_id
                for _ in range(40):
                    trace += 1
                    got = link.step(_action(base=(0.1 * (k + 1), 0, 0)), trace, 10.0)
                    assert got is not None and got[0].last_applied_trace_id == trace
                results[k] = got[0]
            except BaseException as e:  # noqa: BLE001 (reported by the test thread)
                errors.append(e)

        def watch() -> None:
            while not stop.is_set():
                for link in links:
                    link.status  # noqa: B018 (reads under the link's lock)
                    link.take_drops()
                    link.wait_status("after_tick", 10**18, 0.001)

        threads = [threading.Thread(target=drive, args=(k,)) for k in (0, 1)] + [threading.Thread(target=watch)]
        for t in threads:
            t.start()
        for t in threads[:2]:
            t.join(60)
        stop.set()
        threads[2].join(10)
        assert not errors, errors
        for k in (0, 1):
            s = results[k]
            assert s.conserved() and s.dropped.sum() == 0 and s.applied == 40 * 3
        t1, t2 = (link.wait_tick(results[k].sim_time_ns, 5.0) for k, link in enumerate(links))
        assert t2.position[0] > t1.position[0] > 0.05  # each node drove at its own link's speed
        for link in links:
            link.close()


def test_a_link_closed_after_a_step_does_not_wait_for_the_nodes_acknowledgement(build_dir):
    """The node acknowledges chunks only when a writer's heartbeat asks (every 100 ms): a link whose
    writers lingered for that waited about 0.12 s in every close (every env's, every test's)."""
    took = []
    for _ in range(2):  # the faster of two: a loaded host may stall one close
        domain = fresh_domain()
        with hal_node(build_dir, domain, *LOCKSTEP):
            link = _link(domain)
            trace = link.wait_status("any", 0, 10.0).last_applied_trace_id
            for _ in range(20):  # the first write asks for an acknowledgement; those soon after do not
                trace += 1
                assert link.step(_action(), trace, 10.0) is not None
            t0 = time.monotonic()
            link.close()
            took.append(time.monotonic() - t0)
    assert min(took) < 0.06, took


def test_closing_the_link_that_made_the_domain_leaves_one_that_joined_it_working(build_dir):
    """A link makes its process' participant domain (without writer linger) unless another link or
    client has it: closing the first link must not take the domain from under the second."""
    domain = fresh_domain()
    with hal_node(build_dir, domain, *LOCKSTEP, "--namespace", "/robot1"), \
            hal_node(build_dir, domain, *LOCKSTEP, "--namespace", "/robot2"):
        first, second = _link(domain, "/robot1"), _link(domain, "/robot2")
        trace = second.wait_status("any", 0, 10.0).last_applied_trace_id
        first.close()
        for _ in range(5):
            trace += 1
            got = second.step(_action(base=(0.2, 0, 0)), trace, 10.0)
            assert got is not None and got[0].last_applied_trace_id == trace
        assert got[0].conserved() and got[0].dropped.sum() == 0
        second.close()
        again = _link(domain, "/robot1")  # the domain id is usable again in this process
        assert again.wait_status("any", 0, 10.0) is not None
        again.close()


_MAKE_IN_THREADS = """
import sys, threading
import openral_hal as hal
done = False
def others():  # pybind11 objects made and freed all along, as an env's step does
    while not done:
        hal.Snapshot()
def links(domain):
    for _ in range(15):
        hal.PolicyLink(domain, robot_yaml=sys.argv[1], layout="robosuite_panda_omron", check_constants=False).close()
threads = [threading.Thread(target=others) for _ in range(2)]
makers = [threading.Thread(target=links, args=(int(d),)) for d in sys.argv[2:]]
for t in threads + makers:
    t.start()
for t in makers:
    t.join()
done = True
for t in threads:
    t.join()
print("ok")
"""


def test_links_made_in_several_threads_at_once_leave_the_modules_objects_intact():
    # A vector env starts its nodes' links side by side, and openral-eval --batch-size starts
    # one per thread: a link's construction releases the GIL only for the participant, never
    # while pybind11 registers the new object (that corrupted other threads' objects: "Tried to
    # deallocate unregistered instance", an abort). In a process of its own, so an abort fails
    # this test and not the session.
    r = subprocess.run([sys.executable, "-c", _MAKE_IN_THREADS, str(ROBOT_YAML),
                        *(str(fresh_domain()) for _ in range(3))], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0 and r.stdout.strip() == "ok", r.stdout + r.stderr


def test_a_link_without_a_node_says_so():
    link = openral_hal.PolicyLink(fresh_domain(), robot_yaml=str(ROBOT_YAML), layout="robosuite_panda_omron")
    assert not link.wait_matched(0.2)
    assert link.status is None and link.wait_status("any", 0, 0.05) is None
    assert link.wait_tick(0, 0.05) is None
    with pytest.raises(openral_hal.ConfigError, match="layout"):
        openral_hal.PolicyLink(fresh_domain(), robot_yaml=str(ROBOT_YAML), layout="no_such_layout")
    with pytest.raises(openral_hal.ConfigError, match="namespace"):
        openral_hal.PolicyLink(fresh_domain(), namespace="/bad//ns", robot_yaml=str(ROBOT_YAML))


def test_an_object_is_known_from_its_pose_writer_before_any_pose():
    """has_object comes from discovery: a pose in flight (a lost datagram is repaired only on a
    heartbeat) would leave a tick without its object otherwise."""
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.pub import DataWriter
    from cyclonedds.topic import Topic
    from geometry_msgs.msg.dds_ import PoseStamped_

    domain = fresh_domain()
    link = openral_hal.PolicyLink(domain, robot_yaml=str(ROBOT_YAML), layout="robosuite_panda_omron")
    dp = DomainParticipant(domain)
    DataWriter(dp, Topic(dp, "rt/openral/hal/ee_pose", PoseStamped_))
    time.sleep(0.3)
    assert not link.has_object  # another pose writer is not an object's
    writer = DataWriter(dp, Topic(dp, "rt/openral/hal/object_pose", PoseStamped_))  # never writes
    end = time.monotonic() + 5.0
    while not link.has_object and time.monotonic() < end:
        time.sleep(0.01)
    assert link.has_object
    del writer
    link.close()


def test_a_node_without_an_object_offers_no_object_pose_and_its_ticks_have_none(build_dir):
    domain = fresh_domain()
    with hal_node(build_dir, domain, "--backend", "twin", "--rate", "50"):
        link = _link(domain)
        status = link.wait_status("any", 0, 10.0)
        tick = link.wait_tick(status.sim_time_ns, 5.0)
        assert tick is not None and tick.obj is None and not link.has_object
        assert "obj_pos" not in tick.observation()
        link.close()


def test_history_keeps_every_status_and_joint_states_with_their_arrival(lockstep_node):
    domain, _ = lockstep_node
    link = _link(domain, history=True)
    trace = link.wait_status("any", 0, 10.0).last_applied_trace_id
    link.take_history()
    for _ in range(6):
        trace += 1
        status, _ = link.step(_action(base=(0.2, 0, 0)), trace, 10.0)
    link.wait_status("after_tick", 10**18, 0.2)
    statuses, joint_states = link.take_history()
    ticks = [s.tick for s in statuses]
    assert ticks == sorted(ticks) and set(range(status.tick - 5, status.tick + 1)) <= set(ticks)
    assert [s.trace_id for s in statuses if s.tick > status.tick - 6] == list(range(trace - 5, trace + 1))
    assert all(s.physics_steps == s.tick and s.backend == "mujoco" for s in statuses)
    stamps = {r.stamp_ns for r in joint_states}
    assert {s.sim_time_ns for s in statuses} <= stamps
    by_stamp = {r.stamp_ns: r for r in joint_states}
    last = by_stamp[status.sim_time_ns]
    assert list(last.position) == list(link.wait_tick(status.sim_time_ns, 1.0).position)
    assert all(r.arrival_ns > 0 for r in joint_states)
    assert link.take_history() == ([], [])  # taken once
    link.close()


def test_arrived_after_is_the_next_copy_of_a_lockstep_nodes_initial_tick(build_dir):
    # Before its first trace a lockstep node re-sends tick 0 (every 100 ms): `after_tick` would wait
    # for a trace, `arrived_after` takes the next copy.
    domain = fresh_domain()
    with hal_node(build_dir, domain, *LOCKSTEP, cameras="none"):
        link = _link(domain)
        first = link.wait_status("any", 0, 10.0)
        assert first is not None and first.tick == 0
        assert link.wait_status("after_tick", 0, 0.3) is None
        later = link.wait_status("arrived_after", first.arrival_ns, 1.0)
        assert later is not None and later.tick == 0 and later.arrival_ns > first.arrival_ns
        assert link.wait_status("arrived_after", later.arrival_ns + 10**12, 0.05) is None
        link.close()
