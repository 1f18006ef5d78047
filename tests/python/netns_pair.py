"""Two Linux network namespaces joined by a veth pair: a two-host network on one machine.

The test creates everything it uses (namespaces, veth, a private /30 of addresses) and removes
it afterwards. Each side runs on config/cyclonedds-unicast.xml with its own interface and the
other side's address, so no packet is multicast and nothing touches a real interface.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
UNICAST_CONFIG = REPO / "config" / "cyclonedds-unicast.xml"


@dataclass
class Host:
    netns: str
    interface: str
    address: str
    peer: str

    def env(self, base: dict) -> dict:
        """Environment for a DDS process on this host: unicast config towards the peer."""
        env = dict(base)
        env.update(CYCLONEDDS_URI=UNICAST_CONFIG.as_uri(), OPENRAL_DDS_INTERFACE=self.interface,
                   OPENRAL_DDS_PEER=self.peer)
        return env

    def cmd(self, *argv: str) -> list[str]:
        return ["ip", "netns", "exec", self.netns, *argv]


def _ip(*args: str) -> None:
    subprocess.run(["ip", *args], check=True, capture_output=True, text=True, timeout=10)


def why_unavailable() -> str | None:
    """None if this process can make network namespaces, else the reason (for pytest.skip)."""
    if shutil.which("ip") is None:
        return "iproute2 ('ip') is not installed"
    if os.geteuid() != 0:
        return "creating network namespaces needs root (CAP_NET_ADMIN)"
    probe = f"orl_probe_{os.getpid()}"
    r = subprocess.run(["ip", "netns", "add", probe], capture_output=True, text=True)
    if r.returncode != 0:
        return f"'ip netns add' failed here: {r.stderr.strip()}"
    subprocess.run(["ip", "netns", "del", probe], capture_output=True)
    return None


@contextmanager
def two_hosts(tag: str):
    """Yield (robot, policy) Hosts; everything is deleted on exit, also after a failure."""
    n = os.getpid() % 60
    subnet = f"10.231.{n}"
    robot = Host(f"orl_robot_{tag}", f"orlr{n}", f"{subnet}.1", f"{subnet}.2")
    policy = Host(f"orl_policy_{tag}", f"orlp{n}", f"{subnet}.2", f"{subnet}.1")
    try:
        for h in (robot, policy):
            _ip("netns", "add", h.netns)
        _ip("link", "add", robot.interface, "netns", robot.netns, "type", "veth",
            "peer", "name", policy.interface, "netns", policy.netns)
        for h in (robot, policy):
            _ip("-n", h.netns, "addr", "add", f"{h.address}/30", "dev", h.interface)
            _ip("-n", h.netns, "link", "set", h.interface, "up")
            _ip("-n", h.netns, "link", "set", "lo", "up")
        yield robot, policy
    finally:
        for h in (robot, policy):
            subprocess.run(["ip", "netns", "del", h.netns], capture_output=True)
