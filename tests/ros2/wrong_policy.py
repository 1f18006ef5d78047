"""A policy built against a same-named openral_msgs of another definition (tests/ros2/wrong_msgs:
CartesianDeltaChunk rows of int64), which also watches the node's status, drops and end effector.
It is the only ROS 2 participant in its domain: see test_ros2_wrong_type.py for why.

Usage: python wrong_policy.py DOMAIN   (in the wrong_install environment); prints one JSON line."""

from __future__ import annotations

import json
import sys
import time

import rclpy
from builtin_interfaces.msg import Time
from geometry_msgs.msg import PoseStamped
from openral_msgs.msg import CartesianDeltaChunk, CartesianDeltaRow, ChunkHeader, DropEvent, HalStatus
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor

WRONG_TYPE = 15
# The bit pattern of 1.0 as int64: the payload that moved the arm before the node checked hashes.
ONE_AS_INT64 = 4607182418800017408

ctx = Context()
rclpy.init(context=ctx, domain_id=int(sys.argv[1]))
node = rclpy.create_node("wrong_policy", context=ctx)
status, drops, ee = [], [], []
node.create_subscription(HalStatus, "/openral/hal/status", status.append, 500)
node.create_subscription(DropEvent, "/openral/hal/drops", drops.append, 500)
node.create_subscription(PoseStamped, "/openral/hal/ee_pose", ee.append, 500)
executor = SingleThreadedExecutor(context=ctx)
executor.add_node(node)


def spin_until(predicate, timeout: float, what: str) -> None:
    end = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > end:
            print(json.dumps({"error": f"{what} not reached within {timeout} s",
                              "status": len(status), "received": status[-1].received if status else None}))
            sys.exit(1)
        executor.spin_once(timeout_sec=0.02)


def spin_for(seconds: float) -> None:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        executor.spin_once(timeout_sec=0.02)


def position(pose: PoseStamped) -> list[float]:
    return [pose.pose.position.x, pose.pose.position.y, pose.pose.position.z]


spin_until(lambda: status and ee, 20, "status and ee_pose")
spin_for(0.5)
p0 = position(ee[-1])
pub = node.create_publisher(CartesianDeltaChunk, "/openral/safe_action/cartesian_delta", 16)
spin_until(lambda: pub.get_subscription_count() > 0, 20, "the node's cartesian_delta reader")
# Until 5 are refused: this side cannot see when the node has discovered the publisher.
trace, end = 0, time.monotonic() + 30
while status[-1].dropped[WRONG_TYPE] < 5 and time.monotonic() < end:
    trace += 1
    pub.publish(CartesianDeltaChunk(header=ChunkHeader(trace_id=trace, chunk_count=1, stamp=Time(sec=1)),
                                    rows=[CartesianDeltaRow(delta=[ONE_AS_INT64, 0, 0, 0, 0, 0])]))
    spin_for(0.1)
spin_for(1.0)
s = status[-1]
print(json.dumps({"sent": trace, "received": s.received, "applied": s.applied, "dropped": [int(n) for n in s.dropped],
                  "last_applied_trace_id": s.last_applied_trace_id, "drops": [e.reason_name for e in drops],
                  "moved": [b - a for a, b in zip(p0, position(ee[-1]))]}))
node.destroy_node()
ctx.try_shutdown()
