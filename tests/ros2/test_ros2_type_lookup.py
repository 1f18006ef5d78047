"""A graph of several ROS 2 participants that look up each other's types, beside the node for
60 s: the node stays up and `joint_states` keep their rate throughout.

Fast DDS 3 (Kilted) asks a peer for the XTypes type object of every remote endpoint type it does
not know, and its TypeLookup reply writer sends the answer to every matched reply reader. Cyclone
0.10 with type discovery takes any reply for a type it has seen announced, and a type with an
int8/uint8 member (XTypes 1.3 TK_INT8/TK_UINT8, unknown to 0.10) leaves a NULL member type that it
dereferences: SIGSEGV within a second (9 of 9 runs with Debian's 0.10.2). The bundled Cyclone is
built with ENABLE_TYPE_DISCOVERY=OFF and has no TypeLookup endpoints at all. Jazzy's Fast DDS 2.14
sends no type lookups; the test runs on both distros."""

from __future__ import annotations

import subprocess
import sys
import time

import pytest
from conftest import DISTRO

pytestmark = pytest.mark.timeout(180)

RATE = 50
SECONDS = 60
WINDOW = 5.0  # the rate is judged in every window of this length, not only on average

# Each participant runs in its own process and loads only its own types, so each must look up the
# others' (and the node's) types; every one of them has int8/uint8 members.
PARTICIPANTS = {
    "camera": r"""
from sensor_msgs.msg import Image                       # uint8 is_bigendian, uint8[] data
node.create_subscription(Image, "/camera/image_raw", lambda m: None, 10)
pub = node.create_publisher(Image, "/camera/image_raw", 10)
make = lambda: Image(height=2, width=2, encoding="rgb8", step=6, data=bytes(12))
""",
    "bytes": r"""
from std_msgs.msg import UInt8MultiArray, String
node.create_subscription(String, "/chatter", lambda m: None, 10)
pub = node.create_publisher(UInt8MultiArray, "/bytes", 10)
make = lambda: UInt8MultiArray(data=[1, 2, 3])
""",
    "int8": r"""
from std_msgs.msg import Int8, UInt8MultiArray
node.create_subscription(UInt8MultiArray, "/bytes", lambda m: None, 10)
pub = node.create_publisher(Int8, "/small", 10)
make = lambda: Int8(data=-3)
""",
}

RUN = r"""
import sys, time, rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
ctx = Context(); rclpy.init(context=ctx, domain_id=int(sys.argv[1]))
node = rclpy.create_node(sys.argv[2], context=ctx)
exec(sys.argv[3])
ex = SingleThreadedExecutor(context=ctx); ex.add_node(node)
end = time.monotonic() + float(sys.argv[4])
while time.monotonic() < end:
    pub.publish(make()); ex.spin_once(timeout_sec=0.1)
"""


@pytest.mark.node_args("--backend", "twin", "--rate", str(RATE))
def test_a_graph_of_participants_looking_up_each_others_types_leaves_the_node_running(peer_and_node):
    from openral_msgs.msg import DropEvent
    from sensor_msgs.msg import JointState

    peer, proc = peer_and_node
    js = peer.subscribe("/joint_states", JointState, depth=1000)
    peer.subscribe("/openral/hal/drops", DropEvent)  # uint8 reason: a type no other participant loads
    peer.spin_until(lambda: js, what="joint_states")
    others = [subprocess.Popen([sys.executable, "-c", RUN, str(peer.domain), name, code, str(SECONDS + 10)],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
              for name, code in PARTICIPANTS.items()]
    rates = []
    try:
        peer.spin_for(3.0)  # discovery and the first type lookups
        end = time.monotonic() + SECONDS
        while time.monotonic() < end and proc.poll() is None:
            n0, t0 = len(js), time.monotonic()
            peer.spin_for(WINDOW)
            rates.append((len(js) - n0) / (time.monotonic() - t0))
        alive = [p.poll() is None for p in others]
    finally:
        for p in others:
            p.kill()
        logs = [p.communicate(timeout=30)[0] for p in others]
    if proc.poll() is not None:
        pytest.fail(f"{DISTRO}: the node exited {proc.returncode} in a graph of type-looking-up peers\n"
                    + proc.communicate(timeout=10)[0])
    assert all(alive), f"{DISTRO}: a peer participant died early: {logs}"
    assert len(rates) >= SECONDS / WINDOW - 1, rates
    assert min(rates) >= 0.9 * RATE, f"{DISTRO}: joint_states/s per {WINDOW:.0f} s window: {rates}"
