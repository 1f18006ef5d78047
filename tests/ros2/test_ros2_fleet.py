"""Two namespaced nodes on one domain, seen from ROS 2: the graph lists each under its namespace,
and a /robot1/cmd_vel from rclpy moves robot1 only."""

from __future__ import annotations

from contextlib import ExitStack

from conftest import DISTRO, Peer, _domains, hal_node


def base_x(js) -> float:
    return js.position[list(js.name).index("base_x")]


def test_namespaced_nodes_are_independent_from_ros2():
    from geometry_msgs.msg import Twist
    from openral_msgs.msg import HalStatus
    from sensor_msgs.msg import JointState

    domain = next(_domains)
    with ExitStack() as stack:
        for ns in ("/robot1", "/robot2"):
            stack.enter_context(hal_node(domain, "--backend", "twin", "--rate", "50", "--namespace", ns))
        peer = Peer(domain)
        try:
            js1 = peer.subscribe("/robot1/joint_states", JointState, depth=500)
            js2 = peer.subscribe("/robot2/joint_states", JointState, depth=500)
            root = peer.subscribe("/joint_states", JointState, depth=10)
            peer.spin_until(lambda: js1 and js2, what="joint_states of both robots")
            peer.spin_until(lambda: {("panda_mobile_hal", "/robot1"), ("panda_mobile_hal", "/robot2")}
                            <= set(peer.node.get_node_names_and_namespaces()),
                            what=lambda: f"both nodes in the graph (saw {set(peer.node.get_node_names_and_namespaces())})")
            status1 = peer.subscribe("/robot1/openral/hal/status", HalStatus, depth=100)
            pub = peer.publisher("/robot1/cmd_vel", Twist)
            peer.heard(pub, Twist(), status1, lambda s: s.cmd_vel_applied)  # a zero twist: robot1 stays put
            twist = Twist()
            twist.linear.x = 0.4
            for _ in range(10):
                pub.publish(twist)
                peer.spin_for(0.1)
            peer.spin_for(0.3)
            assert base_x(js1[-1][1]) > 0.2, f"{DISTRO}: robot1 did not move"
            assert all(abs(base_x(m)) < 1e-12 for _, m in js2), f"{DISTRO}: robot2 moved"
            assert not root, f"{DISTRO}: un-namespaced joint_states published"
        finally:
            peer.close()
