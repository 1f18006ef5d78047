"""One DDS peer process for the security tests: the demo's HalClient under whatever ROS_SECURITY_*
variables this process was started with. It tries to match the node, optionally drives the base
by cmd_vel and/or sends traces for a while, reads what the node publishes, and prints one JSON
line: which writers its permissions refused, whether the allowed ones matched, how many
joint_states it saw, base_x seen first/last/max and the last status counters.

  python secure_peer.py --domain N [--enclave /policy] [--cmd-vel VX] [--traces VX] [--seconds S]
                        [--cameras NAME,NAME]   (also count the frames of these cameras)
"""

from __future__ import annotations

import argparse
import json
import time

from openral_client.client import HalClient  # noqa: E402

BASE_X = 0  # joint order: base_x, base_y, base_yaw, panda_joint1..7, panda_gripper


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--enclave", default="/policy")
    ap.add_argument("--match-timeout", type=float, default=8.0)
    ap.add_argument("--cmd-vel", type=float, default=None, help="send cmd_vel linear.x [m/s] at 20 Hz")
    ap.add_argument("--traces", type=float, default=None, help="send body-twist traces vx [m/s] at 20 Hz")
    ap.add_argument("--seconds", type=float, default=2.0)
    ap.add_argument("--cameras", default="", help="comma list: read these cameras' images")
    args = ap.parse_args()

    client = HalClient(args.domain, enclave=args.enclave)
    from openral_client.cameras import CameraReader

    cameras = [CameraReader(client.participant, n) for n in args.cameras.split(",") if n]
    matched = True
    try:
        client.wait_matched(timeout=args.match_timeout)
    except TimeoutError:
        matched = False
    base_x = []
    end = time.monotonic() + args.seconds
    trace = 0
    while time.monotonic() < end:
        if args.cmd_vel is not None and client.cmd_vel is not None:
            client.send_cmd_vel(vx=args.cmd_vel)
        if args.traces is not None and client.body_twist is not None:
            trace += 1
            client.send_trace(trace, body_twist=[[args.traces, 0, 0, 0, 0, 0]] * 4)
        for js in client.poll()["joint_states"]:
            base_x.append(js.position[BASE_X])
        for c in cameras:
            c.poll()
        time.sleep(0.05)
    status = client.latest_status()
    print(json.dumps({
        "refused": sorted(client.refused),
        "matched": matched,
        "joint_states": len(client.received["joint_states"].samples),
        "base_x_first": base_x[0] if base_x else None,
        "base_x_last": base_x[-1] if base_x else None,
        "base_x_max_abs": max((abs(x) for x in base_x), default=None),
        "traces_sent": trace,
        "frames": {c.name: len(c.frames.images) for c in cameras},
        "status": None if status is None else {
            "received": int(status.received), "applied": int(status.applied),
            "cmd_vel_received": int(status.cmd_vel_received)},
    }), flush=True)


if __name__ == "__main__":
    main()
