"""Over the wire: ROS 2 type identity (docs/design.md §8). The node announces RIHS01 hashes on every
endpoint and refuses command writers that do not prove our type, from raw DDS (the PyPI
cyclonedds binding): a same-named type with int64 rows, and writers that announce no hash."""

import time
from dataclasses import dataclass

import pytest
from openral_client.process import REPO, connected_node, fresh_domain, hal_node
from test_rihs01 import idl_registry

pytestmark = pytest.mark.timeout(120)

WRONG_TYPE = 15


# The same-named wrong type: CartesianDeltaChunk_ whose rows are int64[6] (annotations are
# resolved at class creation, so no `from __future__ import annotations` in this file).
from cyclonedds.idl import IdlStruct  # noqa: E402
from cyclonedds.idl.annotations import final  # noqa: E402
from cyclonedds.idl.types import array, int64, sequence  # noqa: E402
from openral_client.client import joint_position  # noqa: E402
from openral_msgs.msg.dds_ import ChunkHeader_  # noqa: E402


@dataclass
@final
class IntRow(IdlStruct, typename="openral_msgs::msg::dds_::CartesianDeltaRow_"):
    delta: array[int64, 6]


@dataclass
@final
class IntChunk(IdlStruct, typename="openral_msgs::msg::dds_::CartesianDeltaChunk_"):
    header: ChunkHeader_
    rows: sequence[IntRow]


def int_rows_hash() -> str:
    """What ROS 2 would announce for the same-named type whose rows are int64[6]."""
    reg = idl_registry()
    reg.add("openral_msgs/msg/CartesianDeltaRow", "int64[6] delta\n")
    return reg.type_hash("openral_msgs/msg/CartesianDeltaChunk")


def raw_writer(dp, topic: str, kind, user_data: bytes | None, reliable: bool = True):
    from cyclonedds.core import Policy, Qos
    from cyclonedds.pub import DataWriter
    from cyclonedds.topic import Topic
    from cyclonedds.util import duration
    from openral_client.client import matched_readers

    policies = [Policy.Reliability.Reliable(duration(milliseconds=100)) if reliable else Policy.Reliability.BestEffort,
                Policy.History.KeepLast(16), Policy.Durability.Volatile,
                Policy.DataRepresentation(use_cdrv0_representation=True)]
    if user_data is not None:
        policies.append(Policy.Userdata(user_data))
    w = DataWriter(dp, Topic(dp, topic, kind), qos=Qos(*policies))
    end = time.monotonic() + 10
    while reliable and matched_readers(w) == 0 and time.monotonic() < end:
        time.sleep(0.01)
    assert not reliable or matched_readers(w) > 0, f"{topic}: raw writer never matched the node"
    return w


def node_log(proc) -> str:
    proc.terminate()
    out, _ = proc.communicate(timeout=10)
    return out


def test_same_named_int64_type_and_hashless_writers_are_refused_counted_and_move_nothing(build_dir):
    from cyclonedds.domain import DomainParticipant
    from geometry_msgs.msg.dds_ import Twist_, Vector3_
    from openral_client.client import conserved
    from openral_msgs.msg.dds_ import CartesianDeltaChunk_, CartesianDeltaRow_

    domain = fresh_domain()
    with connected_node(build_dir, domain, "--backend", "twin", "--rate", "50") as (client, proc):
        before = client.latest_joint_state()
        raw = DomainParticipant(domain)
        wrong = raw_writer(raw, "rt/openral/safe_action/cartesian_delta", IntChunk,
                           f"typehash={int_rows_hash()};".encode())
        hashless = raw_writer(raw, "rt/openral/safe_action/cartesian_delta", CartesianDeltaChunk_, None)
        hashless_vel = raw_writer(raw, "rt/cmd_vel", Twist_, None)
        for trace in range(1, 6):
            # The bit pattern of 1.0 as int64: what moved the arm 0.46 m before this check.
            wrong.write(IntChunk(header=client.header(trace, 1), rows=[IntRow(delta=[4607182418800017408] + [0] * 5)]))
        for trace in range(6, 9):
            hashless.write(CartesianDeltaChunk_(header=client.header(trace, 1),
                                                rows=[CartesianDeltaRow_(delta=[1.0, 0, 0, 0, 0, 0])]))
        for _ in range(2):
            hashless_vel.write(Twist_(linear=Vector3_(x=0.5, y=0, z=0), angular=Vector3_(x=0, y=0, z=0)))
        # Chunks are refused on the chunk counters (with a DropEvent each); cmd_vel, teleop, on its
        # own counters (outside the chunk conservation identity).
        s = client.wait_status(lambda s: s.dropped[WRONG_TYPE] == 8 and s.cmd_vel_dropped[WRONG_TYPE] == 2)
        time.sleep(0.3)
        s = client.latest_status()
        assert s.dropped[WRONG_TYPE] == 8 and sum(s.dropped) == 8
        assert s.cmd_vel_dropped[WRONG_TYPE] == 2 and s.cmd_vel_applied == 0
        assert s.received == 8 and s.applied == 0 and s.last_applied_trace_id == 0
        assert list(s.last_cartesian_delta) == [0.0] * 6 and not s.cmd_vel_active
        assert conserved(s)
        events = [e for e in client.received["drops"].samples if e.reason == WRONG_TYPE]
        assert len(events) == 8 and {e.reason_name for e in events} == {"WRONG_TYPE"}
        assert sorted(e.mode for e in events) == [2] * 8
        after = client.latest_joint_state()
        for name in ("base_x", "base_y", "base_yaw", "panda_joint1", "panda_gripper"):
            assert joint_position(after, name) == pytest.approx(joint_position(before, name))

        # Our own client, which announces the hash, is still obeyed on the same reader.
        client.send_trace(20, cartesian=[[0.25, 0, 0, 0, 0, 0]])
        ok = client.wait_status(lambda s: s.last_applied_trace_id == 20)
        assert list(ok.last_cartesian_delta)[0] == pytest.approx(0.25)
        assert ok.dropped[WRONG_TYPE] == 8
        log = node_log(proc)
    ours = idl_registry().type_hash("openral_msgs/msg/CartesianDeltaChunk")
    wrong_lines = [ln for ln in log.splitlines() if "refusing writer" in ln and int_rows_hash() in ln]
    assert len(wrong_lines) == 1, log  # one line per writer, not per sample
    assert "rt/openral/safe_action/cartesian_delta" in wrong_lines[0] and ours in wrong_lines[0]
    hashless_lines = [ln for ln in log.splitlines() if "announces no type hash" in ln]
    assert len(hashless_lines) == 2, log
    assert any("rt/cmd_vel" in ln for ln in hashless_lines)


def test_allow_hashless_writers_admits_them_but_never_a_wrong_hash(build_dir, tmp_path):
    from cyclonedds.domain import DomainParticipant
    from geometry_msgs.msg.dds_ import Twist_, Vector3_

    cfg = (REPO / "config" / "panda_mobile" / "node.yaml").read_text()
    cfg = cfg.replace("robot_description: robot.yaml", f"robot_description: {REPO}/config/panda_mobile/robot.yaml")
    cfg = cfg.replace("allow_hashless_writers: false", "allow_hashless_writers: true")
    (tmp_path / "node.yaml").write_text(cfg)
    domain = fresh_domain()
    with connected_node(build_dir, domain, "--backend", "twin", "--rate", "50",
                        "--config", str(tmp_path / "node.yaml")) as (client, proc):
        x0 = joint_position(client.latest_joint_state(), "base_x")
        raw = DomainParticipant(domain)
        wrong_vel = raw_writer(raw, "rt/cmd_vel", Twist_, b"typehash=RIHS01_" + b"0" * 64 + b";")
        hashless_vel = raw_writer(raw, "rt/cmd_vel", Twist_, None)
        wrong_vel.write(Twist_(linear=Vector3_(x=0.5, y=0, z=0), angular=Vector3_(x=0, y=0, z=0)))
        client.wait_status(lambda s: s.cmd_vel_dropped[WRONG_TYPE] == 1)
        hashless_vel.write(Twist_(linear=Vector3_(x=0.5, y=0, z=0), angular=Vector3_(x=0, y=0, z=0)))
        client.wait_status(lambda s: s.cmd_vel_active)
        time.sleep(0.2)
        assert joint_position(client.latest_joint_state(), "base_x") - x0 > 0.05
        assert client.latest_status().cmd_vel_dropped[WRONG_TYPE] == 1
        assert client.latest_status().dropped[WRONG_TYPE] == 0
        log = node_log(proc)
    assert "accepted: allow_hashless_writers is on" in log


def test_every_node_endpoint_announces_its_ros2_type_hash(build_dir):
    from cyclonedds.builtin import BuiltinDataReader, BuiltinTopicDcpsPublication, BuiltinTopicDcpsSubscription
    from cyclonedds.core import Policy
    from cyclonedds.domain import DomainParticipant

    hashes = {t: idl_registry().type_hash(t) for t in idl_registry().fields}
    by_dds = {f"{t.split('/')[0]}::msg::dds_::{t.split('/')[2]}_": h for t, h in hashes.items()}
    domain = fresh_domain()
    with hal_node(build_dir, domain, "--backend", "twin", "--rate", "50"):
        dp = DomainParticipant(domain)
        seen: dict[str, tuple[str, bytes]] = {}
        readers = [BuiltinDataReader(dp, BuiltinTopicDcpsPublication), BuiltinDataReader(dp, BuiltinTopicDcpsSubscription)]
        end = time.monotonic() + 10
        while len(seen) < 13 and time.monotonic() < end:
            for r in readers:
                for e in r.take(N=100):
                    if e.participant_key != dp.guid:
                        seen[e.topic_name] = (e.type_name, e.qos[Policy.Userdata].data)
            time.sleep(0.05)
    # 6 command readers, the reset reader, 5 outputs (the twin has no object: no object_pose), ros_discovery_info
    assert len(seen) == 13 and "rt/openral/hal/object_pose" not in seen, sorted(seen)
    for topic, (type_name, user_data) in seen.items():
        assert user_data == f"typehash={by_dds[type_name]};".encode(), topic
    assert seen["rt/joint_states"][1] == b"typehash=RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e;"
    assert seen["rt/cmd_vel"][1] == b"typehash=RIHS01_9c45bf16fe0983d80e3cfe750d6835843d265a9a6c46bd2e609fcddde6fb8d2a;"


def test_a_writer_whose_qos_cannot_match_gets_one_clear_log_line(build_dir):
    from cyclonedds.domain import DomainParticipant
    from geometry_msgs.msg.dds_ import Twist_
    from openral_type_hashes import user_data

    domain = fresh_domain()
    with hal_node(build_dir, domain, "--backend", "twin", "--rate", "50") as proc:
        from openral_client.client import HalClient

        client = HalClient(domain)
        client.wait_matched()
        raw = DomainParticipant(domain)
        raw_writer(raw, "rt/cmd_vel", Twist_, user_data("geometry_msgs::msg::dds_::Twist_"), reliable=False)
        time.sleep(2.0)
        log = node_log(proc)
    lines = [ln for ln in log.splitlines() if "cannot match" in ln]
    assert len(lines) == 1, log
    assert "rt/cmd_vel" in lines[0] and "RELIABILITY" in lines[0]
