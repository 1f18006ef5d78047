"""Over the wire with real ROS 2 peers: rclpy from the PyPI wheels on rmw_fastrtps_cpp, the
loopback-only Fast DDS profile, and the real HAL node. Run by scripts/test_ros2.sh once per
distro venv (it sources scripts/ros2_env.sh)."""

from __future__ import annotations

import itertools
import os
import time
from pathlib import Path

import pytest
from openral_client import process as node_process  # stdlib only: the ROS 2 venvs can import it

REPO = Path(__file__).resolve().parents[2]

BUILD = Path(os.environ.get("OPENRAL_BUILD_DIR", REPO / "build"))
DISTRO = os.environ.get("OPENRAL_ROS_DISTRO", "")
PROFILE = REPO / "config" / "fastdds-loopback.xml"

for var in ("FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE"):
    if os.environ.get(var) != str(PROFILE):
        raise RuntimeError(f"{var} must be {PROFILE} (source scripts/ros2_env.sh <distro>): "
                           "a default Fast DDS participant multicasts on every interface")
if not os.environ.get("CYCLONEDDS_URI", "").endswith("cyclonedds-loopback.xml"):
    raise RuntimeError("CYCLONEDDS_URI must name config/cyclonedds-loopback.xml")

# A fresh domain per test, counting up from OPENRAL_TEST_DOMAIN like tests/python (which has
# finished when these run), the two distros 20 apart.
_base = int(os.environ.get("OPENRAL_TEST_DOMAIN", "10")) + (0 if DISTRO == "jazzy" else 20)
_domains = itertools.count(_base)

NAMES = ["base_x", "base_y", "base_yaw", *[f"panda_joint{i}" for i in range(1, 8)], "panda_gripper"]


def hal_node(domain: int, *args: str):
    """The real node (openral_client.process), in this environment (loopback configs)."""
    return node_process.hal_node(BUILD, domain, *args, env=dict(os.environ))


def wheel_hash(type_name: str) -> str:
    """The RIHS01 hash of `type_name` ("pkg/msg/Name") in the type description that the ROS 2
    wheels or the colcon build installed (share/<pkg>/msg/<Name>.json on AMENT_PREFIX_PATH)."""
    import json

    pkg, _, name = type_name.split("/")
    for prefix in os.environ["AMENT_PREFIX_PATH"].split(os.pathsep):
        f = Path(prefix) / "share" / pkg / "msg" / f"{name}.json"
        if f.exists():
            hashes = json.loads(f.read_text())["type_hashes"]
            return next(h["hash_string"] for h in hashes if h["type_name"] == type_name)
    raise FileNotFoundError(f"{pkg}/msg/{name}.json under AMENT_PREFIX_PATH")


class Peer:
    """One rclpy node on its own context, domain and executor, with subscriptions that keep every sample."""

    def __init__(self, domain: int) -> None:
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor

        self.domain = domain
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain)
        self.node = rclpy.create_node("openral_test_peer", context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.got: dict[str, list] = {}

    def subscribe(self, topic: str, kind, depth: int = 100) -> list:
        got = self.got.setdefault(topic, [])
        self.node.create_subscription(kind, topic, lambda m: got.append((time.monotonic(), m)), depth)
        return got

    def publisher(self, topic: str, kind, depth: int = 16):
        return self.node.create_publisher(kind, topic, depth)

    def spin_until(self, predicate, timeout: float = 15.0, what: str = "condition") -> None:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            self._spin()
            if predicate():
                return
        raise TimeoutError(f"{DISTRO}: {what() if callable(what) else what} not reached within {timeout} s")

    def _spin(self) -> None:
        self.executor.spin_once(timeout_sec=0.02)

    def spin_for(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self._spin()

    def heard(self, pub, probe, status: list, count, timeout: float = 15.0) -> None:
        """Publishes the harmless `probe` every 0.1 s until `count(latest status)` grows, then lets
        the last probes land. The publisher sees the node's reader first; a VOLATILE sample sent
        before the node has discovered the publisher in turn is lost, and rclpy cannot see that
        side, so only a counted probe proves the node hears `pub` (a fixed settle time did not,
        on a loaded CI host)."""
        self.spin_until(lambda: status and pub.get_subscription_count() > 0, timeout,
                        what=lambda: f"{pub.topic_name} matched by the node and its status")
        before = count(status[-1][1])
        end = time.monotonic() + timeout
        while count(status[-1][1]) == before:
            if time.monotonic() > end:
                s = status[-1][1]
                raise TimeoutError(
                    f"{DISTRO}: the node counted none of the probes on {pub.topic_name} in {timeout} s (received "
                    f"{s.received}, dropped {list(s.dropped)}, cmd_vel received {s.cmd_vel_received}, "
                    f"dropped {list(s.cmd_vel_dropped)})")
            pub.publish(probe)
            self.spin_for(0.1)
        self.spin_for(0.3)

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        self.context.try_shutdown()


@pytest.fixture
def peer_and_node(request):
    """(peer, node process) on a fresh domain; node args from @pytest.mark.node_args(...)."""
    marker = request.node.get_closest_marker("node_args")
    args = marker.args if marker else ("--backend", "twin", "--rate", "50")
    domain = next(_domains)
    with hal_node(domain, *args) as proc:
        peer = Peer(domain)
        try:
            yield peer, proc
        finally:
            peer.close()


def pytest_configure(config):
    config.addinivalue_line("markers", "node_args(*args): command line of the HAL node under test")


@pytest.fixture(scope="session")
def build_hashes_all() -> dict[str, str]:
    """Every hash the HAL build computed (idl/cmake/rihs01.py), by ROS type name."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("openral_type_hashes", BUILD / "python" / "openral_type_hashes.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return {"/".join(dds[:-1].split("::")[i] for i in (0, 1, 3)): h for dds, h in mod.TYPE_HASHES.items()}
