"""Write what the node publishes as a ROS 2 bag (rosbag2, sqlite3 or MCAP storage) that any
ROS 2 tool — or the `rosbags` library — reads back.

The CDR bytes are the Cyclone DDS serialization of the received samples; rosbag2 stores
exactly that (4-byte encapsulation header + XCDR1 body), so nothing is re-encoded by hand.
"""

from __future__ import annotations

from pathlib import Path

from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from openral_client.process import DATA

TOPICS = {
    "joint_states": ("/joint_states", "sensor_msgs/msg/JointState"),
    "status": ("/openral/hal/status", "openral_msgs/msg/HalStatus"),
    "ee_pose": ("/openral/hal/ee_pose", "geometry_msgs/msg/PoseStamped"),
    "object_pose": ("/openral/hal/object_pose", "geometry_msgs/msg/PoseStamped"),
    # What the policy sent (the typed chunks), so demo/replay_bag.py can send it again.
    "joint_position": ("/openral/safe_action/joint_position", "openral_msgs/msg/JointPositionChunk"),
    "cartesian_delta": ("/openral/safe_action/cartesian_delta", "openral_msgs/msg/CartesianDeltaChunk"),
    "gripper_position": ("/openral/safe_action/gripper_position", "openral_msgs/msg/GripperPositionChunk"),
    "body_twist": ("/openral/safe_action/body_twist", "openral_msgs/msg/BodyTwistChunk"),
}
CHUNK_KEYS = {f"rt{TOPICS[k][0]}": k for k in ("joint_position", "cartesian_delta", "gripper_position", "body_twist")}


def typestore():
    """ROS 2 Humble definitions plus our openral_msgs, from the shipped .msg files."""
    store = get_typestore(Stores.ROS2_HUMBLE)
    defs = {}
    for f in sorted((DATA / "idl" / "openral_msgs" / "msg").glob("*.msg")):
        defs.update(get_types_from_msg(f.read_text(), f"openral_msgs/msg/{f.stem}"))
    store.register(defs)
    return store


class BagRecorder:
    def __init__(self, path: Path, storage: str = "sqlite3") -> None:
        plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
        self._writer = Writer(path, version=8, storage_plugin=plugin)
        self._writer.open()
        store = typestore()
        self._connections = {
            key: self._writer.add_connection(topic, msgtype, typestore=store)
            for key, (topic, msgtype) in TOPICS.items()
        }
        self.counts = {key: 0 for key in TOPICS}
        self._store = store

    def write_image(self, camera: str, sample, stamp_ns: int) -> None:
        """A sensor_msgs/Image of camera `camera` (its topic /camera/<camera>/image_raw, added on
        first use)."""
        key = f"camera/{camera}"
        if key not in self._connections:
            self._connections[key] = self._writer.add_connection(
                f"/camera/{camera}/image_raw", "sensor_msgs/msg/Image", typestore=self._store)
            self.counts[key] = 0
        self.write(key, sample, stamp_ns)

    def write_cdr(self, key: str, cdr: bytes, stamp_ns: int) -> None:
        """A sample as the CDR bytes it travelled in (openral_hal.PolicyLink's recording), under
        a key of TOPICS or camera/<name>."""
        if key.startswith("camera/") and key not in self._connections:
            self._connections[key] = self._writer.add_connection(
                f"/{key}/image_raw", "sensor_msgs/msg/Image", typestore=self._store)
            self.counts[key] = 0
        self._writer.write(self._connections[key], stamp_ns, cdr)
        self.counts[key] += 1

    def write(self, key: str, sample, stamp_ns: int) -> None:
        self._writer.write(self._connections[key], stamp_ns, bytes(sample.serialize()))
        self.counts[key] += 1

    def write_chunk(self, dds_topic: str, sample, stamp_ns: int) -> None:
        """A chunk the policy wrote on `dds_topic` (rt[/<namespace>]/openral/safe_action/...;
        the bag keeps the node-relative name, as it does for the outputs)."""
        key = CHUNK_KEYS.get(dds_topic)
        if key is None:
            key = next(k for t, k in CHUNK_KEYS.items() if dds_topic.endswith(t[2:]))
        self.write(key, sample, stamp_ns)

    def close(self) -> None:
        self._writer.close()
