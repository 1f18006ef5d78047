"""Two ROS 2 participants that look up each other's types while the node is in their domain: the
node keeps running and publishing.

Fast DDS 3 (Kilted) asks a peer for the XTypes type object of every remote endpoint type it
does not know, and its TypeLookup reply writer sends the answer to every matched reply reader,
the node's Cyclone 0.10.2 included. Cyclone takes any reply for a type it has seen announced
(ddsi_tl_handle_reply: "No need to correlate ... with the request"); a type with an int8/uint8
member (XTypes 1.3 TK_INT8/TK_UINT8, which 0.10.2 does not know) leaves a NULL member type that
xt_validate_impl dereferences: SIGSEGV. Fixed upstream in Cyclone 11.0.0 (81782286c, "Add error
handling for deps in type wrapper initialization"); Debian 12 ships 0.10.2. Jazzy's Fast DDS
2.14 does not send type lookups. Measured: 9 of 9 Kilted runs crash, README "Known limits"."""

from __future__ import annotations

import subprocess
import sys
import time

import pytest

from conftest import DISTRO

pytestmark = pytest.mark.timeout(120)

RATE = 50

OTHER_NODE = r"""
import sys, time, rclpy
from rclpy.context import Context
from std_msgs.msg import String
ctx = Context(); rclpy.init(context=ctx, domain_id=int(sys.argv[1]))
node = rclpy.create_node("talker", context=ctx)
pub = node.create_publisher(String, "/chatter", 10)
for _ in range(150):
    pub.publish(String(data="hello")); time.sleep(0.1)
"""


def test_two_peers_looking_up_each_others_types_leave_the_node_running(peer_and_node):
    from openral_msgs.msg import DropEvent
    from sensor_msgs.msg import JointState

    peer, proc = peer_and_node
    js = peer.subscribe("/joint_states", JointState, depth=500)
    peer.subscribe("/openral/hal/drops", DropEvent)  # uint8 reason: the talker does not know this type
    peer.spin_until(lambda: js, what="joint_states")
    talker = subprocess.Popen([sys.executable, "-c", OTHER_NODE, str(peer.domain)],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        peer.spin_for(5.0)  # discovery and the talker's type lookups
        n0, t0 = len(js), time.monotonic()
        peer.spin_for(3.0)
        rate = (len(js) - n0) / (time.monotonic() - t0)
    finally:
        talker.kill()
        talker.communicate(timeout=30)
    if proc.poll() is not None:
        log = proc.communicate(timeout=10)[0]
        if DISTRO == "kilted" and proc.returncode == -11 and "ddsi_xt_type_init_impl with invalid type object" in log:
            pytest.xfail("Cyclone 0.10.2 crashes on Fast DDS 3 TypeLookup replies with int8/uint8 members")
        pytest.fail(f"{DISTRO}: the node exited {proc.returncode}\n{log}")
    assert DISTRO != "kilted", "Kilted no longer crashes the node: drop the xfail above and in README"
    assert rate > 0.8 * RATE, f"{DISTRO}: {rate:.1f} joint_states/s while the peers looked up types"
