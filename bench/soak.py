"""Soak: does the node's memory stay flat under the full load, for as long as you let it run?

The full load: a real-time MuJoCo node at 100 Hz with node.yaml's cameras, a
policy sending a three-chunk trace (CARTESIAN_DELTA, GRIPPER_POSITION, BODY_TWIST; 5 rows each,
zero-mean motions, so the robot stays near home for hours) at 20 Hz, and a subscriber of one
camera (openral_client.cameras.CameraReader on the Python cyclonedds binding: the same node code
path as an rclpy subscriber, a remote reliable reader of camera/<name>/image_raw and
camera_info), taking frames as they arrive. The node runs under tests/cpp/tools/live_heap.c
(LD_PRELOAD), so the live heap (bytes in malloc blocks) is sampled beside RSS
(/proc/<pid>/status VmRSS): a leak grows both, fragmentation grows RSS alone.

Printed at the end, fitted by least squares over the samples after --warmup: the RSS slope and
the live-heap slope [MiB/h], RSS and live heap at the end of the warm-up and at the end, the
node's conservation (received = applied + pending + sum dropped), overruns, missed ticks,
frames/s the node rendered per camera and the subscriber received over the window, and one JSON
line with all of it (--json also writes it to a file).

Reproduce: .venv/bin/python bench/soak.py --duration 3720   (not CI)
"""

from __future__ import annotations

import argparse
import json
import math
import mmap
import os
import struct
import sys
import tempfile
import threading
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
os.environ.setdefault("CYCLONEDDS_URI", (REPO / "config" / "cyclonedds-loopback.xml").as_uri())

from cyclonedds.core import WaitSet  # noqa: E402
from cyclonedds.util import duration  # noqa: E402
from openral_client import process  # noqa: E402
from openral_client.cameras import CameraReader  # noqa: E402
from openral_client.client import HalClient, conserved, take_all, valid  # noqa: E402

MIB = 1024.0 * 1024.0
LIVE_HEAP = struct.Struct("<qqQQQq")  # tests/cpp/tools/live_heap.h: bytes, blocks, allocations, frees, pid, small


def rss_bytes(pid: int) -> int:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) * 1024
    raise RuntimeError(f"no VmRSS for {pid}")


def slope_per_hour(samples: list[tuple[float, float]]) -> float:
    """Least-squares slope of (t [s], value [bytes]) in MiB/h."""
    n = len(samples)
    if n < 2:
        return math.nan
    mt = sum(t for t, _ in samples) / n
    mv = sum(v for _, v in samples) / n
    var = sum((t - mt) ** 2 for t, _ in samples)
    cov = sum((t - mt) * (v - mv) for t, v in samples)
    return cov / var * 3600.0 / MIB if var > 0 else math.nan


class LiveHeap:
    """The counter file live_heap.so fills in the node's process."""

    def __init__(self, path: Path) -> None:
        path.write_bytes(b"\0" * LIVE_HEAP.size)
        self.path = path
        self._f = path.open("r+b")
        self._m = mmap.mmap(self._f.fileno(), LIVE_HEAP.size)

    def read(self) -> dict:
        b, blocks, allocs, frees, pid, small = LIVE_HEAP.unpack(self._m[:LIVE_HEAP.size])
        return {"bytes": b, "blocks": blocks, "allocations": allocs, "frees": frees, "pid": pid, "small": small}


class Policy(threading.Thread):
    """A trace of three 5-row chunks every 1/hz s on its own participant; takes the node's
    outputs as a policy does (keeping only the last status)."""

    def __init__(self, domain: int, hz: float, stop: threading.Event) -> None:
        super().__init__(daemon=True)
        self.client = HalClient(domain)
        self.hz, self.stop, self.sent, self.last_status = hz, stop, 0, None
        self.error: BaseException | None = None

    def run(self) -> None:
        try:
            self.client.wait_matched()
            period = 1.0 / self.hz
            next_t = time.monotonic()
            trace = 0
            while not self.stop.is_set():
                trace += 1
                s = math.sin(trace * period * 2 * math.pi / 8.0)  # 8 s cycles, zero mean
                self.client.send_trace(trace, cartesian=[[0.1 * s, 0, 0, 0, 0, 0]] * 5,
                                       gripper=[0.04 + 0.03 * s] * 5, body_twist=[[0.05 * s, 0, 0, 0, 0, 0.1 * s]] * 5)
                self.sent += 3
                for name in ("joint_states", "drops", "ee_pose", "object_pose"):
                    take_all(getattr(self.client, name))
                statuses = valid(take_all(self.client.status))
                if statuses:
                    self.last_status = statuses[-1]
                next_t += period
                time.sleep(max(0.0, next_t - time.monotonic()))
        except BaseException as e:  # noqa: BLE001 -- reported by the main thread
            self.error = e


class Subscriber(threading.Thread):
    """One camera's frames, taken as they arrive and counted (not kept)."""

    def __init__(self, participant, camera: str, stop: threading.Event) -> None:
        super().__init__(daemon=True)
        self.reader = CameraReader(participant, camera)
        self.waitset = WaitSet(participant)
        self.reader.attach(self.waitset)
        self.stop, self.frames = stop, 0

    def run(self) -> None:
        while not self.stop.is_set():
            self.waitset.wait(duration(milliseconds=100))
            self.frames += self.reader.poll()
            self.reader.frames.images.clear()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, required=True, help="seconds of load, warm-up included")
    ap.add_argument("--warmup", type=float, default=60.0, help="seconds left out of the fit")
    ap.add_argument("--sample", type=float, default=5.0, help="seconds between samples")
    ap.add_argument("--rate", type=int, default=100, help="node tick rate [Hz]")
    ap.add_argument("--backend", default="mujoco", choices=("mujoco", "twin"))
    ap.add_argument("--cameras", default=None, help="--cameras for the node (default: node.yaml's)")
    ap.add_argument("--policy-hz", type=float, default=20.0, help="traces/s (0: no policy)")
    ap.add_argument("--camera", default="robot0_eye_in_hand", help="the subscribed camera ('' = none)")
    ap.add_argument("--domain", type=int, default=None)
    ap.add_argument("--build-dir", default=None)
    ap.add_argument("--json", default=None, help="also write the result line here")
    ap.add_argument("--trace", default=None, help="write every sample (t, rss, live bytes) here as JSON lines")
    args = ap.parse_args()

    build = Path(args.build_dir) if args.build_dir else process.default_build_dir()
    preload = build / "tests" / "cpp" / "tools" / "live_heap.so"
    if not preload.exists():
        sys.exit(f"{preload} is not built (cmake --build {build} --target openral_live_heap)")
    domain = args.domain if args.domain is not None else process.fresh_domain()
    tmp = Path(tempfile.mkdtemp(prefix="openral-soak-"))
    heap = LiveHeap(tmp / "live_heap")
    env = process.loopback_env(LD_PRELOAD=str(preload), OPENRAL_LIVE_HEAP_FILE=str(heap.path))
    node_args = ["--backend", args.backend, "--rate", str(args.rate)]
    log = (tmp / "node.log").open("w")
    proc = process.start_node(build, domain, *node_args, env=env, stdout=log, cameras=args.cameras)
    stop = threading.Event()
    samples: list[dict] = []
    statuses: list = []
    trace_file = Path(args.trace).open("w") if args.trace else None
    try:
        policy = Policy(domain, args.policy_hz, stop) if args.policy_hz > 0 else None
        probe = policy.client if policy else HalClient(domain)
        sub = Subscriber(probe.participant, args.camera, stop) if args.camera else None
        for t in (policy, sub):
            if t:
                t.start()
        t0 = time.monotonic()
        while (now := time.monotonic() - t0) < args.duration:
            if proc.poll() is not None:
                raise RuntimeError(f"the node exited with {proc.returncode}; log {tmp / 'node.log'}")
            if policy and policy.error:
                raise policy.error
            if not policy:
                got = valid(take_all(probe.status))
                if got:
                    statuses.append(got[-1])
            status = policy.last_status if policy else (statuses[-1] if statuses else None)
            h = heap.read()
            s = {"t": now, "rss": rss_bytes(proc.pid), "live": h["bytes"], "small": h["small"], "blocks": h["blocks"],
                 "frames_received": sub.frames if sub else 0,
                 "tick": status.tick if status else 0,
                 "rendered": list(status.frames_rendered) if status else []}
            samples.append(s)
            if trace_file:
                trace_file.write(json.dumps(s) + "\n")
                trace_file.flush()
            time.sleep(args.sample)
        final = policy.last_status if policy else (statuses[-1] if statuses else None)
    finally:
        stop.set()
        process.stop_node(proc, timeout=10)
        log.close()

    if heap.read()["pid"] != proc.pid:
        sys.exit("live_heap.so never counted the node (LD_PRELOAD not applied?)")
    window = [s for s in samples if s["t"] >= args.warmup]
    if len(window) < 3 or final is None:
        sys.exit("too short: fewer than 3 samples after the warm-up, or no status")
    first, last = window[0], window[-1]
    span = last["t"] - first["t"]
    result = {
        "duration_s": round(args.duration), "warmup_s": args.warmup, "rate_hz": args.rate, "backend": args.backend,
        "policy_hz": args.policy_hz, "camera": args.camera, "samples": len(window),
        "rss_slope_mib_per_h": round(slope_per_hour([(s["t"], s["rss"]) for s in window]), 4),
        "live_slope_mib_per_h": round(slope_per_hour([(s["t"], s["live"]) for s in window]), 4),
        "rss_after_warmup_mib": round(first["rss"] / MIB, 2), "rss_end_mib": round(last["rss"] / MIB, 2),
        "live_after_warmup_bytes": first["live"], "live_end_bytes": last["live"],
        "live_growth_bytes": last["live"] - first["live"], "small_growth_bytes": last["small"] - first["small"],
        "live_blocks_after_warmup": first["blocks"], "live_blocks_end": last["blocks"],
        "ticks": int(final.tick), "overruns": int(final.overruns), "missed_ticks": int(final.missed_ticks),
        "received": int(final.received), "applied": int(final.applied), "pending": int(final.pending),
        "dropped": int(sum(final.dropped)), "conserved": conserved(final),
        "sent": policy.sent if policy else 0,
        "rendered_fps": [round((b - a) / span, 2) for a, b in zip(first["rendered"], last["rendered"])],
        "received_fps": round((last["frames_received"] - first["frames_received"]) / span, 2),
        "command": " ".join([sys.executable, *sys.argv]),
    }
    print(f"soak: {args.duration:.0f} s, {args.backend} at {args.rate} Hz, policy {args.policy_hz:g} Hz, "
          f"subscriber of {args.camera or 'no camera'}; fitted over {span:.0f} s after {args.warmup:.0f} s warm-up")
    print(f"  RSS        {result['rss_after_warmup_mib']:.2f} -> {result['rss_end_mib']:.2f} MiB, "
          f"slope {result['rss_slope_mib_per_h']:+.3f} MiB/h (goal <= 0.1)")
    print(f"  live heap  {first['live']} -> {last['live']} bytes ({result['live_growth_bytes']:+d}), "
          f"slope {result['live_slope_mib_per_h']:+.4f} MiB/h; in blocks < 4 KiB {result['small_growth_bytes']:+d}; "
          f"blocks {first['blocks']} -> {last['blocks']}")
    print(f"  chunks     sent {result['sent']}, received {result['received']}, applied {result['applied']}, "
          f"pending {result['pending']}, dropped {result['dropped']}, conservation "
          f"{'ok' if result['conserved'] else 'BROKEN'}")
    print(f"  ticks {result['ticks']}, overruns {result['overruns']}, missed {result['missed_ticks']}; "
          f"frames/s rendered {result['rendered_fps']}, received {result['received_fps']}")
    print(f"  reproduce: {result['command']}")
    print(json.dumps(result))
    if args.json:
        Path(args.json).write_text(json.dumps(result) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
