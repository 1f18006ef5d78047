"""Reading a node's outputs tick by tick: TickReader, on a HalClient's readers (the env and the
demo read through openral_hal.PolicyLink instead). It only reads: an episode reset is a request
the policy side writes (PolicyLink.send_reset).

Each tick the node publishes joint_states, ee_pose, object_pose (a backend with an object), the
camera images (off the tick thread, stamped with the tick's sim time) and, last, its status.
TickReader takes them from a HalClient's readers (and camera readers it makes), keyed by the
tick's stamp, and waits on the status reader's read condition rather than polling with sleeps:
a lockstep loop spends most of its time in these waits.
"""

from __future__ import annotations

import contextlib
import time


class NodeError(RuntimeError):
    """The node did not do what was asked in time (or exited)."""


class TickReader:
    """What a HalClient's node publishes, per tick: the newest status, and by tick stamp the
    joint_states, ee_pose, object_pose and camera images (the last `keep` ticks: images are
    large). history=True also keeps every status and joint_states, and when each joint_states
    arrived (monotonic ns), for a run's summary, digest and latencies."""

    def __init__(self, client, namespace: str = "/", keep: int = 8, history: bool = False) -> None:
        from cyclonedds.core import WaitSet

        from openral_client.client import arrival_condition

        self.client = client
        self.namespace = namespace
        self.keep = keep
        self.history = history
        self.statuses: list = []                 # history: every status, in arrival order
        self.all_joint_states: dict[int, object] = {}  # history: stamp -> joint_states
        self.arrivals: dict[int, int] = {}       # history: stamp -> when its joint_states arrived
        self.status = None
        self.js: dict[int, object] = {}
        self.ee: dict[int, object] = {}
        self.obj: dict[int, object] = {}
        self.images: dict[str, dict[int, object]] = {}
        self.cameras: list[str] = []
        self.camera_shapes: dict[str, tuple[int, int]] = {}
        self.has_object = False
        self.stale_images = 0
        self._readers = {}
        self._waitset = WaitSet(client.participant)
        self._waitset.attach(arrival_condition(client.status))
        self.recording = False
        self._unrecorded: list = []  # (bag key, sample, stamp) not yet written, while recording

    # --- reading ---------------------------------------------------------------------------
    def drain(self) -> None:
        from openral_client.client import valid
        from openral_client.digest import stamp_ns

        c = self.client
        now = time.monotonic_ns()
        for m in valid(c.joint_states.take(N=256)):
            s = stamp_ns(m)
            self._keep(self.js, s, m, "joint_states")
            if self.history:
                self.all_joint_states[s] = m
                self.arrivals.setdefault(s, now)
        for m in valid(c.ee_pose.take(N=256)):
            self._keep(self.ee, stamp_ns(m), m, "ee_pose")
        for m in valid(c.object_pose.take(N=256)):
            self.has_object = True
            self._keep(self.obj, stamp_ns(m), m, "object_pose")
        for name, reader in self._readers.items():
            for m in valid(reader.take(N=16)):
                self._keep(self.images[name], stamp_ns(m), m, f"camera/{name}")
        for m in valid(c.status.take(N=256)):
            if self.history:
                self.statuses.append(m)
            if self.status is None or m.tick >= self.status.tick:
                if self.recording and (self.status is None or m.tick > self.status.tick):
                    self._unrecorded.append(("status", m, int(m.sim_time_ns)))
                self.status = m

    def _keep(self, store: dict, stamp: int, msg, key: str) -> None:
        if stamp not in store and self.recording:
            self._unrecorded.append((key, msg, stamp))
        store[stamp] = msg
        if len(store) > self.keep:
            for s in sorted(store)[: len(store) - self.keep]:
                del store[s]

    def _wait(self, done, timeout: float, alive, what: str):
        from cyclonedds.util import duration

        end = time.monotonic() + timeout
        while True:
            self.drain()
            got = done()
            if got:
                return got
            if time.monotonic() > end:
                raise NodeError(f"no {what} within {timeout:.1f} s")
            alive()
            self._waitset.wait(duration(milliseconds=2))

    def wait_status(self, predicate, timeout: float, alive):
        return self._wait(lambda: self.status if self.status is not None and predicate(self.status) else None,
                          timeout, alive, "matching status")

    def wait_first_tick(self, timeout: float, alive) -> None:
        """A status and that tick's joint_states and ee_pose; then whether object poses come."""
        self._wait(lambda: self.status is not None and int(self.status.sim_time_ns) in self.js
                   and int(self.status.sim_time_ns) in self.ee, timeout, alive, "first tick from the node")
        stamp = int(self.status.sim_time_ns)
        # The node writes a tick's object pose before its status: one status later, a backend
        # with an object has shown it.
        tick = self.status.tick
        with contextlib.suppress(NodeError):
            self._wait(lambda: self.has_object or (self.status.tick > tick) or None, 0.5, alive, "")
        self.has_object = self.has_object or stamp in self.obj

    def open_cameras(self, cameras, timeout: float, alive) -> None:
        if not cameras:
            return
        try:
            from openral_client.image_msg import ImageBytes_
        except ImportError:  # a build without the camera types publishes no images
            if cameras != "auto":
                raise NodeError(f"cameras {list(cameras)} asked for, but this build has no sensor_msgs/Image "
                                "type") from None
            return
        names = self._discover_cameras() if cameras == "auto" else list(cameras)
        import openral_topics as topics
        from cyclonedds.sub import DataReader
        from cyclonedds.topic import Topic

        from openral_client.client import _qos, arrival_condition, dds_topic

        dp = self.client.participant
        for name in names:
            topic = Topic(dp, dds_topic(self.namespace, topics.camera_topic(topics.CAMERA_IMAGE, name)), ImageBytes_)
            reader = DataReader(dp, topic, qos=_qos(4, ImageBytes_))
            self._readers[name] = reader
            self.images[name] = {}
            self._waitset.attach(arrival_condition(reader))
        if names:
            # The image size, from the first frame of each camera (a lockstep node re-sends its
            # initial state, images included, until the first trace).
            self._wait(lambda: all(self.images[n] for n in names), timeout, alive, f"images from {names}")
            for n in names:
                m = self.images[n][max(self.images[n])]
                self.camera_shapes[n] = (int(m.height), int(m.width))
        self.cameras = names

    def _discover_cameras(self, grace: float = 0.5) -> list[str]:
        """Every camera/<name>/image_raw writer in the node's namespace, from DDS discovery
        (the builtin publication topic): discovery of the node's other writers has happened by
        now (its status reached us), and a short grace lets the rest of its announcements in."""
        import re

        import openral_topics as topics
        from cyclonedds.builtin import BuiltinDataReader, BuiltinTopicDcpsPublication

        from openral_client.client import dds_topic

        before, _, after = topics.CAMERA_IMAGE.partition("{camera}")
        pattern = re.compile(re.escape(dds_topic(self.namespace, before)) + r"([^/]+)" + re.escape(after) + "$")
        reader = BuiltinDataReader(self.client.participant, BuiltinTopicDcpsPublication)
        found: set[str] = set()
        end = time.monotonic() + grace
        while time.monotonic() < end:
            for sample in reader.take(N=256):
                m = pattern.match(getattr(sample, "topic_name", "") or "")
                if m:
                    found.add(m.group(1))
            time.sleep(0.02)
        return sorted(found)

    def tick(self, stamp: int, timeout: float, alive, exact_images: bool):
        """(joint_states, ee_pose, object_pose or None, {camera: H x W x 3}) of the tick at `stamp`.
        Images: that tick's frame; a real-time node may skip rendering one (counted by the
        node), so there the newest frame at or before `stamp` is taken after one short wait."""
        from openral_client.observation import image_array

        self._wait(lambda: stamp in self.js and stamp in self.ee and (not self.has_object or stamp in self.obj),
                   timeout, alive, f"state of the tick at {stamp} ns")
        images = {}
        for name in self.cameras:
            frames = self.images[name]
            try:
                self._wait(lambda f=frames: stamp in f, timeout if exact_images else 0.05, alive,
                           f"{name} image of the tick at {stamp} ns")
                msg = frames[stamp]
            except NodeError:
                older = [s for s in frames if s <= stamp]
                if not older:
                    raise
                self.stale_images += 1
                msg = frames[max(older)]
            images[name] = image_array(msg)
        return self.js[stamp], self.ee[stamp], self.obj.get(stamp), images

    def forget_before(self, stamp: int) -> None:
        """What a bag gets next: the samples from the tick at `stamp` on (those already read
        too: a lockstep node re-sends its initial state, and each tick goes in once)."""
        self.drain()
        if not self.recording:
            return
        stores = [("joint_states", self.js), ("ee_pose", self.ee), ("object_pose", self.obj),
                  *((f"camera/{n}", f) for n, f in self.images.items())]
        self._unrecorded = [(key, m, s) for key, store in stores for s, m in sorted(store.items()) if s >= stamp]
        if self.status is not None and self.status.sim_time_ns >= stamp:
            self._unrecorded.append(("status", self.status, int(self.status.sim_time_ns)))

    def record(self, recorder, up_to: int) -> None:
        """Write every sample not yet in the bag, up to the tick at `up_to`, once each."""
        keep = []
        for key, m, s in self._unrecorded:
            if s > up_to:
                keep.append((key, m, s))
            elif key.startswith("camera/"):
                recorder.write_image(key.split("/", 1)[1], m, s)
            else:
                recorder.write(key, m, s)
        self._unrecorded = keep
