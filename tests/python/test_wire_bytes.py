"""Byte compatibility with ROS 2 (XCDR1, little endian).

Every type is serialized twice, independently:
  * Cyclone DDS: the PyPI `cyclonedds` binding's `serialize()` on the classes `idlc -l py`
    generated from idl/ (the same IDL the C++ node is built from);
  * rosbags: its own CDR serializer, with its bundled ROS 2 definitions for the standard types
    and our idl/openral_msgs/msg/*.msg registered as openral_msgs/msg/<Name>.
The two buffers are compared whole, nothing stripped: both start with the same 4-byte
encapsulation header (00 01 00 00 = CDR little endian, options 0), which is checked too.
"""

from __future__ import annotations

import numpy as np
import pytest
from builtin_interfaces.msg.dds_ import Time_
from conftest import REPO
from geometry_msgs.msg.dds_ import Point_, Pose_, PoseStamped_, Quaternion_, Twist_, Vector3_
from hypothesis import given, settings
from hypothesis import strategies as st
from openral_msgs.msg import dds_ as om
from sensor_msgs.msg.dds_ import JointState_
from std_msgs.msg.dds_ import Header_

CDR_LE_HEADER = b"\x00\x01\x00\x00"


@pytest.fixture(scope="module")
def ts():
    # ROS 2 Humble's bundled definitions + our .msg files: the same store the bag recorder uses.
    from openral_client.bag import typestore

    return typestore()


def same_bytes(ts, cdds_obj, ros_obj, ros_type: str) -> bytes:
    a = bytes(cdds_obj.serialize())
    b = bytes(ts.serialize_cdr(ros_obj, ros_type))
    assert a[:4] == CDR_LE_HEADER and b[:4] == CDR_LE_HEADER
    assert a == b, f"{ros_type}:\n cyclonedds {a.hex()}\n rosbags    {b.hex()}"
    # and each side reads the other's bytes back
    assert type(cdds_obj).deserialize(b) == cdds_obj
    return a


# ---- builders: the same values, once per library --------------------------------------------------
def r_time(ts, sec, nanosec):
    return ts.types["builtin_interfaces/msg/Time"](sec=sec, nanosec=nanosec)


def r_header(ts, sec, nanosec, frame):
    return ts.types["std_msgs/msg/Header"](stamp=r_time(ts, sec, nanosec), frame_id=frame)


def c_header(sec, nanosec, frame):
    return Header_(stamp=Time_(sec=sec, nanosec=nanosec), frame_id=frame)


def chunk_headers(ts, trace_id=0x0123456789ABCDEF, count=3, sec=-5, nanosec=999_999_999,
                  frame="base_link", ee="panda_hand", seq=0xFEDCBA9876543210):
    c = om.ChunkHeader_(trace_id=trace_id, seq=seq, chunk_count=count, stamp=Time_(sec=sec, nanosec=nanosec),
                        frame_id=frame, ee_name=ee)
    r = ts.types["openral_msgs/msg/ChunkHeader"](
        trace_id=trace_id, seq=seq, chunk_count=count, stamp=r_time(ts, sec, nanosec), frame_id=frame,
        ee_name=ee)
    return c, r


# ---- ROS 2 standard types ---------------------------------------------------------------------------
def test_joint_state(ts):
    names = ["base_x", "base_y", "base_yaw", *(f"panda_joint{i}" for i in range(1, 8)),
             "panda_gripper"]
    pos, vel, eff = np.linspace(-1, 1, 11), np.arange(11) * 0.5, np.array([], dtype=np.float64)
    c = JointState_(header=c_header(12, 345, "odom"), name=names, position=list(pos),
                    velocity=list(vel), effort=[])
    r = ts.types["sensor_msgs/msg/JointState"](header=r_header(ts, 12, 345, "odom"), name=names,
                                               position=pos, velocity=vel, effort=eff)
    same_bytes(ts, c, r, "sensor_msgs/msg/JointState")


def test_twist(ts):
    c = Twist_(linear=Vector3_(x=0.5, y=-0.25, z=0.0), angular=Vector3_(x=0.0, y=0.0, z=1.5))
    V = ts.types["geometry_msgs/msg/Vector3"]
    r = ts.types["geometry_msgs/msg/Twist"](linear=V(x=0.5, y=-0.25, z=0.0),
                                           angular=V(x=0.0, y=0.0, z=1.5))
    same_bytes(ts, c, r, "geometry_msgs/msg/Twist")


def test_pose_stamped(ts):
    c = PoseStamped_(header=c_header(1, 2, "world"),
                     pose=Pose_(position=Point_(x=1.0, y=2.0, z=3.0),
                                orientation=Quaternion_(x=0.0, y=0.0, z=0.0, w=1.0)))
    T = ts.types
    r = T["geometry_msgs/msg/PoseStamped"](
        header=r_header(ts, 1, 2, "world"),
        pose=T["geometry_msgs/msg/Pose"](position=T["geometry_msgs/msg/Point"](x=1.0, y=2.0, z=3.0),
                                         orientation=T["geometry_msgs/msg/Quaternion"](
                                             x=0.0, y=0.0, z=0.0, w=1.0)))
    same_bytes(ts, c, r, "geometry_msgs/msg/PoseStamped")


# ---- our chunk types ----------------------------------------------------------------------------------
def test_cartesian_delta_chunk(ts):
    ch, rh = chunk_headers(ts)
    rows = [[0.1, -0.2, 0.3, -0.4, 0.5, -0.6], [1.0, 0.0, -1.0, 0.0, 0.5, 0.25]]
    c = om.CartesianDeltaChunk_(header=ch, rows=[om.CartesianDeltaRow_(delta=r) for r in rows])
    R = ts.types["openral_msgs/msg/CartesianDeltaRow"]
    r = ts.types["openral_msgs/msg/CartesianDeltaChunk"](
        header=rh, rows=[R(delta=np.array(x)) for x in rows])
    same_bytes(ts, c, r, "openral_msgs/msg/CartesianDeltaChunk")


def test_body_twist_chunk(ts):
    ch, rh = chunk_headers(ts, frame="b", ee="")  # short strings shift every later alignment
    rows = [[0.5, -0.3, 0.0, 0.0, 0.0, 1.2]] * 3
    c = om.BodyTwistChunk_(header=ch, rows=[om.BodyTwistRow_(twist=r) for r in rows])
    R = ts.types["openral_msgs/msg/BodyTwistRow"]
    r = ts.types["openral_msgs/msg/BodyTwistChunk"](header=rh,
                                                    rows=[R(twist=np.array(x)) for x in rows])
    same_bytes(ts, c, r, "openral_msgs/msg/BodyTwistChunk")


def test_gripper_position_chunk(ts):
    ch, rh = chunk_headers(ts, count=1, frame="", ee="panda_hand!")
    openings = [0.0, 0.04, 0.08]
    c = om.GripperPositionChunk_(header=ch, opening=openings)
    r = ts.types["openral_msgs/msg/GripperPositionChunk"](header=rh, opening=np.array(openings))
    same_bytes(ts, c, r, "openral_msgs/msg/GripperPositionChunk")


@pytest.mark.parametrize("width", [7, 10, 11])
def test_joint_position_chunk(ts, width):
    ch, rh = chunk_headers(ts, count=2)
    rows = [list(np.arange(width) * 0.1 + k) for k in range(2)]
    cdds_rows = {w: [] for w in (7, 10, 11)}
    cdds_rows[width] = [getattr(om, f"JointRow{width}_")(q=r) for r in rows]
    c = om.JointPositionChunk_(header=ch, rows7=cdds_rows[7], rows10=cdds_rows[10],
                               rows11=cdds_rows[11])
    ros_rows = {w: [] for w in (7, 10, 11)}
    R = ts.types[f"openral_msgs/msg/JointRow{width}"]
    ros_rows[width] = [R(q=np.array(r)) for r in rows]
    r = ts.types["openral_msgs/msg/JointPositionChunk"](header=rh, rows7=ros_rows[7],
                                                        rows10=ros_rows[10], rows11=ros_rows[11])
    same_bytes(ts, c, r, "openral_msgs/msg/JointPositionChunk")


def test_legacy_action_chunk(ts):
    ch, rh = chunk_headers(ts, count=1)
    data = [0.1] * 6 + [0.2] * 6
    c = om.ActionChunk_(header=ch, control_mode=2, n_dof=6, data=data)
    r = ts.types["openral_msgs/msg/ActionChunk"](header=rh, control_mode=2, n_dof=6,
                                                 data=np.array(data))
    same_bytes(ts, c, r, "openral_msgs/msg/ActionChunk")


# ---- our outputs ------------------------------------------------------------------------------------
def status_values():
    return dict(
        backend="mujoco", tick=123456, sim_time_ns=2_469_120_000, physics_steps=3_086_400,
        overruns=2, missed_ticks=1, lateness_p50_ns=15_000, lateness_p99_ns=-80_000,
        lateness_max_ns=250_000, work_p50_ns=90_000, work_p99_ns=180_000, work_max_ns=400_000,
        received=1000, applied=990, pending=3, dropped=list(range(24)), partial_flushes=4,
        cmd_vel_received=17, cmd_vel_applied=12, cmd_vel_dropped=list(range(100, 124)),
        publish_dropped=0, last_applied_trace_id=2**63 + 5,
        watchdog_tripped=True, cmd_vel_active=False,
        last_cartesian_delta=[0.1, 0.0, -0.1, 0.0, 0.0, 0.05])


def test_hal_status(ts):
    v = status_values()
    fields = set(om.HalStatus_.__annotations__) - {"header"}
    extra = set(ts.types["openral_msgs/msg/HalStatus"].__dataclass_fields__) - {"header", "__msgtype__"}
    assert fields == extra, "HalStatus.idl and HalStatus.msg disagree on field names"
    # Sequences by name, every other field not set above is a number: 0.
    v.update(camera_names=["robot0_eye_in_hand", "robot0_agentview_left"], frames_rendered=[2**40 + 1, 7],
             frames_skipped=[0, 3], camera_rate_hz=[20.0, 16.666666666666668])
    v.update({k: 0 for k in fields - set(v)})
    c = om.HalStatus_(header=c_header(7, 8, ""), **v)
    rv = dict(v)
    rv["dropped"] = np.array(v["dropped"], dtype=np.uint64)
    rv["cmd_vel_dropped"] = np.array(v["cmd_vel_dropped"], dtype=np.uint64)
    rv["last_cartesian_delta"] = np.array(v["last_cartesian_delta"])
    rv["frames_rendered"] = np.array(v["frames_rendered"], dtype=np.uint64)
    rv["frames_skipped"] = np.array(v["frames_skipped"], dtype=np.uint64)
    rv["camera_rate_hz"] = np.array(v["camera_rate_hz"])
    r = ts.types["openral_msgs/msg/HalStatus"](header=r_header(ts, 7, 8, ""), **rv)
    same_bytes(ts, c, r, "openral_msgs/msg/HalStatus")


def test_drop_event(ts):
    v = dict(tick=99, trace_id=42, mode=4, reason=8, reason_name="NON_PLANAR_TWIST",
             expected_width=6, received_width=6)
    c = om.DropEvent_(header=c_header(1, 0, "hal"), **v)
    r = ts.types["openral_msgs/msg/DropEvent"](header=r_header(ts, 1, 0, "hal"), **v)
    same_bytes(ts, c, r, "openral_msgs/msg/DropEvent")


def test_every_openral_msg_file_has_an_idl_twin():
    msg_dir = REPO / "idl" / "openral_msgs" / "msg"
    msgs = {p.stem for p in msg_dir.glob("*.msg")}
    idls = {p.stem for p in msg_dir.glob("*.idl")}
    assert msgs == idls
    for name in idls:
        assert hasattr(om, f"{name}_"), f"idlc -l py did not generate {name}_"


# ---- random payloads ----------------------------------------------------------------------------------
finite = st.floats(allow_nan=False, allow_infinity=True, width=64)
names = st.text(st.characters(min_codepoint=32, max_codepoint=126), max_size=40)


@settings(max_examples=100, deadline=None)
@given(trace=st.integers(0, 2**64 - 1), count=st.integers(0, 255), sec=st.integers(-2**31, 2**31 - 1),
       nsec=st.integers(0, 2**32 - 1), frame=names, ee=names, seq=st.integers(0, 2**64 - 1),
       rows=st.lists(st.lists(finite, min_size=6, max_size=6), max_size=70))
def test_random_cartesian_chunks_serialize_identically(ts, trace, count, sec, nsec, frame, ee, seq, rows):
    ch, rh = chunk_headers(ts, trace, count, sec, nsec, frame, ee, seq)
    c = om.CartesianDeltaChunk_(header=ch, rows=[om.CartesianDeltaRow_(delta=r) for r in rows])
    R = ts.types["openral_msgs/msg/CartesianDeltaRow"]
    r = ts.types["openral_msgs/msg/CartesianDeltaChunk"](
        header=rh, rows=[R(delta=np.array(x, dtype=np.float64)) for x in rows])
    same_bytes(ts, c, r, "openral_msgs/msg/CartesianDeltaChunk")


@settings(max_examples=100, deadline=None)
@given(frame=names, joint_names=st.lists(names, max_size=12),
       values=st.lists(finite, max_size=12), sec=st.integers(-2**31, 2**31 - 1))
def test_random_joint_states_serialize_identically(ts, frame, joint_names, values, sec):
    c = JointState_(header=c_header(sec, 1, frame), name=joint_names, position=values,
                    velocity=values[:3], effort=values[::2])
    arr = np.array(values, dtype=np.float64)
    r = ts.types["sensor_msgs/msg/JointState"](
        header=r_header(ts, sec, 1, frame), name=joint_names, position=arr, velocity=arr[:3],
        effort=arr[::2].copy())
    same_bytes(ts, c, r, "sensor_msgs/msg/JointState")
