"""A policy-side client of the panda_mobile HAL node over raw Cyclone DDS.

Sends one trace as up to four typed chunks on their own topics, sharing a trace_id
(openral_client.dispatcher makes them from a flat env action). Also reads what the node
publishes. Used by the demo, the benchmarks and the over-the-wire tests. The wire types are
the idlc-generated classes of idl/ (one definition).

Every participant must use the loopback-only Cyclone config: this module refuses to start
when CYCLONEDDS_URI is unset.
"""

from __future__ import annotations

import ctypes as ct
import dataclasses
import os
import threading
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from openral_client.digest import stamp_ns

if not os.environ.get("CYCLONEDDS_URI"):
    raise RuntimeError(
        "CYCLONEDDS_URI is unset: export it to file://<repo>/config/cyclonedds-loopback.xml "
        "(Cyclone's default config multicasts on the external interface)"
    )

import openral_modes  # noqa: E402  (ActionChunk.msg's mode codes)
import openral_topics as topics  # noqa: E402  (idl/topics.json)
from builtin_interfaces.msg.dds_ import Time_  # noqa: E402
from cyclonedds.core import DDSException, InstanceState, Policy, Qos, ReadCondition, SampleState, ViewState  # noqa: E402
from cyclonedds.domain import DomainParticipant  # noqa: E402
from cyclonedds.internal import InvalidSample, dds_c_t, load_cyclonedds  # noqa: E402
from cyclonedds.pub import DataWriter  # noqa: E402
from cyclonedds.sub import DataReader  # noqa: E402
from cyclonedds.topic import Topic  # noqa: E402
from cyclonedds.util import duration  # noqa: E402
from geometry_msgs.msg.dds_ import PoseStamped_, Twist_, Vector3_  # noqa: E402
from openral_drop_reasons import NAMES as DROP_REASON_NAMES  # noqa: E402  (DropEvent.msg's constants)
from openral_msgs.msg.dds_ import (  # noqa: E402
    ActionChunk_,
    BodyTwistChunk_,
    BodyTwistRow_,
    CartesianDeltaChunk_,
    CartesianDeltaRow_,
    ChunkHeader_,
    DropEvent_,
    GripperPositionChunk_,
    HalStatus_,
    JointPositionChunk_,
    JointRow7_,
    JointRow10_,
    JointRow11_,
)
from openral_type_hashes import user_data  # noqa: E402  (build-time RIHS01 hashes, idl/cmake/rihs01.py)
from sensor_msgs.msg.dds_ import JointState_  # noqa: E402

from openral_client import sros2_qos  # noqa: E402

MODES = {name: code for code, name in openral_modes.NAMES.items()}  # ActionChunk.msg's constants
# By HalStatus.dropped slot.
DROP_REASONS = [DROP_REASON_NAMES.get(i, f"REASON_{i}") for i in range(max(DROP_REASON_NAMES) + 1)]


def _qos(depth: int, kind=None) -> Qos:
    # Same profile as the node: RELIABLE, KEEP_LAST, VOLATILE, XCDR1 (what rmw_cyclonedds speaks),
    # and, given the endpoint's type, its ROS 2 type hash in USER_DATA (the node refuses command
    # writers that do not announce it).
    policies = [
        Policy.Reliability.Reliable(duration(milliseconds=100)),
        Policy.History.KeepLast(depth),
        Policy.Durability.Volatile,
        Policy.DataRepresentation(use_cdrv0_representation=True),
    ]
    if kind is not None:
        policies.append(Policy.Userdata(user_data(kind.__idl_typename__)))
    return Qos(*policies)


def dds_topic(namespace: str, relative: str) -> str:
    """DDS topic of a node-relative ROS topic under a ROS 2 namespace (rmw_cyclonedds naming):
    ("/robot1", "joint_states") -> "rt/robot1/joint_states"; the root namespace is "/"."""
    ns = "/" + namespace.strip("/") if namespace.strip("/") else ""
    return f"rt{ns}/{relative}"


_ddsc = load_cyclonedds()
_ddsc.dds_get_publication_matched_status.argtypes = [dds_c_t.entity, ct.POINTER(dds_c_t.publication_matched_status)]
_ddsc.dds_get_publication_matched_status.restype = dds_c_t.returnv


def matched_readers(writer: DataWriter) -> int:
    """Readers this writer has matched, polled through the C API. Not a Listener on purpose: a
    discovery callback that needs the GIL while another thread sits in the binding can deadlock
    the process (seen with two clients in one process under load)."""
    status = dds_c_t.publication_matched_status()
    if _ddsc.dds_get_publication_matched_status(writer._ref, ct.byref(status)) < 0:
        return 0
    return status.current_count


@dataclass
class Received:
    """Samples read so far, with local arrival times (time.monotonic_ns)."""

    samples: list = field(default_factory=list)
    arrivals: list = field(default_factory=list)


class HalClient:
    """Writers for every command topic, readers for every output topic of the node.

    Honours ROS 2's ROS_SECURITY_* variables (openral_client.sros2_qos) as enclave `enclave` (the override
    variable wins). A writer the enclave's permissions refuse is None, its reason in `refused`.
    Every topic lives under the ROS 2 `namespace` (dds_topic). Each command writer numbers its
    chunks 1, 2, 3, ... in header.seq (the node counts the holes SEQUENCE_GAP); `sequenced=False`
    writes seq 0, as a hand-written rclpy publisher does (the node then cannot see gaps)."""

    # The cyclonedds binding builds each type's XTypes object on first use, and two threads doing
    # that at once corrupt it ("local sertype with invalid top-level type"): one at a time.
    _setup_lock = threading.Lock()
    # ...and it serializes every sample of a type into one buffer shared by the whole process:
    # two threads writing the same type at once mix their bytes (a chunk carrying the other
    # robot's stamp was refused INCONSISTENT in the fleet demo). Writes, too, one at a time.
    _write_lock = threading.Lock()

    def __init__(self, domain: int, depth: int = 16, history: int = 4000, enclave: str = "/policy",
                 namespace: str = "/", sequenced: bool = True) -> None:
        self.sequenced = sequenced
        self._seq: dict[int, int] = {}  # id(writer) -> the last seq it wrote
        with HalClient._setup_lock:
            self._setup(domain, depth, history, enclave, namespace)

    def _setup(self, domain: int, depth: int, history: int, enclave: str, namespace: str) -> None:
        qos = sros2_qos.participant_qos(enclave)
        self.participant = DomainParticipant(domain) if qos is None else DomainParticipant(domain, qos=qos)
        dp = self.participant
        self._writers: list[DataWriter] = []
        self.refused: dict[str, str] = {}

        def writer(name: str, kind):
            try:
                w = DataWriter(dp, Topic(dp, dds_topic(namespace, name), kind), qos=_qos(depth, kind))
            except DDSException as e:
                if e.code != DDSException.DDS_RETCODE_NOT_ALLOWED_BY_SECURITY:
                    raise
                self.refused[dds_topic(namespace, name)] = str(e)
                return None
            self._writers.append(w)
            return w

        self.joint_position = writer(topics.JOINT_POSITION, JointPositionChunk_)
        self.cartesian_delta = writer(topics.CARTESIAN_DELTA, CartesianDeltaChunk_)
        self.gripper_position = writer(topics.GRIPPER_POSITION, GripperPositionChunk_)
        self.body_twist = writer(topics.BODY_TWIST, BodyTwistChunk_)
        self.legacy = writer(topics.LEGACY, ActionChunk_)
        self.cmd_vel = writer(topics.CMD_VEL, Twist_)

        def reader(name: str, kind):
            return DataReader(dp, Topic(dp, dds_topic(namespace, name), kind), qos=_qos(history, kind))

        self.joint_states = reader(topics.JOINT_STATES, JointState_)
        self.status = reader(topics.STATUS, HalStatus_)
        self.drops = reader(topics.DROPS, DropEvent_)
        self.ee_pose = reader(topics.EE_POSE, PoseStamped_)
        self.object_pose = reader(topics.OBJECT_POSE, PoseStamped_)
        # status first: the node writes a tick's other outputs before its status, so a poll
        # that takes status N then takes the rest of tick N as well.
        self.received = {
            "status": Received(), "joint_states": Received(), "drops": Received(),
            "ee_pose": Received(), "object_pose": Received(),
        }
        self._lock = threading.Lock()

    # --- discovery -------------------------------------------------------------------------
    def wait_matched(self, timeout: float = 10.0) -> None:
        """Block until every command writer (that security allowed) has matched the node's reader."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if all(matched_readers(w) > 0 for w in self._writers):
                return
            time.sleep(0.01)
        missing = [w.topic.name for w in self._writers if matched_readers(w) == 0]
        raise TimeoutError(f"command writers of {missing} never matched a HAL node reader")

    # --- commands --------------------------------------------------------------------------
    @staticmethod
    def header(trace_id: int, chunk_count: int, stamp_ns: int | None = None, frame_id: str = "",
               ee_name: str = "") -> ChunkHeader_:
        stamp_ns = time.time_ns() if stamp_ns is None else stamp_ns
        return ChunkHeader_(
            trace_id=trace_id, seq=0, chunk_count=chunk_count,  # numbered() sets seq
            stamp=Time_(sec=stamp_ns // 1_000_000_000, nanosec=stamp_ns % 1_000_000_000),
            frame_id=frame_id, ee_name=ee_name,
        )

    def numbered(self, writer: DataWriter, chunk):
        """`chunk` with `writer`'s next header.seq (a copy of the header: chunks of one trace
        share theirs). Call once per chunk, before its first write attempt."""
        if self.sequenced:
            n = self._seq[id(writer)] = self._seq.get(id(writer), 0) + 1
            chunk.header = dataclasses.replace(chunk.header, seq=n)
        return chunk

    def send_trace(
        self,
        trace_id: int,
        cartesian: Sequence[Sequence[float]] | None = None,
        gripper: Sequence[float] | None = None,
        body_twist: Sequence[Sequence[float]] | None = None,
        joints: Sequence[Sequence[float]] | None = None,
        order: Iterable[str] | None = None,
        chunk_count: int | None = None,
        stamp_ns: int | None = None,
        on_write=None,
    ) -> int:
        """Publish one trace as typed chunks (rows per surface); `on_write(topic, sample)` sees each
        written chunk (the bag recorder). @return monotonic ns after the last write."""
        parts = {}
        if cartesian is not None:
            parts["cartesian"] = (self.cartesian_delta, lambda h: CartesianDeltaChunk_(
                header=h, rows=[CartesianDeltaRow_(delta=list(map(float, r))) for r in cartesian]))
        if gripper is not None:
            parts["gripper"] = (self.gripper_position, lambda h: GripperPositionChunk_(
                header=h, opening=[float(g) for g in gripper]))
        if body_twist is not None:
            parts["body_twist"] = (self.body_twist, lambda h: BodyTwistChunk_(
                header=h, rows=[BodyTwistRow_(twist=list(map(float, r))) for r in body_twist]))
        if joints is not None:
            parts["joints"] = (self.joint_position, lambda h: self.joint_chunk(h, joints))
        count = len(parts) if chunk_count is None else chunk_count
        stamp_ns = time.time_ns() if stamp_ns is None else stamp_ns
        h = self.header(trace_id, count, stamp_ns, frame_id="base_link", ee_name="panda_hand")
        for name in (order or parts.keys()):
            writer, build = parts[name]
            sample = self.numbered(writer, build(h))
            with HalClient._write_lock:
                writer.write(sample)
            if on_write:
                on_write(writer.topic.name, sample)
        return time.monotonic_ns()

    @staticmethod
    def joint_chunk(h: ChunkHeader_, rows: Sequence[Sequence[float]]) -> JointPositionChunk_:
        width = len(rows[0])
        kinds = {7: JointRow7_, 10: JointRow10_, 11: JointRow11_}
        typed = [kinds[width](q=list(map(float, r))) for r in rows]
        return JointPositionChunk_(
            header=h, rows7=typed if width == 7 else [], rows10=typed if width == 10 else [],
            rows11=typed if width == 11 else [])

    def send_legacy(self, trace_id: int, mode: int, n_dof: int, data: Sequence[float], chunk_count: int = 1) -> None:
        chunk = self.numbered(self.legacy, ActionChunk_(
            header=self.header(trace_id, chunk_count), control_mode=mode, n_dof=n_dof, data=[float(x) for x in data]))
        with HalClient._write_lock:
            self.legacy.write(chunk)

    def send_cmd_vel(self, vx: float = 0.0, vy: float = 0.0, wz: float = 0.0) -> None:
        twist = Twist_(linear=Vector3_(x=vx, y=vy, z=0.0), angular=Vector3_(x=0.0, y=0.0, z=wz))
        with HalClient._write_lock:
            self.cmd_vel.write(twist)

    # --- outputs ---------------------------------------------------------------------------
    def poll(self) -> dict[str, list]:
        """Move everything the readers hold into `received` (with arrival times).

        @return the samples this call took, by topic key."""
        now = time.monotonic_ns()
        new = {}
        for name in self.received:
            reader = getattr(self, name)
            new[name] = got = valid(take_all(reader))
            if got:
                with self._lock:
                    self.received[name].samples.extend(got)
                    self.received[name].arrivals.extend([now] * len(got))
        return new

    def latest_status(self) -> HalStatus_ | None:
        self.poll()
        s = self.received["status"].samples
        return s[-1] if s else None

    def wait_sample(self, topic: str, predicate, timeout: float = 10.0, poll_s: float = 0.005):
        """Wait for a sample on `topic` (a key of `received`) that satisfies predicate(sample)."""
        end = time.monotonic() + timeout
        seen = 0
        while time.monotonic() < end:
            self.poll()
            samples = self.received[topic].samples
            for s in samples[seen:]:
                if predicate(s):
                    return s
            seen = len(samples)
            time.sleep(poll_s)
        last = self.received[topic].samples[-1] if self.received[topic].samples else None
        raise TimeoutError(f"no {topic} sample matched within {timeout} s; last: {last}")

    def wait_status(self, predicate, timeout: float = 10.0, poll_s: float = 0.005) -> HalStatus_:
        """Wait for a status that satisfies predicate(status)."""
        return self.wait_sample("status", predicate, timeout, poll_s)

    def wait_joint_state_at(self, sim_time_ns: int, timeout: float = 3.0) -> JointState_:
        """The joint_states the node published for the tick that ended at `sim_time_ns`."""
        return self.wait_sample("joint_states", lambda js: stamp_ns(js) == sim_time_ns, timeout, 0.002)

    def latest_joint_state(self) -> JointState_ | None:
        self.poll()
        s = self.received["joint_states"].samples
        return s[-1] if s else None

    def close(self) -> None:
        self.participant = None


def joint_position(js: JointState_, name: str) -> float:
    """The position of joint `name` in a joint_states sample."""
    return js.position[list(js.name).index(name)]


def arrival_condition(reader) -> ReadCondition:
    """A condition that holds while `reader` has any sample: attached to a WaitSet, it wakes a
    consumer when samples arrive (taking them clears it)."""
    return ReadCondition(reader, SampleState.Any | ViewState.Any | InstanceState.Any)


def take_all(reader, chunk: int = 256) -> list:
    """Every sample the reader holds, `chunk` at a time: the binding sizes its buffers for N,
    so take(N=4096) costs 32 us even when the reader is empty, take(N=256) 1.3 us."""
    out = []
    while True:
        got = reader.take(N=chunk)
        out.extend(got)
        if len(got) < chunk:
            return out


def valid(samples: list) -> list:
    """Drop the InvalidSample markers Cyclone delivers when a writer goes away."""
    return [s for s in samples if not isinstance(s, InvalidSample)]


def dropped_by_reason(status: HalStatus_) -> dict[str, int]:
    return {DROP_REASONS[i]: int(n) for i, n in enumerate(status.dropped) if n and i < len(DROP_REASONS)}


def conserved(status: HalStatus_) -> bool:
    return status.received == status.applied + status.pending + sum(status.dropped)
