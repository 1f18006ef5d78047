"""A real two-node Ray cluster on this host's loopback, for the --ray tests
(ray.cluster_utils.Cluster: a head and a second raylet, each with its own resources, their
processes children of this one).

On loopback only: with RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0 Ray takes 127.0.0.1 as each node's
address and its servers listen there; otherwise it replaces 127.0.0.1 by the host's outward
address and listens on every interface (and `ray start` for a second node refuses that setting,
hence Cluster rather than two `ray start`s). RAY_TMPDIR: the session, and the address file Ray
writes, in a directory of this run, not the host's shared /tmp/ray. Token authentication with a
token made for the run; no dashboard, no usage stats. RAY_worker_niceness=0: Ray starts its
workers at nice 15, and the nodes the env actors start inherit it, which on a busy host starves
them against a plain run's.
"""

from __future__ import annotations

import os
import secrets
import shutil
import signal
from pathlib import Path


def ray_env(token: str, tmpdir: Path) -> dict[str, str]:
    return {"RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0", "RAY_AUTH_MODE": "token", "RAY_AUTH_TOKEN": token,
            "RAY_USAGE_STATS_ENABLED": "0", "RAY_TMPDIR": str(tmpdir), "RAY_worker_niceness": "0"}


class LocalCluster:
    """Start with `env` set in os.environ (the raylets and their workers inherit it); stop()
    restores os.environ."""

    def __init__(self, env: dict[str, str], nodes: int = 2, cpus: int = 2) -> None:
        self.token = secrets.token_hex(16)
        self.tmp = Path(f"/tmp/ray-{self.token[:8]}")  # short: Ray's socket paths must fit 107 bytes
        self.tmp.mkdir()
        self.env = {**env, **ray_env(self.token, self.tmp)}
        self._saved = {k: os.environ.get(k) for k in self.env}
        os.environ.update(self.env)
        self.cluster = None
        try:
            from ray.cluster_utils import Cluster

            node = {"num_cpus": cpus, "object_store_memory": 10**8}
            self.cluster = Cluster(initialize_head=True, head_node_args={**node, "resources": {"node0": 1},
                                                                         "include_dashboard": False})
            for k in range(1, nodes):
                self.cluster.add_node(**node, resources={f"node{k}": 1})
            self.cluster.wait_for_nodes()
            self.address = self.cluster.address
        except BaseException:
            self.stop()
            raise

    def stop(self) -> None:
        """The cluster's processes, then any left (a killed actor's node carries the run's token
        in its environment); os.environ as it was."""
        try:
            if self.cluster is not None:
                self.cluster.shutdown()
            for pid in self.processes():
                os.kill(pid, signal.SIGKILL)
        finally:
            for k, v in self._saved.items():
                if v is None:
                    os.environ.pop(k, None)
                else:
                    os.environ[k] = v
            shutil.rmtree(self.tmp, ignore_errors=True)

    def processes(self, name: bytes = b"") -> list[int]:
        """Live processes other than this one with this cluster's token in their environment
        (its Ray processes, their workers, whatever those started), whose command ends with
        `name` if given."""
        mark = f"RAY_AUTH_TOKEN={self.token}".encode()
        out = []
        for d in Path("/proc").iterdir():
            if not d.name.isdigit() or int(d.name) == os.getpid():
                continue
            try:
                if mark in (d / "environ").read_bytes().split(b"\0") and \
                        (d / "cmdline").read_bytes().split(b"\0")[0].endswith(name):
                    out.append(int(d.name))
            except OSError:
                continue
        return out
