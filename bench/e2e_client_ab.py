"""Two builds of bench/e2e_client against the same node, alternated in pairs, so that a change to
the client is judged against the load of the same minutes (bench/README.md, "Where the e2e
median goes"). Per run: e2e p50, the per-trace median of the out part (joint_states write ->
arrival at the client) and of e2e minus the phase wait [us].

  git worktree add /tmp/old 8d27225 && cmake -S /tmp/old -B /tmp/old/build && \\
    cmake --build /tmp/old/build --target e2e_client
  CYCLONEDDS_URI=file://$PWD/config/cyclonedds-loopback.xml .venv/bin/python bench/e2e_client_ab.py \\
    /tmp/old/build/bench/e2e_client build/bench/e2e_client [--pairs 3] [--rates 500,100] [--domain 200]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
from pathlib import Path

import node_latency
from e2e_breakdown import breakdown

REPO = Path(__file__).resolve().parents[1]


def run(client: str, domain: int, rate: int, traces: int) -> dict:
    proc = node_latency.start_node(REPO / "build" / "hal_node" / "panda_mobile_hal", domain, rate)
    try:
        r = subprocess.run([client, "--domain", str(domain), "--rate", str(rate), "--traces", str(traces)],
                           capture_output=True, text=True, timeout=300)
        d = json.loads(r.stdout.strip().splitlines()[-1])
    finally:
        node_latency.stop_node(proc)
    out = statistics.median((row[1] - row[9]) / 1e3 for row in d["rows"])  # arrival - joint_states_write_ns
    return {"p50_ms": d["p50_ms"], "out_us": out, "beyond_phase_us": breakdown(d["rows"], 1e9 / rate)["overhead_median_us"]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--pairs", type=int, default=3)
    ap.add_argument("--rates", default="500,100")
    ap.add_argument("--traces", type=int, default=400)
    ap.add_argument("--domain", type=int, default=200)
    args = ap.parse_args()
    domain = args.domain
    print(f"{'pair':>4} {'Hz':>4} {'load':>5}  {'out a -> b [us]':>18}  {'beyond phase a -> b':>20}  {'p50 a -> b [ms]':>16}")
    for pair in range(1, args.pairs + 1):
        for rate in (int(r) for r in args.rates.split(",")):
            load = os.getloadavg()[0]
            a = run(args.a, domain, rate, args.traces)
            b = run(args.b, domain + 1, rate, args.traces)
            domain += 2
            print(f"{pair:>4} {rate:>4} {load:5.1f}  {a['out_us']:8.0f} -> {b['out_us']:<7.0f}  "
                  f"{a['beyond_phase_us']:9.0f} -> {b['beyond_phase_us']:<8.0f}  {a['p50_ms']:6.2f} -> {b['p50_ms']:<6.2f}",
                  flush=True)


if __name__ == "__main__":
    main()
