"""Soak: does the node's memory stay flat under the full load, for as long as you let it run?

The full load: a real-time MuJoCo node at 100 Hz with node.yaml's cameras, a
policy sending a three-chunk trace (CARTESIAN_DELTA, GRIPPER_POSITION, BODY_TWIST; 5 rows each,
zero-mean motions, so the robot stays near home for hours) at 20 Hz, and a subscriber of one
camera, taking frames as they arrive. Both go through one openral_hal.PolicyLink (the one
transport, docs/policy.md): its send writes the trace, its listeners take every output (status,
joint_states, poses, drops) and, after open_cameras, the camera's image_raw (a remote reliable
reader: the node's code path for any subscriber). The node runs under tests/cpp/tools/live_heap.c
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

import numpy as np

REPO = Path(__file__).resolve().parents[1]
os.environ.setdefault("CYCLONEDDS_URI", (REPO / "config" / "cyclonedds-loopback.xml").as_uri())

import openral_hal  # noqa: E402
from openral_client import process  # noqa: E402
from openral_client.env import ROBOT_YAML  # noqa: E402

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


def open_link(domain: int) -> openral_hal.PolicyLink:
    """The bench's one link, in the default layout (adr_panda_mobile: base vx vy wz, arm OSC
    delta, gripper opening [m]); history off, so it keeps only the last few ticks of each output,
    as a policy does."""
    return openral_hal.PolicyLink(domain, robot_yaml=str(ROBOT_YAML))


class Policy(threading.Thread):
    """A trace of three 5-row chunks (body twist, Cartesian delta, gripper) every 1/hz s."""

    ROWS = 5
    CHUNKS = 3  # the default layout's three sources, one chunk each per trace

    def __init__(self, link: openral_hal.PolicyLink, hz: float, stop: threading.Event) -> None:
        super().__init__(daemon=True)
        self.link, self.hz, self.stop, self.sent = link, hz, stop, 0
        self.error: BaseException | None = None

    def run(self) -> None:
        try:
            if not self.link.wait_matched(10.0):
                raise TimeoutError("the link's chunk writers matched no node within 10 s")
            period = 1.0 / self.hz
            next_t = time.monotonic()
            trace = 0
            while not self.stop.is_set():
                trace += 1
                s = math.sin(trace * period * 2 * math.pi / 8.0)  # 8 s cycles, zero mean
                row = [0.05 * s, 0.0, 0.1 * s, 0.1 * s, 0.0, 0.0, 0.0, 0.0, 0.0, 0.04 + 0.03 * s]
                self.link.send(np.tile(row, (self.ROWS, 1)), trace)
                self.sent += self.CHUNKS
                next_t += period
                time.sleep(max(0.0, next_t - time.monotonic()))
        except BaseException as e:  # noqa: BLE001 -- reported by the main thread
            self.error = e


def frames_taken(link: openral_hal.PolicyLink) -> int:
    """Frames the link took of its open camera (0 without one)."""
    return int(sum(link.frames_received))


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
    policy = None
    trace_file = Path(args.trace).open("w") if args.trace else None
    link = None
    try:
        link = open_link(domain)
        if args.camera:
            link.open_cameras([args.camera])
        policy = Policy(link, args.policy_hz, stop) if args.policy_hz > 0 else None
        if policy:
            policy.start()
        t0 = time.monotonic()
        while (now := time.monotonic() - t0) < args.duration:
            if proc.poll() is not None:
                raise RuntimeError(f"the node exited with {proc.returncode}; log {tmp / 'node.log'}")
            if policy and policy.error:
                raise policy.error
            status = link.status
            h = heap.read()
            s = {"t": now, "rss": rss_bytes(proc.pid), "live": h["bytes"], "small": h["small"], "blocks": h["blocks"],
                 "frames_received": frames_taken(link),
                 "tick": status.tick if status else 0,
                 "rendered": list(status.camera_frames_rendered) if status else []}
            samples.append(s)
            if trace_file:
                trace_file.write(json.dumps(s) + "\n")
                trace_file.flush()
            time.sleep(args.sample)
        final = link.status
    finally:
        stop.set()
        if policy:
            policy.join(timeout=2)
        if link:
            link.close()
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
        "dropped": int(sum(final.dropped)), "conserved": final.conserved(),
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
