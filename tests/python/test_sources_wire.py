"""Command sources over the wire: restart, takeover, conflict, faults, exact accounting.

Real processes on loopback: the node, policies as separate processes (policy_process.py) that can
be SIGKILLed, and an observing HalClient that only reads the node's outputs.
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import threading
import time
from contextlib import contextmanager
from pathlib import Path

import pytest
from conftest import child_env
from openral_client.process import connected_node, fresh_domain, hal_node
from openral_drop_reasons import DUPLICATE, INCONSISTENT, SEQUENCE_GAP, STALE, SUPERSEDED
from openral_drop_reasons import SOURCE_CONFLICT as CONFLICT

pytestmark = pytest.mark.timeout(180)

HERE = Path(__file__).resolve().parent


class Policy:
    """A policy_process.py child; its stdout lines are collected with their arrival times."""

    def __init__(self, domain: int, *args: str) -> None:
        self.proc = subprocess.Popen(
            [sys.executable, str(HERE / "policy_process.py"), str(domain), *args],
            env=child_env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.lines: list[tuple[float, str]] = []
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        for line in self.proc.stdout:
            self.lines.append((time.monotonic(), line.strip()))

    def wait_line(self, prefix: str, timeout: float = 40.0) -> tuple[float, str]:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            for at, line in list(self.lines):
                if line.startswith(prefix):
                    return at, line
            if self.proc.poll() is not None and not self._reader.is_alive():
                break
            time.sleep(0.01)
        raise TimeoutError(f"policy never printed {prefix!r}; output: {self.lines[-20:]}")

    def sent(self) -> int:
        """Chunks this writer sent, by its own count (the last `sent`/`hanging` line)."""
        counts = [int(line.split()[1]) for _, line in self.lines if line.startswith(("sent ", "hanging "))]
        return counts[-1] if counts else 0

    def wait_exit(self, timeout: float = 60.0) -> int:
        rc = self.proc.wait(timeout=timeout)
        self._reader.join(timeout=5)
        return rc

    def kill(self) -> None:
        self.proc.send_signal(signal.SIGKILL)
        self.wait_exit()


@contextmanager
def policies():
    started: list[Policy] = []
    try:
        yield lambda domain, *args: started.append(Policy(domain, *args)) or started[-1]
    finally:
        for p in started:
            if p.proc.poll() is None:
                p.kill()


def node_yaml(tmp_path: Path, robot_yaml: Path, command_timeout: float, **extra) -> Path:
    path = tmp_path / "node.yaml"
    lines = [f"robot_description: {robot_yaml}", "backend: twin", "rate_hz: 50", f"command_timeout: {command_timeout}"]
    lines += [f"{k}: {v}" for k, v in extra.items()]
    path.write_text("\n".join(lines) + "\n")
    return path


@contextmanager
def observed_node(build_dir, domain, config=None, *args, depth=1):
    """The node (with `config`, or just `args`) and a HalClient that sees its first status;
    the client's writers keep `depth` chunks (it only writes in the reorder test)."""
    with connected_node(build_dir, domain, *(["--config", str(config)] if config else []), *args, depth=depth) as node:
        yield node


def test_a_restarted_policy_counting_from_one_is_obeyed_at_once_after_a_clean_exit(build_dir, tmp_path, robot_yaml):
    from openral_client.client import conserved

    domain = fresh_domain()
    # A long command_timeout: only the "writers gone" rule can hand over quickly.
    with observed_node(build_dir, domain, node_yaml(tmp_path, robot_yaml, 30.0)) as (client, _), policies() as start:
        a = start(domain, "--first", "1", "--count", "40", "--rate", "50")
        assert a.wait_exit() == 0
        first = client.wait_status(lambda s: s.last_applied_trace_id == 40)
        b = start(domain, "--first", "1", "--count", "30", "--rate", "50")
        b_first, _ = b.wait_line("sent 2 1")
        taken = client.wait_status(lambda s: s.source_takeovers == 1 and s.last_applied_trace_id >= 1, timeout=20)
        assert time.monotonic() - b_first < 5.0  # not command_timeout (30 s)
        assert b.wait_exit() == 0
        last = client.wait_status(lambda s: s.last_applied_trace_id == 30 and s.source_takeovers == 1)
        assert taken.active_source != first.active_source != 0
        assert last.dropped[STALE] == 0 and last.dropped[CONFLICT] == 0
        assert last.received == a.sent() + b.sent() == 140 and conserved(last)


def test_a_policy_restarted_after_sigkill_is_obeyed_within_command_timeout(build_dir, tmp_path, robot_yaml):
    from openral_client.client import conserved

    domain = fresh_domain()
    timeout_s = 2.0
    with observed_node(build_dir, domain, node_yaml(tmp_path, robot_yaml, timeout_s)) as (client, _), policies() as start:
        a = start(domain, "--first", "1000", "--count", "100000", "--rate", "50")
        client.wait_status(lambda s: s.last_applied_trace_id >= 1010, timeout=40)
        a.kill()
        killed_at = time.monotonic()
        # Its participant's lease (10 s) outlives command_timeout: the silence rule must hand over.
        b = start(domain, "--first", "1", "--count", "400", "--rate", "50")
        b_first, _ = b.wait_line("sent 2 1")
        taken = client.wait_status(lambda s: s.source_takeovers == 1, timeout=30)
        taken_at = time.monotonic()
        expected = max(b_first, killed_at + timeout_s)
        assert taken_at - expected < 1.5, (taken_at - killed_at, b_first - killed_at)
        assert taken.last_applied_trace_id < 400  # B's own ids, from 1: not STALE against A's 1000+
        last = client.wait_status(lambda s: s.last_applied_trace_id == 400, timeout=30)
        assert b.wait_exit() == 0
        assert last.dropped[STALE] == 0
        final = client.wait_status(lambda s: s.received == a.sent() + b.sent(), timeout=10)
        assert conserved(final)


def test_a_policy_sigkilled_mid_trace_is_flushed_partial_and_the_watchdog_stops_the_base(build_dir, tmp_path, robot_yaml):
    from openral_client.client import conserved

    domain = fresh_domain()
    with observed_node(build_dir, domain, node_yaml(tmp_path, robot_yaml, 1.0)) as (client, _), policies() as start:
        a = start(domain, "--first", "1", "--count", "25", "--rate", "50", "--vx", "0.5", "--hang-mid-trace")
        a.wait_line("hanging")
        a.kill()
        moving = client.wait_status(lambda s: s.last_applied_trace_id == 26 and not s.watchdog_tripped)
        assert moving.partial_flushes >= 1  # trace 26 lost its body-twist chunk with the policy
        stopped = client.wait_status(lambda s: s.watchdog_tripped and s.tick > moving.tick, timeout=10)
        assert stopped.tick - moving.tick <= 50 + 5  # command_timeout 1 s at 50 Hz, plus a few ticks
        js0 = client.latest_joint_state()
        time.sleep(0.5)
        js1 = client.latest_joint_state()
        base = list(js0.name).index("base_x")
        assert js1.position[base] == js0.position[base]  # the base stays stopped
        final = client.latest_status()
        assert final.received == a.sent() == 51 and conserved(final)


def test_two_live_policies_never_interleave_and_the_conflict_is_counted(build_dir, tmp_path, robot_yaml):
    from openral_client.client import conserved

    domain = fresh_domain()
    with observed_node(build_dir, domain, node_yaml(tmp_path, robot_yaml, 1.0)) as (client, _), policies() as start:
        a = start(domain, "--first", "1", "--count", "250", "--rate", "50")
        first = client.wait_status(lambda s: s.last_applied_trace_id >= 5)
        b = start(domain, "--first", "1", "--count", "100", "--rate", "50")
        b.wait_line("sent 20 10")  # B has been refused for 10 traces by now
        assert a.proc.poll() is None
        mid = client.wait_status(lambda s: s.dropped[CONFLICT] >= 20)
        assert mid.active_source == first.active_source and mid.source_takeovers == 0
        assert a.wait_exit() == 0 and b.wait_exit() == 0
        last = client.wait_status(lambda s: s.received == a.sent() + b.sent(), timeout=20)
        statuses = client.received["status"].samples
        sources = [s.active_source for s in statuses if s.active_source]
        switches = [i for i in range(1, len(sources)) if sources[i] != sources[i - 1]]
        assert len(switches) <= 1  # A, then possibly B once A is gone; never back and forth
        # B sends the same trace ids with other stamps: merged into A's traces they would be
        # DUPLICATE or INCONSISTENT.
        assert last.dropped[DUPLICATE] == 0 and last.dropped[INCONSISTENT] == 0
        assert last.dropped[CONFLICT] >= 20
        assert conserved(last)


def test_the_node_sigkilled_and_restarted_under_a_running_policy_obeys_it_again(build_dir, tmp_path, robot_yaml):
    domain = fresh_domain()
    config = node_yaml(tmp_path, robot_yaml, 1.0)
    with policies() as start:
        with hal_node(build_dir, domain, "--config", str(config)) as first_node:
            a = start(domain, "--first", "1", "--count", "100000", "--rate", "50")
            a.wait_line("sent 20 10")
            first_node.send_signal(signal.SIGKILL)
            first_node.wait()
        with observed_node(build_dir, domain, config) as (client, _):
            s = client.wait_status(lambda s: s.traces_taken >= 10 and not s.watchdog_tripped, timeout=40)
            assert s.last_applied_trace_id > 10 and s.dropped[STALE] == 0
            assert a.proc.poll() is None


def test_reordered_and_duplicated_chunks_are_merged_or_counted_exactly(build_dir):
    from openral_client.client import conserved

    domain = fresh_domain()
    with observed_node(build_dir, domain, None, "--backend", "twin", "--rate", "50", depth=16) as (client, _):
        sent = 0
        for trace in range(1, 21):
            order = ["gripper", "cartesian"] if trace % 2 else ["cartesian", "gripper"]
            stamp = time.time_ns()
            client.send_trace(trace, cartesian=[[0.1, 0, 0, 0, 0, 0]], gripper=[0.04], order=order, stamp_ns=stamp)
            sent += 2
            if trace % 5 == 0:  # the same chunk again: a duplicate, or stale once its trace is taken
                client.send_trace(trace, gripper=[0.04], chunk_count=2, stamp_ns=stamp)
                sent += 1
            client.wait_status(lambda s, t=trace: s.last_applied_trace_id == t)
        last = client.wait_status(lambda s: s.received == sent)
        assert last.applied == 40 and last.partial_flushes == 0
        assert last.dropped[DUPLICATE] + last.dropped[STALE] == 4
        assert conserved(last)


def test_a_flood_loses_nothing_uncounted(build_dir, tmp_path, robot_yaml):
    """Writer sent == node received, exactly, at many times the nominal chunk rate (the 60 s
    figures are bench/flood_bench.py's)."""
    from openral_client.client import conserved

    domain = fresh_domain()
    with observed_node(build_dir, domain, node_yaml(tmp_path, robot_yaml, 1.0)) as (client, _), policies() as start:
        a = start(domain, "--first", "1", "--count", "6000", "--rate", "0", "--depth", "100000")
        assert a.wait_exit(timeout=120) == 0
        assert a.sent() == 12000
        last = client.wait_status(lambda s: s.received >= 12000 and s.pending == 0, timeout=20)
        time.sleep(0.5)
        last = client.latest_status()
        assert last.received == 12000 and conserved(last), (last.received, last.dropped)


def test_a_keep_last_writer_overwriting_its_own_chunks_is_counted_sequence_gap(build_dir, tmp_path, robot_yaml):
    """A KEEP_LAST 1 writer flooding flat out into a shallow reader overwrites its own unacknowledged
    chunks; no reader sees those, but the holes in each writer's header.seq do: writer sent ==
    node received, SEQUENCE_GAP > 0, conservation exact. The node's command listener keeps up
    with a flat-out writer on a fast host, so the node is stopped for 0.3 s mid-flood (a stalled
    reader host): its socket overflows and the writer has long overwritten what it resends."""
    from openral_client.client import conserved

    domain = fresh_domain()
    config = node_yaml(tmp_path, robot_yaml, 1.0, command_qos_depth=4)
    with observed_node(build_dir, domain, config) as (client, node):
        flood = subprocess.Popen(
            [str(build_dir / "bench" / "e2e_client"), "--domain", str(domain), "--rate", "50", "--flood", "3",
             "--flood-depth", "1"], env=child_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(1.5)  # matched and flooding
        node.send_signal(signal.SIGSTOP)
        time.sleep(0.3)
        node.send_signal(signal.SIGCONT)
        out, err = flood.communicate(timeout=90)
        assert flood.returncode == 0, err
        written = json.loads(out.strip().splitlines()[-1])["written"]
        client.wait_status(lambda s: s.received >= written and s.pending == 0, timeout=30)
        time.sleep(0.5)
        last = client.latest_status()
        assert last.received == written and conserved(last), (written, last.received, list(last.dropped))
        assert last.dropped[SEQUENCE_GAP] > 0, "no overwrite happened: the test proves nothing"
        assert last.applied > 0


def test_an_unsequenced_writer_is_obeyed_and_never_counted_a_gap(build_dir, tmp_path, robot_yaml):
    """header.seq 0 (a hand-written rclpy publisher): obeyed as before; no gap can be seen."""
    from openral_client.client import conserved

    domain = fresh_domain()
    with observed_node(build_dir, domain, node_yaml(tmp_path, robot_yaml, 1.0)) as (client, _), policies() as start:
        a = start(domain, "--first", "1", "--count", "30", "--rate", "50", "--unsequenced")
        assert a.wait_exit() == 0
        last = client.wait_status(lambda s: s.last_applied_trace_id == 30 and s.received == a.sent() == 60)
        # Under load two traces can meet in one tick: the older is SUPERSEDED, nothing else.
        assert sum(last.dropped) == last.dropped[SUPERSEDED] and last.dropped[SEQUENCE_GAP] == 0, str(list(last.dropped))
        assert last.applied >= 2 and conserved(last)


def test_a_chunk_written_twice_with_the_same_seq_is_refused_duplicate(build_dir):
    from openral_client.client import conserved
    from openral_msgs.msg.dds_ import GripperPositionChunk_

    domain = fresh_domain()
    with observed_node(build_dir, domain, None, "--backend", "twin", "--rate", "50", depth=16) as (client, _):
        client.send_trace(1, gripper=[0.04])
        client.wait_status(lambda s: s.last_applied_trace_id == 1)
        h = client.header(2, 1)
        again = client.numbered(client.gripper_position, GripperPositionChunk_(header=h, opening=[0.03]))
        client.gripper_position.write(again)
        client.gripper_position.write(again)  # the same seq: a duplicate, never decoded
        client.wait_status(lambda s: s.last_applied_trace_id == 2)
        client.send_trace(3, gripper=[0.02])
        last = client.wait_status(lambda s: s.last_applied_trace_id == 3 and s.received == 4)
        assert last.dropped[DUPLICATE] == 1 and last.dropped[SEQUENCE_GAP] == 0
        assert last.applied == 3 and conserved(last)
