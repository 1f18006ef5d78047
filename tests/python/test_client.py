"""HalClient's helpers that do not need a node, over a real Cyclone participant."""

from __future__ import annotations

import time

from builtin_interfaces.msg.dds_ import Time_
from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration
from openral_client.client import take_all
from std_msgs.msg.dds_ import Header_


def test_take_all_takes_more_than_a_chunk_in_order_then_nothing(dds_domain):
    dp = DomainParticipant(dds_domain)
    topic = Topic(dp, f"test_client_take_all_{time.monotonic_ns()}", Header_)
    qos = Qos(Policy.Reliability.Reliable(0), Policy.History.KeepAll)
    reader, writer = DataReader(dp, topic, qos=qos), DataWriter(dp, topic, qos=qos)
    sent = [Header_(stamp=Time_(sec=i, nanosec=0), frame_id=f"sample {i}") for i in range(600)]  # chunks of 256: 256, 256, 88
    for s in sent:
        writer.write(s)
    assert writer.wait_for_acks(duration(seconds=5))  # every sample is in the reader's cache now
    got = take_all(reader, chunk=256)
    assert [g.frame_id for g in got] == [s.frame_id for s in sent]
    assert take_all(reader, chunk=256) == []
    writer.write(Header_(stamp=Time_(sec=0, nanosec=0), frame_id="one more"))
    assert [g.frame_id for g in take_all(reader)] == ["one more"]
