"""rclpy reads the MuJoCo node's cameras as any ROS 2 camera: sensor_msgs/Image (rgb8) at the
configured rate, stamped like joint_states, not blank; CameraInfo with K from the MJCF fovy; the
camera writers filed under the node with ROS 2's own type hashes."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import pytest
from conftest import DISTRO, REPO, wheel_hash

CAMERAS = ("robot0_eye_in_hand", "robot0_agentview_left")
NODE = ("--backend", "mujoco", "--rate", "20", "--cameras", ",".join(CAMERAS))


def stamp(m) -> int:
    return m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec


def fovy(name: str) -> float:
    model = REPO / "sim_backend" / "models" / "panda_mobile.xml"
    return float(next(c for c in ET.parse(model).iter("camera") if c.get("name") == name).get("fovy"))


@pytest.mark.node_args(*NODE)
def test_rclpy_gets_the_frames_at_rate_stamped_like_joint_states(peer_and_node):
    import numpy as np
    from openral_msgs.msg import HalStatus
    from sensor_msgs.msg import CameraInfo, Image, JointState

    peer, _ = peer_and_node
    images = {n: peer.subscribe(f"/camera/{n}/image_raw", Image) for n in CAMERAS}
    infos = {n: peer.subscribe(f"/camera/{n}/camera_info", CameraInfo) for n in CAMERAS}
    js = peer.subscribe("/joint_states", JointState, depth=400)
    status = peer.subscribe("/openral/hal/status", HalStatus)
    peer.spin_until(lambda: all(images.values()) and status, timeout=20, what="first frames of both cameras")
    for got in images.values():
        got.clear()  # joint_states stay: a frame may arrive after its tick's joint_states
    first = status[-1][1].tick
    peer.spin_for(4.0)
    last = status[-1][1]
    peer.spin_for(0.5)  # the window's last frames are still on their way
    window = range(first * last.period_ns, last.tick * last.period_ns + 1, last.period_ns)
    ticks = len(window)
    js_stamps = {stamp(m) for _, m in js}
    assert ticks >= 60, f"{DISTRO}: only {ticks} ticks in 4 s"
    for name in CAMERAS:
        frames = {stamp(m): m for _, m in images[name]}
        got = sum(1 for s in frames if s in window)
        assert got >= 0.95 * ticks, f"{DISTRO} {name}: {got} frames for {ticks} ticks"
        # Every frame shows a published tick. The joint_states reader matched after the image
        # readers, so a frame of a tick before its first sample has nothing to compare with.
        assert {s for s in frames if s >= min(js_stamps)} <= js_stamps
        m = next(iter(frames.values()))
        assert (m.encoding, m.height, m.width, m.step) == ("rgb8", 128, 128, 384)
        img = np.frombuffer(bytes(m.data), dtype=np.uint8).reshape(128, 128, 3)
        assert img.std() > 10, f"{name}: a blank image"
        info = infos[name][-1][1]
        f = 0.5 * 128 / math.tan(math.radians(fovy(name)) / 2)
        assert list(info.k) == pytest.approx([f, 0, 64, 0, f, 64, 0, 0, 1])
        assert info.distortion_model == "plumb_bob" and list(info.d) == [0.0] * 5


@pytest.mark.node_args(*NODE)
def test_camera_writers_are_the_nodes_with_ros2s_type_hashes(peer_and_node):
    peer, _ = peer_and_node
    node = peer.node
    topics = {f"/camera/{n}/image_raw": "sensor_msgs/msg/Image" for n in CAMERAS}
    topics |= {f"/camera/{n}/camera_info": "sensor_msgs/msg/CameraInfo" for n in CAMERAS}

    def endpoints(topic):
        return [i for i in node.get_publishers_info_by_topic(topic) if i.node_name != "openral_test_peer"]

    def owners() -> set:
        return {(i.node_name, i.node_namespace) for t in topics for i in endpoints(t)}

    # An endpoint is seen before the node's ros_discovery_info names its owner: wait for both.
    peer.spin_until(lambda: all(endpoints(t) for t in topics) and owners() == {("panda_mobile_hal", "/")},
                    what=lambda: f"every camera writer under panda_mobile_hal (saw {owners()})")
    for topic, kind in topics.items():
        [info] = endpoints(topic)
        assert info.topic_type == kind
        assert str(info.topic_type_hash) == wheel_hash(kind), topic
