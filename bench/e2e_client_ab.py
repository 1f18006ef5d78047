"""Two variants of the e2e path, alternated in pairs, so that a change is judged against the load
of the same minutes (bench/README.md, "Where the e2e median goes"). A variant is a node command
line and a C++ client (default: this build's node with no extra options, bench/e2e_client).
Per run: e2e p50 and the per-trace medians of the parts that are not the tick phase [us].

  # a client change: an old build's client against the current one
  .venv/bin/python bench/e2e_client_ab.py --client-a /tmp/old/build/bench/e2e_client
  # a node option: sleep-only ticks against a 150 us spin before each deadline
  .venv/bin/python bench/e2e_client_ab.py --node-b "build/hal_node/panda_mobile_hal --spin-us 150"
  [--pairs 3] [--rates 500,100] [--traces 400] [--domain 200]
"""

from __future__ import annotations

import argparse
import os
import shlex
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
os.environ["CYCLONEDDS_URI"] = (REPO / "config" / "cyclonedds-loopback.xml").as_uri()

from e2e_breakdown import breakdown  # noqa: E402
from sections.e2e import e2e_cpp  # noqa: E402

# name in the table -> the e2e_breakdown part it is
SHOWN = {
    "in": "DDS in: write -> queued by the node's reader",
    "late": "tick wake-up lateness",
    "out": "DDS out + client wake-up and take",
}


def run(build: Path, node: tuple, client: str, domain: int, rate: int, traces: int) -> dict:
    d = e2e_cpp(build, domain, rate, traces, node, client)
    b = breakdown(d["rows"], 1e9 / rate)
    return {"p50_ms": d["p50_ms"], "beyond_phase_us": b["overhead_median_us"],
            **{k: b["parts"][part]["median_us"] for k, part in SHOWN.items()}}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=str(REPO / "build"))
    ap.add_argument("--node-a", default="", help="node command line of variant a (default: the build's node)")
    ap.add_argument("--node-b", default="")
    ap.add_argument("--client-a", default="", help="C++ client of variant a (default: the build's e2e_client)")
    ap.add_argument("--client-b", default="")
    ap.add_argument("--pairs", type=int, default=3)
    ap.add_argument("--rates", default="500,100")
    ap.add_argument("--traces", type=int, default=400)
    ap.add_argument("--domain", type=int, default=200)
    args = ap.parse_args()
    build, domain = Path(args.build), args.domain
    variants = [(tuple(shlex.split(args.node_a)), args.client_a), (tuple(shlex.split(args.node_b)), args.client_b)]
    cols = ["p50_ms", "beyond_phase_us", *SHOWN]
    print(f"{'pair':>4} {'Hz':>4} {'load':>5}  " + "  ".join(f"{c + ' a -> b':>22}" for c in cols))
    for pair in range(1, args.pairs + 1):
        for rate in (int(r) for r in args.rates.split(",")):
            load = os.getloadavg()[0]
            a, b = (run(build, node, client, domain + i, rate, args.traces) for i, (node, client) in enumerate(variants))
            domain += 2
            print(f"{pair:>4} {rate:>4} {load:5.1f}  "
                  + "  ".join(f"{a[c]:10.2f} -> {b[c]:<8.2f}" if c == "p50_ms" else f"{a[c]:10.0f} -> {b[c]:<8.0f}"
                              for c in cols), flush=True)
    print("reproduce: .venv/bin/python bench/e2e_client_ab.py " + " ".join(shlex.quote(x) for x in sys.argv[1:]))


if __name__ == "__main__":
    main()
