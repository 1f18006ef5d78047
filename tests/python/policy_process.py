"""A policy as a separate process, for fault tests over the wire (SIGKILL, restart, floods).

    python policy_process.py DOMAIN --first 1 --count 100 --rate 50 [--hang-mid-trace] [--linger S]

Sends traces first..first+count-1, each a cartesian-delta and a body-twist chunk (vx = --vx),
one trace every 1/rate s (rate 0: as fast as DDS takes them). Prints `sent <chunks> <trace>` after
every trace, flushed, so the test knows what the writer itself sent; a write that DDS refuses
(back-pressure timeout) is retried, never counted twice. --hang-mid-trace: after the last trace,
send the first chunk of one more trace and sleep until killed. Exits cleanly (participant deleted)
after --linger seconds.
"""

from __future__ import annotations

import argparse
import sys
import time

from cyclonedds.core import DDSException  # noqa: E402
from cyclonedds.util import duration  # noqa: E402
from openral_client.client import HalClient  # noqa: E402
from openral_msgs.msg.dds_ import BodyTwistChunk_, BodyTwistRow_, CartesianDeltaChunk_, CartesianDeltaRow_  # noqa: E402


def write(client: HalClient, writer, sample) -> None:
    client.numbered(writer, sample)  # once: a retried write keeps its seq
    while True:
        try:
            writer.write(sample)
            return
        except DDSException as e:  # the node's KEEP_ALL readers pushed back: try again
            if e.code != DDSException.DDS_RETCODE_TIMEOUT:
                raise


def main() -> int:
    p = argparse.ArgumentParser()
    p.add_argument("domain", type=int)
    p.add_argument("--first", type=int, default=1)
    p.add_argument("--count", type=int, default=100)
    p.add_argument("--rate", type=float, default=50.0)
    p.add_argument("--vx", type=float, default=0.2)
    p.add_argument("--hang-mid-trace", action="store_true")
    p.add_argument("--linger", type=float, default=0.5)
    p.add_argument("--depth", type=int, default=16)
    p.add_argument("--unsequenced", action="store_true", help="header.seq 0, as a hand-written rclpy publisher")
    a = p.parse_args()

    client = HalClient(a.domain, depth=a.depth, history=1, sequenced=not a.unsequenced)
    client.wait_matched(timeout=30.0)
    print("matched", flush=True)
    sent = 0
    period = 1.0 / a.rate if a.rate > 0 else 0.0
    next_at = time.monotonic()
    for trace in range(a.first, a.first + a.count):
        h = client.header(trace, 2, frame_id="base_link", ee_name="panda_hand")
        write(client, client.cartesian_delta,
              CartesianDeltaChunk_(header=h, rows=[CartesianDeltaRow_(delta=[0.05, 0, 0, 0, 0, 0])]))
        write(client, client.body_twist, BodyTwistChunk_(header=h, rows=[BodyTwistRow_(twist=[a.vx, 0, 0, 0, 0, 0])]))
        sent += 2
        if period:
            print(f"sent {sent} {trace}", flush=True)
            next_at += period
            time.sleep(max(0.0, next_at - time.monotonic()))
    print(f"sent {sent} {a.first + a.count - 1}", flush=True)
    if a.hang_mid_trace:
        trace = a.first + a.count
        h = client.header(trace, 2, frame_id="base_link", ee_name="panda_hand")
        write(client, client.cartesian_delta,
              CartesianDeltaChunk_(header=h, rows=[CartesianDeltaRow_(delta=[0.05, 0, 0, 0, 0, 0])]))
        print(f"hanging {sent + 1} {trace}", flush=True)
        while True:
            time.sleep(1.0)
    # What the writer sent must reach the node before the participant goes (a deleted writer
    # discards what its reader has not acknowledged yet).
    for w in (client.cartesian_delta, client.body_twist):
        w.wait_for_acks(duration(seconds=60))
    time.sleep(a.linger)
    client.close()
    print("closed", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
