"""Start, connect to and stop the real panda_mobile_hal process: the one way the demo, the
benchmarks and the over-the-wire tests do it.

Standard library only at import time (the ROS 2 test venvs, which have no cyclonedds, import
it); `connected_node` imports the DDS client when called.
"""

from __future__ import annotations

import collections
import importlib.resources
import itertools
import os
import shutil
import signal
import subprocess
from collections.abc import Sequence
from contextlib import contextmanager
from pathlib import Path

NODE = "panda_mobile_hal"


def repo_root() -> Path | None:
    """The source checkout: OPENRAL_REPO, else the tree this package lives in (client/src/...);
    None for an installed package (a wheel: docs/python_package.md)."""
    if os.environ.get("OPENRAL_REPO"):
        return Path(os.environ["OPENRAL_REPO"]).resolve()
    here = Path(__file__).resolve().parents
    root = here[3] if len(here) > 3 else here[-1]
    return root if (root / "client" / "pyproject.toml").is_file() and (root / "config").is_dir() else None


def data_root() -> Path:
    """The client's data, in the checkout's layout (config/panda_mobile/robot.yaml and tasks/,
    sim_backend/models/, idl/openral_msgs/msg/, config/cyclonedds-loopback.xml): the checkout,
    else the copy a wheel installs as openral_client/data (bindings/wheel.cmake)."""
    repo = repo_root()
    return repo if repo is not None else Path(str(importlib.resources.files(__package__) / "data"))


REPO = repo_root()
DATA = data_root()
LOOPBACK_CONFIG = DATA / "config" / "cyclonedds-loopback.xml"

_next = itertools.count()
_HELD_DOMAINS = 16  # more nodes than one test (or one benchmark) runs at once
_held_domains: collections.deque = collections.deque()


def loopback_env(**extra: str) -> dict[str, str]:
    """This process's environment with the loopback-only Cyclone config (never Cyclone's
    default, which multicasts on the external interface), plus `extra`."""
    env = dict(os.environ)
    env["CYCLONEDDS_URI"] = LOOPBACK_CONFIG.as_uri()
    env.update(extra)
    return env


def use_loopback_dds() -> None:
    """Set CYCLONEDDS_URI to the loopback-only config for this process, unless it is set (the
    DDS client refuses to start without it). Call before importing openral_client.client."""
    os.environ.setdefault("CYCLONEDDS_URI", LOOPBACK_CONFIG.as_uri())


def default_build_dir() -> Path | None:
    """OPENRAL_BUILD_DIR, else the checkout's build/; None for an installed package."""
    if os.environ.get("OPENRAL_BUILD_DIR"):
        return Path(os.environ["OPENRAL_BUILD_DIR"])
    return REPO / "build" if REPO is not None else None


def fresh_domain() -> int:
    """A domain id nobody else on this host uses: the next free one counting up from
    OPENRAL_TEST_DOMAIN (else from the process id), reserved (openral_client.domains), so that
    another process's fresh_domain, an `openral-eval` or a Ray actor skips it while this process
    may still use it: no test sees another run's traffic. This process holds its last
    `_HELD_DOMAINS` ids; each call frees the oldest (its node long stopped)."""
    from openral_client import domains

    base = int(os.environ.get("OPENRAL_TEST_DOMAIN") or 1 + os.getpid() % 200)
    got = domains.reserve(start=1 + (base + next(_next)) % 230)
    _held_domains.append(got)
    while len(_held_domains) > _HELD_DOMAINS:
        _held_domains.popleft().release()
    return got.id


def node_executable(build_dir: Path | str | None = None) -> Path:
    """The node: OPENRAL_NODE_EXE (a ThreadSanitizer build's, openral-eval --node), else
    build_dir's. No build_dir: OPENRAL_BUILD_DIR's, else the checkout's build/ if it has one, else
    panda_mobile_hal on PATH (the Debian package's /usr/bin/panda_mobile_hal)."""
    if os.environ.get("OPENRAL_NODE_EXE"):
        exe = Path(os.environ["OPENRAL_NODE_EXE"])
    elif build_dir is not None or os.environ.get("OPENRAL_BUILD_DIR"):
        exe = Path(build_dir if build_dir is not None else os.environ["OPENRAL_BUILD_DIR"]) / "hal_node" / NODE
    else:
        built = REPO / "build" / "hal_node" / NODE if REPO is not None else None
        if built is not None and built.exists():
            return built
        found = shutil.which(NODE)
        if found is None:
            where = f"{built} is not built and " if built is not None else ""
            raise FileNotFoundError(f"{where}no {NODE} is on PATH (install the node's package, or give its path)")
        return Path(found)
    if not exe.exists():
        raise FileNotFoundError(f"{exe} is not built")
    return exe


def start_node(build_dir: Path | str | None, domain: int | None, *args: str, env: dict | None = None,
               stdout=subprocess.PIPE, exe: Path | str | None = None,
               prefix: Sequence[str] = (), cameras: str | None = "none") -> subprocess.Popen:
    """`panda_mobile_hal --domain <domain> <args>` (`exe`, else node_executable(build_dir)),
    under `prefix` (e.g. ("taskset", "-c", "0")), with `env` (default: loopback_env()).
    domain None: `args` give --domain themselves. stdout (and stderr) go to `stdout`: a pipe
    (text) by default, or a file. `cameras` becomes `--cameras` unless `args` has one: "none" by
    default, since rendering costs CPU and lockstep time that only a camera client wants; None
    keeps node.yaml's selection. The node stops by itself when this process exits (`--exit-with`
    its pid, unless `args` give one): a client that dies (SIGKILL, an abort) leaves no node
    behind on a domain that the next run may reserve."""
    exe = Path(exe) if exe is not None else node_executable(build_dir)
    if cameras is not None and "--cameras" not in args:
        args = (*args, "--cameras", cameras)
    if "--exit-with" not in args:
        args = (*args, "--exit-with", str(os.getpid()))
    return subprocess.Popen(
        [*prefix, str(exe), *([] if domain is None else ["--domain", str(domain)]), *args],
        env=loopback_env() if env is None else env, stdout=stdout, stderr=subprocess.STDOUT, text=True,
    )


def stop_node(proc: subprocess.Popen, timeout: float = 5.0) -> None:
    """SIGTERM (the node publishes its final status and exits), SIGKILL after `timeout`."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


@contextmanager
def hal_node(build_dir: Path | str | None, domain: int, *args: str, env: dict | None = None, **kwargs):
    """The node for the block (start_node's arguments); stopped on exit. Yields the Popen."""
    proc = start_node(build_dir, domain, *args, env=env, **kwargs)
    try:
        yield proc
    finally:
        stop_node(proc)


@contextmanager
def connected_node(build_dir: Path | str | None, domain: int, *args: str, first_tick: int = 1,
                   env: dict | None = None, **client_kwargs):
    """hal_node, plus a HalClient (`client_kwargs`) that has matched the node's endpoints and seen
    a status of tick >= `first_tick` (0: the initial state a lockstep node re-sends until a trace).
    Yields (client, proc)."""
    from openral_client.client import HalClient

    with hal_node(build_dir, domain, *args, env=env) as proc:
        client = HalClient(domain, **client_kwargs)
        try:
            try:
                client.wait_matched()
                client.wait_status(lambda s: s.tick >= first_tick)
            except TimeoutError as e:
                raise TimeoutError(f"{e}; {_node_report(proc)}") from e
            yield client, proc
        finally:
            client.close()


def _node_report(proc: subprocess.Popen) -> str:
    """What a node that did not come up said: its exit status and the tail of its output (a node
    still running is stopped first, so that its piped output can be read to the end)."""
    if proc.poll() is None:
        stop_node(proc, timeout=2.0)
        state = f"still running after the timeout (stopped: exit {proc.returncode})"
    else:
        state = f"exited with {proc.returncode}"
    out = proc.stdout.read() if proc.stdout is not None else ""
    return f"the node {state}; its output ends: {out[-3000:]!r}"
