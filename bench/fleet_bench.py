"""Fleet benchmark: N namespaced HAL nodes (/robot1../robotN) at 50 Hz on one DDS domain, each
driven by its own openral_hal.PolicyLink (one trace of three typed chunks per tick), on this machine.

For each N it reports
  - discovery: node processes started -> every client matched every command writer and has a
    status from its own node (both directions discovered), slowest robot;
  - CPU per node: utime + stime of each node process over the measurement window, % of one core
    (mean over the nodes, and the busiest);
  - tick lateness p99: the node's own histogram from its final rt/<ns>/openral/hal/status
    (the worst node);
  - exact accounting per robot: chunks sent by its client == received == applied by its node.

Reproduce: bash bench/run_fleet_bench.sh [--counts 1,2,4,8] [--seconds 10] [--backend mujoco|twin]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
os.environ["CYCLONEDDS_URI"] = (REPO / "config" / "cyclonedds-loopback.xml").as_uri()

import openral_hal  # noqa: E402
from node_latency import ROBOT_YAML, cpu_seconds  # noqa: E402
from openral_client import process  # noqa: E402

RATE_HZ = 50
# The default layout's action: zero base twist, zero arm delta, gripper at 0.04 m: three chunks.
ACTION = [0.0] * 9 + [0.04]


def run_fleet(exe: Path, n: int, domain: int, seconds: float, backend: str) -> dict:
    t0 = time.monotonic()
    nodes = [process.start_node(None, domain, "--backend", backend, "--rate", str(RATE_HZ), "--namespace", f"/robot{i}",
                                exe=exe, stdout=subprocess.DEVNULL)
             for i in range(1, n + 1)]
    clients = [openral_hal.PolicyLink(domain, namespace=f"/robot{i}", robot_yaml=str(ROBOT_YAML))
               for i in range(1, n + 1)]
    try:
        for i, c in enumerate(clients, 1):
            if not c.wait_matched(60.0) or c.wait_status("after_tick", 0, 60.0) is None:
                raise TimeoutError(f"/robot{i}: the link found no node, or no status of a tick > 0, within 60 s")
        discovery_s = time.monotonic() - t0

        sent = [0] * n
        stop = threading.Event()
        first_trace = [c.status.last_applied_trace_id + 1 for c in clients]

        def policy(k: int) -> None:
            c, trace, next_t = clients[k], first_trace[k], time.monotonic()
            while not stop.is_set():
                c.send(ACTION, trace)
                sent[k] += 3
                trace += 1
                next_t += 1.0 / RATE_HZ
                time.sleep(max(0.0, next_t - time.monotonic()))

        cpu0 = [cpu_seconds(p.pid) for p in nodes]
        w0 = time.monotonic()
        threads = [threading.Thread(target=policy, args=(k,)) for k in range(n)]
        for t in threads:
            t.start()
        time.sleep(seconds)
        stop.set()
        for t in threads:
            t.join()
        window = time.monotonic() - w0
        cpu = [100.0 * (cpu_seconds(p.pid) - c0) / window for p, c0 in zip(nodes, cpu0)]
        time.sleep(0.5)  # let the last traces land
        finals = [c.status for c in clients]
        # Exact: every node received exactly what its own policy sent (no cross-talk, no loss) and
        # conserved it. A trace superseded because the Python sender slipped two traces into one
        # tick is the accumulator's receding-horizon rule, reported, not a loss.
        exact = all(f.received == s and f.conserved() for f, s in zip(finals, sent))
        superseded = sum(int(f.dropped[13]) for f in finals)
        other_drops = sum(int(sum(f.dropped)) - int(f.dropped[13]) for f in finals)
        return {
            "robots": n, "discovery_s": round(discovery_s, 2),
            "cpu_per_node_pct_mean": round(sum(cpu) / n, 2), "cpu_per_node_pct_max": round(max(cpu), 2),
            "lateness_p99_us_max": round(max(f.lateness_p99_ns for f in finals) / 1e3, 1),
            "overruns": int(sum(f.overruns for f in finals)),
            "chunks_sent": sum(sent), "chunks_received": int(sum(f.received for f in finals)),
            "superseded": superseded, "other_drops": other_drops, "exact_accounting": exact,
        }
    finally:
        for p in nodes:
            p.send_signal(signal.SIGTERM)
        for p in nodes:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
        for c in clients:
            c.close()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.environ.get("OPENRAL_BUILD_DIR", str(REPO / "build")))
    ap.add_argument("--counts", default="1,2,4,8")
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--backend", choices=["mujoco", "twin"], default="mujoco")
    ap.add_argument("--domain", type=int, default=int(os.environ.get("OPENRAL_BENCH_DOMAIN", "77")))
    ap.add_argument("--json", default=None, help="also write the rows here")
    args = ap.parse_args()
    exe = Path(args.build) / "hal_node" / "panda_mobile_hal"
    rows = [run_fleet(exe, int(n), args.domain, args.seconds, args.backend) for n in args.counts.split(",")]
    print(f"fleet benchmark: {args.backend} backend, {RATE_HZ} Hz, {args.seconds:.0f} s per N, "
          f"{os.cpu_count()} cores ({platform.processor() or platform.machine()})")
    print("| robots | discovery | CPU per node (mean / max) | lateness p99 (worst node) | overruns "
          "| chunks sent / received | superseded / other drops | exact |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['robots']} | {r['discovery_s']:.2f} s | {r['cpu_per_node_pct_mean']:.1f} / "
              f"{r['cpu_per_node_pct_max']:.1f} % | {r['lateness_p99_us_max']:.0f} µs | {r['overruns']} | "
              f"{r['chunks_sent']} / {r['chunks_received']} | {r['superseded']} / {r['other_drops']} | "
              f"{'yes' if r['exact_accounting'] else 'NO'} |")
    print(f"reproduce: bash bench/run_fleet_bench.sh --counts {args.counts} --seconds {args.seconds:g} "
          f"--backend {args.backend}")
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=2))
    return 0 if all(r["exact_accounting"] for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
