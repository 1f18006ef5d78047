"""Start and stop the real panda_mobile_hal process for over-the-wire tests."""

from __future__ import annotations

import itertools
import os
import signal
import subprocess
import sys
from contextlib import contextmanager
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "demo"))

_next = itertools.count()


def fresh_domain() -> int:
    """A domain id nobody else in this run uses: no test sees another test's traffic."""
    base = int(os.environ["OPENRAL_TEST_DOMAIN"])
    return 1 + (base + next(_next)) % 230


def node_executable(build_dir: Path) -> Path:
    """The node under test: OPENRAL_NODE_EXE (e.g. a ThreadSanitizer build's) or build_dir's."""
    exe = Path(os.environ.get("OPENRAL_NODE_EXE") or build_dir / "hal_node" / "panda_mobile_hal")
    if not exe.exists():
        raise FileNotFoundError(f"{exe} is not built")
    return exe


@contextmanager
def connected_node(build_dir: Path, domain: int, *args: str, first_tick: int = 1, env: dict | None = None, **client_kwargs):
    """hal_node, plus a HalClient (`client_kwargs`) that has matched the node's endpoints and seen
    a status of tick >= `first_tick` (0: the initial state a lockstep node re-sends until a trace).
    Yields (client, proc)."""
    from hal_client import HalClient

    with hal_node(build_dir, domain, *args, env=env) as proc:
        client = HalClient(domain, **client_kwargs)
        try:
            client.wait_matched()
            client.wait_status(lambda s: s.tick >= first_tick)
            yield client, proc
        finally:
            client.close()


@contextmanager
def hal_node(build_dir: Path, domain: int, *args: str, env: dict | None = None):
    if env is None:
        from conftest import child_env

        env = child_env()
    proc = subprocess.Popen(
        [str(node_executable(build_dir)), "--domain", str(domain), *args],
        env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )
    try:
        yield proc
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGTERM)
            try:
                proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
