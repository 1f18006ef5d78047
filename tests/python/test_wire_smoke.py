"""Over the wire, on loopback: a Python `cyclonedds` writer publishes one CartesianDeltaChunk_
on rt/openral/safe_action/cartesian_delta and a C++ reader (tests/cpp/tools/wire_probe, the C
API with the idlc-generated C type) prints what arrived; the payload must be equal.
Both participants use config/cyclonedds-loopback.xml and this run's own domain id."""

from __future__ import annotations

import json
import os
import selectors
import subprocess
import threading
import time

import pytest
from builtin_interfaces.msg.dds_ import Time_
from conftest import LOOPBACK_CONFIG, child_env
from openral_msgs.msg.dds_ import CartesianDeltaChunk_, CartesianDeltaRow_, ChunkHeader_

TOPIC = "rt/openral/safe_action/cartesian_delta"


def wait_for_line(proc: subprocess.Popen, stream, needle: str, timeout_s: float) -> None:
    sel = selectors.DefaultSelector()
    sel.register(stream, selectors.EVENT_READ)
    deadline = time.monotonic() + timeout_s
    seen = []
    while time.monotonic() < deadline:
        if not sel.select(timeout=max(0.0, deadline - time.monotonic())):
            break
        line = stream.readline()
        if not line:
            break
        seen.append(line)
        if needle in line:
            return
    proc.kill()
    pytest.fail(f"probe never printed {needle!r}; stderr so far: {''.join(seen)!r}")


@pytest.fixture
def probe(build_dir, dds_domain):
    exe = build_dir / "tests" / "cpp" / "tools" / "wire_probe"
    assert exe.exists(), f"{exe} not built (cmake --build {build_dir} --target openral_wire_probe)"
    proc = subprocess.Popen([str(exe), "--domain", str(dds_domain), "--timeout-s", "15"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=child_env())
    try:
        yield proc
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.wait(timeout=5)


def test_the_probe_refuses_to_run_without_the_loopback_config(build_dir, dds_domain):
    env = child_env()
    del env["CYCLONEDDS_URI"]
    exe = build_dir / "tests" / "cpp" / "tools" / "wire_probe"
    r = subprocess.run([str(exe), "--domain", str(dds_domain), "--timeout-s", "1"], env=env,
                       capture_output=True, text=True, timeout=10)
    assert r.returncode == 1 and "CYCLONEDDS_URI" in r.stderr


@pytest.mark.timeout(60)
def test_python_writer_to_cpp_reader_payload_is_equal(probe, dds_domain):
    from cyclonedds.core import Listener, Policy, Qos
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.pub import DataWriter
    from cyclonedds.topic import Topic
    from cyclonedds.util import duration

    assert os.environ["CYCLONEDDS_URI"] == LOOPBACK_CONFIG.as_uri()
    wait_for_line(probe, probe.stderr, "READY", 15)

    sent = CartesianDeltaChunk_(
        header=ChunkHeader_(trace_id=2**64 - 2, seq=2**64 - 3, chunk_count=3,
                            stamp=Time_(sec=1_700_000_000, nanosec=123_456_789),
                            frame_id="panda_link0", ee_name="panda_hand \"q\""),
        rows=[CartesianDeltaRow_(delta=[0.1, -0.2, 0.3, -0.4, 0.5, -0.6]),
              CartesianDeltaRow_(delta=[1e-300, -0.0, 1.0, -1.0, 2.0 / 3.0, 5e-324])])
    dp = DomainParticipant(dds_domain)
    topic = Topic(dp, TOPIC, CartesianDeltaChunk_)
    qos = Qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.History.KeepLast(8),
              Policy.Durability.Volatile)
    matched = threading.Event()
    listener = Listener(on_publication_matched=lambda _w, st: st.current_count > 0 and matched.set())
    writer = DataWriter(dp, topic, qos=qos, listener=listener)
    assert matched.wait(10), "the C++ reader was never matched (type name or QoS?)"
    writer.write(sent)
    writer.wait_for_acks(duration(seconds=5))

    out, err = probe.communicate(timeout=20)
    assert probe.returncode == 0, f"probe exit {probe.returncode}: {err}"
    got = json.loads(out)
    h = sent.header
    assert got["trace_id"] == h.trace_id and got["seq"] == h.seq and got["chunk_count"] == h.chunk_count
    assert got["stamp"] == {"sec": h.stamp.sec, "nanosec": h.stamp.nanosec}
    assert got["frame_id"] == h.frame_id and got["ee_name"] == h.ee_name
    assert got["rows"] == [list(r.delta) for r in sent.rows]  # %.17g: exact doubles
