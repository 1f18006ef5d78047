"""A real ROS 2 stack (rclpy, rmw_fastrtps_cpp, this venv's distro) against the real node:
outputs reach rclpy, rclpy's commands are applied, and the node is in the ROS 2 graph with ROS
2's own type hashes (a same-named type of another definition: test_ros2_wrong_type.py)."""

from __future__ import annotations

import time

import pytest
from builtin_interfaces.msg import Time
from conftest import DISTRO, NAMES, wheel_hash
from geometry_msgs.msg import PoseStamped, Twist
from openral_msgs.msg import (
    ActionChunk,
    BodyTwistChunk,
    BodyTwistRow,
    CartesianDeltaChunk,
    CartesianDeltaRow,
    ChunkHeader,
    DropEvent,
    GripperPositionChunk,
    HalStatus,
    JointPositionChunk,
    JointRow7,
)
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

pytestmark = pytest.mark.timeout(120)

RATE = 50
WRONG_TYPE = 15


def header(trace: int, count: int = 1):
    ns = time.time_ns()
    return ChunkHeader(trace_id=trace, chunk_count=count, stamp=Time(sec=ns // 10**9, nanosec=ns % 10**9),
                       frame_id="base_link", ee_name="panda_hand")


def latest(got: list):
    return got[-1][1] if got else None


def position(js, name: str) -> float:
    return js.position[list(js.name).index(name)]


NAN = float("nan")


def received(s) -> int:
    return s.received


def nan_probe(kind):
    """A chunk of `kind` the node refuses NON_FINITE: counted, never applied, no trace kept."""
    h = header(0)
    return {JointPositionChunk: lambda: JointPositionChunk(header=h, rows7=[JointRow7(q=[NAN] * 7)]),
            CartesianDeltaChunk: lambda: CartesianDeltaChunk(header=h, rows=[CartesianDeltaRow(delta=[NAN] * 6)]),
            GripperPositionChunk: lambda: GripperPositionChunk(header=h, opening=[NAN]),
            BodyTwistChunk: lambda: BodyTwistChunk(header=h, rows=[BodyTwistRow(twist=[NAN] * 6)]),
            ActionChunk: lambda: ActionChunk(header=h, control_mode=3, n_dof=1, data=[NAN])}[kind]()


def test_joint_states_at_tick_rate_with_the_11_names(peer_and_node):
    peer, _ = peer_and_node
    got = peer.subscribe("/joint_states", JointState, depth=500)
    peer.spin_until(lambda: len(got) > 0, what="first joint_states")
    n0, t0 = len(got), time.monotonic()
    peer.spin_for(3.0)
    rate = (len(got) - n0) / (time.monotonic() - t0)
    assert rate > 0.8 * RATE, f"{DISTRO}: {rate:.1f} joint_states/s at {RATE} Hz"
    assert list(latest(got).name) == NAMES and len(latest(got).position) == 11


def test_clock_poses_status_and_drops_reach_rclpy(peer_and_node):
    peer, _ = peer_and_node
    clock = peer.subscribe("/clock", Clock)
    ee = peer.subscribe("/openral/hal/ee_pose", PoseStamped)
    status = peer.subscribe("/openral/hal/status", HalStatus)
    drops = peer.subscribe("/openral/hal/drops", DropEvent)
    peer.spin_until(lambda: clock and ee and status,  # object_pose: the MuJoCo test below
                    what=lambda: f"clock {len(clock)}, ee {len(ee)}, status {len(status)}")
    s = latest(status)
    assert s.backend == "twin" and s.period_ns == 10**9 // RATE and s.sim_time_ns == s.tick * s.period_ns
    assert latest(clock).clock.sec * 10**9 + latest(clock).clock.nanosec > 0

    legacy = peer.publisher("/openral/safe_action", ActionChunk)
    peer.heard(legacy, nan_probe(ActionChunk), status, received)
    legacy.publish(ActionChunk(header=header(5), control_mode=3, n_dof=2, data=[0.0, 0.0]))  # WRONG_WIDTH
    peer.spin_until(lambda: any(e.trace_id == 5 for _, e in drops), what="the DropEvent of trace 5")
    e = next(e for _, e in drops if e.trace_id == 5)
    assert (e.reason_name, e.trace_id, e.expected_width, e.received_width) == ("WRONG_WIDTH", 5, 1, 2)


def test_cmd_vel_from_rclpy_moves_the_base(peer_and_node):
    peer, _ = peer_and_node
    js = peer.subscribe("/joint_states", JointState, depth=500)
    status = peer.subscribe("/openral/hal/status", HalStatus, depth=500)
    pub = peer.publisher("/cmd_vel", Twist)
    peer.heard(pub, Twist(), status, lambda s: s.cmd_vel_applied)  # a zero twist: the base stays put
    peer.spin_until(lambda: js, what="joint_states")
    x0 = position(latest(js), "base_x")
    twist = Twist()
    twist.linear.x = 0.4
    for _ in range(10):  # 1 s of teleop at 10 Hz
        pub.publish(twist)
        peer.spin_for(0.1)
    peer.spin_for(0.7)  # cmd_vel_timeout 0.5 s: stopped again
    moved = position(latest(js), "base_x") - x0
    assert moved == pytest.approx(0.4 * 1.5, abs=0.15), f"{DISTRO}: base moved {moved:.3f} m"


def test_rclpy_typed_chunks_and_legacy_chunk_move_arm_gripper_and_base_exactly(peer_and_node):
    peer, _ = peer_and_node
    js = peer.subscribe("/joint_states", JointState, depth=500)
    status = peer.subscribe("/openral/hal/status", HalStatus, depth=500)
    pubs = {t: peer.publisher(f"/openral/safe_action/{t}", k) for t, k in [
        ("joint_position", JointPositionChunk), ("cartesian_delta", CartesianDeltaChunk),
        ("gripper_position", GripperPositionChunk), ("body_twist", BodyTwistChunk)]}
    pubs["legacy"] = peer.publisher("/openral/safe_action", ActionChunk)
    for pub in pubs.values():
        peer.heard(pub, nan_probe(pub.msg_type), status, received)
    base = latest(status)  # the probes' NON_FINITE drops are not part of what follows

    def applied(trace):
        peer.spin_until(lambda: latest(status) and latest(status).last_applied_trace_id == trace,
                        what=lambda: f"trace {trace} applied (last status: received "
                        f"{latest(status).received}, dropped {list(latest(status).dropped)})")
        peer.spin_for(0.1)
        first = next(m for _, m in status if m.last_applied_trace_id == trace)  # the tick that took it
        return first, latest(js)

    def settled(names, targets):
        """The twin moves joints at 0.9x their velocity limit: wait until it is there."""
        at = lambda: latest(js) and [position(latest(js), n) for n in names] == pytest.approx(targets, abs=1e-12)  # noqa: E731
        peer.spin_until(at, timeout=10.0, what=lambda: f"{names} at {targets}")
        return latest(js)

    arm = [0.1, -0.3, 0.2, -2.0, 0.1, 1.8, 0.5]
    pubs["joint_position"].publish(JointPositionChunk(header=header(1), rows7=[JointRow7(q=arm)]))
    applied(1)
    j = settled([f"panda_joint{i}" for i in range(1, 8)], arm)

    # One trace of three typed chunks, as the slot dispatcher sends it.
    h = header(2, 3)
    pubs["cartesian_delta"].publish(CartesianDeltaChunk(header=h, rows=[CartesianDeltaRow(delta=[0.3, 0, 0, 0, 0, -0.1])]))
    pubs["gripper_position"].publish(GripperPositionChunk(header=h, opening=[0.031]))
    x0 = position(j, "base_x")
    pubs["body_twist"].publish(BodyTwistChunk(header=h, rows=[BodyTwistRow(twist=[0.5, 0, 0, 0, 0, 0])] * 10))
    s, j = applied(2)
    assert s.traces_taken == 2 and s.partial_flushes == 0 and sum(s.dropped) == sum(base.dropped)
    assert list(s.last_cartesian_delta) == pytest.approx([0.3, 0, 0, 0, 0, -0.1])
    settled(["panda_gripper"], [0.031])
    peer.spin_for(0.3)
    # 10 rows of 0.5 m/s: at most 0.5 * 10 / RATE (the twin ramps the base speed), then it stops.
    moved = position(latest(js), "base_x") - x0
    assert 0.5 * 5 / RATE < moved <= 0.5 * 10 / RATE + 1e-9
    peer.spin_for(0.2)
    assert position(latest(js), "base_x") - x0 == pytest.approx(moved, abs=1e-12)

    pubs["legacy"].publish(ActionChunk(header=header(3), control_mode=3, n_dof=1, data=[0.012]))
    s, _ = applied(3)
    settled(["panda_gripper"], [0.012])
    assert s.applied == 5 and s.received - base.received == 5


@pytest.mark.node_args("--backend", "mujoco", "--rate", "50")
def test_rclpy_cartesian_delta_moves_the_simulated_arm(peer_and_node):
    peer, _ = peer_and_node
    ee = peer.subscribe("/openral/hal/ee_pose", PoseStamped, depth=500)
    obj = peer.subscribe(OBJECT_POSE, PoseStamped, depth=500)
    status = peer.subscribe("/openral/hal/status", HalStatus, depth=500)
    pub = peer.publisher("/openral/safe_action/cartesian_delta", CartesianDeltaChunk)
    peer.heard(pub, nan_probe(CartesianDeltaChunk), status, received)
    peer.spin_until(lambda: ee and obj, what="ee_pose and object_pose")
    [info] = node_endpoints(peer.node, OBJECT_POSE, "pub")
    assert str(info.topic_type_hash) == wheel_hash("geometry_msgs/msg/PoseStamped")
    peer.spin_for(0.5)
    z0 = latest(ee).pose.position.z
    pub.publish(CartesianDeltaChunk(header=header(1), rows=[CartesianDeltaRow(delta=[0, 0, 0.5, 0, 0, 0])] * 40))
    peer.spin_until(lambda: latest(status) and latest(status).last_applied_trace_id == 1, what="trace applied")
    peer.spin_for(1.0)
    assert latest(ee).pose.position.z - z0 > 0.05, f"{DISTRO}: the end effector did not rise"


ENDPOINTS = {  # ROS topic -> (pkg, type, the node's side)
    "/joint_states": ("sensor_msgs", "JointState", "pub"),
    "/clock": ("rosgraph_msgs", "Clock", "pub"),
    "/openral/hal/status": ("openral_msgs", "HalStatus", "pub"),
    "/openral/hal/drops": ("openral_msgs", "DropEvent", "pub"),
    "/openral/hal/ee_pose": ("geometry_msgs", "PoseStamped", "pub"),
    "/cmd_vel": ("geometry_msgs", "Twist", "sub"),
    "/openral/safe_action": ("openral_msgs", "ActionChunk", "sub"),
    "/openral/safe_action/joint_position": ("openral_msgs", "JointPositionChunk", "sub"),
    "/openral/safe_action/cartesian_delta": ("openral_msgs", "CartesianDeltaChunk", "sub"),
    "/openral/safe_action/gripper_position": ("openral_msgs", "GripperPositionChunk", "sub"),
    "/openral/safe_action/body_twist": ("openral_msgs", "BodyTwistChunk", "sub"),
}


OBJECT_POSE = "/openral/hal/object_pose"  # a node whose scene has an object (MuJoCo's) only


def node_endpoints(node, topic: str, side: str) -> list:
    get = node.get_publishers_info_by_topic if side == "pub" else node.get_subscriptions_info_by_topic
    return [i for i in get(topic) if i.node_name != "openral_test_peer"]


def test_the_node_is_in_the_ros2_graph_with_ros2s_own_type_hashes(peer_and_node):
    peer, _ = peer_and_node
    node = peer.node
    peer.spin_until(lambda: ("panda_mobile_hal", "/") in node.get_node_names_and_namespaces(),
                    what="panda_mobile_hal in the graph")
    peer.spin_until(lambda: all(node_endpoints(node, t, side) for t, (_, _, side) in ENDPOINTS.items()),
                    what="every endpoint of the node")
    for topic, (pkg, name, side) in ENDPOINTS.items():
        [info] = node_endpoints(node, topic, side)
        assert info.topic_type == f"{pkg}/msg/{name}"
        assert str(info.topic_type_hash) == wheel_hash(f"{pkg}/msg/{name}"), topic
    assert dict(node.get_topic_names_and_types())["/joint_states"] == ["sensor_msgs/msg/JointState"]
    # The twin has no object, so no object_pose writer: the status writer, seen above, comes after it.
    assert node_endpoints(node, OBJECT_POSE, "pub") == []


def test_the_nodes_endpoints_carry_its_node_name(peer_and_node):
    """Every endpoint is filed under the node. On Kilted this needs the bundled Cyclone's patch
    0001-sedp-announce-participant-guid: Fast DDS 3 takes an endpoint's participant only from
    PID_PARTICIPANT_GUID, and without it files every endpoint under _CREATED_BY_BARE_DDS_APP_."""
    peer, _ = peer_and_node
    node = peer.node

    def names() -> set:
        """(node name, namespace) of every endpoint of the node; ("not one endpoint", topic) too."""
        found = {t: node_endpoints(node, t, side) for t, (_, _, side) in ENDPOINTS.items()}
        return ({(i.node_name, i.node_namespace) for eps in found.values() for i in eps}
                | {("not one endpoint", t) for t, eps in found.items() if len(eps) != 1})

    peer.spin_until(lambda: names() == {("panda_mobile_hal", "/")},
                    what=lambda: f"every endpoint under node panda_mobile_hal (saw {names()})")


@pytest.mark.node_args("--backend", "twin", "--rate", "50", "--namespace", "/robot7")
def test_a_namespaced_nodes_joint_states_and_cmd_vel_name_it_in_its_namespace(peer_and_node):
    peer, _ = peer_and_node
    node = peer.node

    def owners() -> tuple:
        return ({(i.node_name, i.node_namespace) for i in node_endpoints(node, "/robot7/joint_states", "pub")},
                {(i.node_name, i.node_namespace) for i in node_endpoints(node, "/robot7/cmd_vel", "sub")})

    want = ({("panda_mobile_hal", "/robot7")}, {("panda_mobile_hal", "/robot7")})
    peer.spin_until(lambda: owners() == want, what=lambda: f"/robot7/joint_states and /robot7/cmd_vel under "
                    f"panda_mobile_hal in /robot7 (saw publishers, subscriptions {owners()})")
