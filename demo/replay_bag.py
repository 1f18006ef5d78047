"""Replay a recorded bag's action chunks to a lockstep HAL node; check the trajectory digest.

The contract: the same traces give bit-identical joint_states. This tool reads the typed
chunks a policy sent (topics /openral/safe_action/*, as `pick_demo.py --record` writes them,
or a bag from a robot or another sim with the same types), starts a lockstep node with the
bag's backend and rate, sends the traces one at a time in trace order (the next when the
node has applied the previous one, as the closed loop did), and compares the SHA-256 of the
joint_states it gets back with that of the joint_states recorded in the bag.

  .venv/bin/python demo/replay_bag.py out/pick.bag        # exit 0: digests match, 1: they differ
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import time
from collections import defaultdict
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
os.environ.setdefault("CYCLONEDDS_URI", (REPO / "config" / "cyclonedds-loopback.xml").as_uri())

from openral_client import process  # noqa: E402
from openral_client.client import HalClient  # noqa: E402
from openral_client.digest import stamp_ns, trajectory_digest  # noqa: E402
from openral_msgs.msg.dds_ import (  # noqa: E402
    BodyTwistChunk_,
    CartesianDeltaChunk_,
    GripperPositionChunk_,
    HalStatus_,
    JointPositionChunk_,
)
from rosbags.rosbag2 import Reader  # noqa: E402
from sensor_msgs.msg.dds_ import JointState_  # noqa: E402

CHUNK_TYPES = {
    "/openral/safe_action/joint_position": ("joint_position", JointPositionChunk_),
    "/openral/safe_action/cartesian_delta": ("cartesian_delta", CartesianDeltaChunk_),
    "/openral/safe_action/gripper_position": ("gripper_position", GripperPositionChunk_),
    "/openral/safe_action/body_twist": ("body_twist", BodyTwistChunk_),
}


def read_bag(path: Path):
    """@return (traces: trace id -> [(writer attribute, sample)] in recorded order,
    recorded joint_states, first status) — rosbag2 stores the CDR bytes Cyclone produced."""
    traces, joint_states, status = defaultdict(list), [], None
    with Reader(path) as reader:
        for conn, _, raw in reader.messages():
            if conn.topic in CHUNK_TYPES:
                attr, kind = CHUNK_TYPES[conn.topic]
                sample = kind.deserialize(raw)
                traces[sample.header.trace_id].append((attr, sample))
            elif conn.topic == "/joint_states":
                joint_states.append(JointState_.deserialize(raw))
            elif conn.topic == "/openral/hal/status" and status is None:
                status = HalStatus_.deserialize(raw)
    return dict(sorted(traces.items())), joint_states, status


def replay(traces, client: HalClient, timeout: float = 10.0) -> list:
    """Send each trace once the node has applied the previous one. @return joint_states seen."""
    def wait(predicate, what):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            client.poll()
            if predicate():
                return
            time.sleep(0.0002)
        raise TimeoutError(f"replay: {what} within {timeout} s")

    js, st = client.received["joint_states"].samples, client.received["status"].samples
    wait(lambda: js, "no state from the node")
    for trace, chunks in traces.items():
        for attr, sample in chunks:
            getattr(client, attr).write(sample)
        wait(lambda trace=trace: st and st[-1].last_applied_trace_id >= trace and stamp_ns(js[-1]) == st[-1].sim_time_ns,
             f"trace {trace} not applied")
    return js


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bag", type=Path)
    ap.add_argument("--build", default=os.environ.get("OPENRAL_BUILD_DIR", str(REPO / "build")))
    ap.add_argument("--domain", type=int, default=int(os.environ.get("OPENRAL_DEMO_DOMAIN", "43")))
    args = ap.parse_args()

    traces, recorded, status = read_bag(args.bag)
    if not traces or not recorded or status is None:
        sys.exit(f"replay_bag: {args.bag} holds no chunks, joint_states or status to replay against")
    rate = 1e9 / status.period_ns
    exe = Path(args.build) / "hal_node" / "panda_mobile_hal"
    node = process.start_node(None, None, "--lockstep", "--lockstep-wait", "1.0", "--backend", status.backend,
                              "--rate", f"{rate:g}", "--domain", str(args.domain), exe=exe, env=dict(os.environ))
    print(f"[replay] {len(traces)} traces from {args.bag}; starting {' '.join(node.args[1:])}", flush=True)
    try:
        client = HalClient(args.domain)
        client.wait_matched(timeout=15)
        t0 = time.monotonic()
        got = replay(traces, client)
        wall = time.monotonic() - t0
    finally:
        node.send_signal(signal.SIGTERM)
        log, _ = node.communicate(timeout=10)
    until = max(stamp_ns(m) for m in recorded)
    want, n_want = trajectory_digest(recorded, until)
    have, n_have = trajectory_digest(got, until)
    print(f"[replay] recorded  sha256 {want} over {n_want} ticks")
    print(f"[replay] replayed  sha256 {have} over {n_have} ticks ({n_have / wall:.0f} ticks/s)")
    match = want == have
    print(f"REPLAY: {'MATCH' if match else 'MISMATCH'} - the bag's traces {'reproduce' if match else 'do not reproduce'} "
          "its joint_states bit for bit")
    if not match:
        print(log[-2000:])
    return 0 if match else 1


if __name__ == "__main__":
    sys.exit(main())
