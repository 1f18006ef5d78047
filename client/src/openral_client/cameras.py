"""Readers of the node's cameras: camera/<name>/image_raw (rgb8), camera_info and, for a camera
with depth, depth/image_raw (32FC1, metres), under the node's namespace.

Each image's header stamp is the sim time of the tick whose state it shows: the same stamp as
that tick's joint_states, so an observation pairs them by stamp.
"""

from __future__ import annotations

import hashlib
import struct
from dataclasses import dataclass, field

import numpy as np
import openral_topics as topics  # idl/topics.json's camera_outputs
from cyclonedds.core import Policy, Qos, WaitSet
from cyclonedds.domain import DomainParticipant
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration
from openral_type_hashes import user_data  # build-time RIHS01 hashes (idl/cmake/rihs01.py)
from sensor_msgs.msg.dds_ import CameraInfo_

from openral_client.client import arrival_condition, dds_topic, take_all
from openral_client.digest import stamp_ns
from openral_client.image_msg import ImageBytes_
from openral_client.observation import image_array


@dataclass
class CameraFrames:
    """What one camera's readers took so far, by stamp (a re-sent frame counts once)."""

    images: dict[int, ImageBytes_] = field(default_factory=dict)
    depth: dict[int, ImageBytes_] = field(default_factory=dict)
    info: CameraInfo_ | None = None


class CameraReader:
    """Readers for one camera of a node; poll() moves what arrived into `frames`."""

    def __init__(self, participant: DomainParticipant, name: str, namespace: str = "/",
                 depth: bool = False, history: int = 64) -> None:
        self.name = name

        def reader(pattern: str, kind):
            qos = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)), Policy.History.KeepLast(history),
                      Policy.Userdata(user_data(kind.__idl_typename__)))
            topic = Topic(participant, dds_topic(namespace, topics.camera_topic(pattern, name)), kind)
            return DataReader(participant, topic, qos=qos)

        self._image = reader(topics.CAMERA_IMAGE, ImageBytes_)
        self._info = reader(topics.CAMERA_INFO, CameraInfo_)
        self._depth = reader(topics.CAMERA_DEPTH, ImageBytes_) if depth else None
        self.frames = CameraFrames()

    def attach(self, waitset: WaitSet) -> None:
        """Wake `waitset` when a frame (image or depth) arrives: a consumer that takes frames as
        they come, instead of on a clock of its own, runs just after the node has written them."""
        for r in (self._image, self._depth):
            if r is not None:
                waitset.attach(arrival_condition(r))

    def poll(self) -> int:
        """@return how many new image stamps arrived."""
        before = len(self.frames.images)
        for m in take_all(self._image):
            if isinstance(m, ImageBytes_):
                self.frames.images.setdefault(stamp_ns(m), m)
        for m in take_all(self._info):
            if isinstance(m, CameraInfo_):
                self.frames.info = m
        if self._depth is not None:
            for m in take_all(self._depth):
                if isinstance(m, ImageBytes_):
                    self.frames.depth.setdefault(stamp_ns(m), m)
        return len(self.frames.images) - before

    def image_at(self, stamp: int) -> np.ndarray | None:
        self.poll()
        m = self.frames.images.get(stamp)
        return None if m is None else image_array(m)


def image_digest(frames: dict[int, ImageBytes_]) -> str:
    """SHA-256 over the images in stamp order: the stamp as int64 ns, then the pixel bytes."""
    h = hashlib.sha256()
    for s in sorted(frames):
        h.update(struct.pack("<q", s))
        h.update(bytes(frames[s].data))
    return h.hexdigest()
