"""Flood benchmark (issue 10): a C++ writer floods a twin node at `--factor` x the nominal chunk
rate (3 chunks per tick at `--rate-hz`) for `--seconds`, then checks the accounting against the
writer's own count and compares tick lateness and RSS with an idle node.

    bash bench/run_flood_bench.sh [--seconds 60] [--rate-hz 100] [--factor 100] [--domain 170]

Prints one row per figure and a JSON line. Floors (issue 10): writer written == node received,
conservation exact, lateness p99 under flood <= 2x idle, RSS drift <= 2 MiB.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "demo"))

from hal_client import HalClient, conserved, dropped_by_reason  # noqa: E402


def rss_kib(pid: int) -> int:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    raise RuntimeError("no VmRSS")


def node(exe: Path, config: Path, domain: int) -> subprocess.Popen:
    return subprocess.Popen([str(exe), "--config", str(config), "--domain", str(domain)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def stop(proc: subprocess.Popen) -> None:
    proc.terminate()
    proc.wait(timeout=10)


def observe(domain: int) -> HalClient:
    client = HalClient(domain, depth=1)
    end = time.monotonic() + 20
    while (client.latest_status() is None) and time.monotonic() < end:
        time.sleep(0.1)
    return client


def settled_status(client: HalClient, quiet_s: float = 1.0, timeout: float = 30.0):
    """The status once `received` stopped changing for quiet_s."""
    last, since, end = None, time.monotonic(), time.monotonic() + timeout
    while time.monotonic() < end:
        s = client.latest_status()
        if last is None or s.received != last.received or s.pending:
            last, since = s, time.monotonic()
        elif time.monotonic() - since >= quiet_s:
            return s
        time.sleep(0.05)
    return last


def main() -> int:
    p = argparse.ArgumentParser()
    p.add_argument("--seconds", type=float, default=60.0)
    p.add_argument("--rate-hz", type=int, default=100)
    p.add_argument("--factor", type=float, default=100.0)
    p.add_argument("--domain", type=int, default=170)
    p.add_argument("--depth", type=int, default=0, help="command_qos_depth of the node (0: its default)")
    p.add_argument("--build", type=Path, default=Path(os.environ.get("OPENRAL_BUILD_DIR", REPO / "build")))
    a = p.parse_args()
    exe = Path(os.environ.get("OPENRAL_NODE_EXE", a.build / "hal_node" / "panda_mobile_hal"))
    nominal = 3 * a.rate_hz
    with tempfile.TemporaryDirectory() as tmp:
        config = Path(tmp) / "node.yaml"
        # e2e_client announces no RIHS01 hash (a plain DDS tool): allow it, or it is refused WRONG_TYPE.
        config.write_text(
            f"robot_description: {REPO / 'config/panda_mobile/robot.yaml'}\nbackend: twin\nrate_hz: {a.rate_hz}\n"
            "command_timeout: 1.0\nallow_hashless_writers: true\n" + (f"command_qos_depth: {a.depth}\n" if a.depth else ""))

        idle = node(exe, config, a.domain)
        client = observe(a.domain)
        time.sleep(a.seconds)
        idle_status = client.latest_status()
        client.close()
        stop(idle)

        flood = node(exe, config, a.domain + 1)
        client = observe(a.domain + 1)
        time.sleep(2.0)
        writer = subprocess.Popen(
            [str(a.build / "bench" / "e2e_client"), "--domain", str(a.domain + 1), "--rate", str(a.rate_hz),
             "--flood", str(a.seconds), "--flood-rate", str(nominal * a.factor)], stdout=subprocess.PIPE, text=True)
        time.sleep(min(5.0, a.seconds / 4))  # past start-up: pools and queues at their working size
        rss = [rss_kib(flood.pid)]
        while writer.poll() is None:
            time.sleep(1.0)
            rss.append(rss_kib(flood.pid))
        out = json.loads(writer.stdout.read().strip().splitlines()[-1])
        s = settled_status(client)
        rss.append(rss_kib(flood.pid))
        client.close()
        stop(flood)

    res = {
        "seconds": a.seconds, "rate_hz": a.rate_hz, "nominal_chunks_per_s": nominal,
        "target_chunks_per_s": nominal * a.factor, "writer_written": out["written"],
        "writer_per_s": out["written_per_s"], "node_received": int(s.received), "conserved": conserved(s),
        "exact": int(s.received) == out["written"], "dropped": dropped_by_reason(s),
        "lateness_p99_idle_us": idle_status.lateness_p99_ns / 1e3, "lateness_p99_flood_us": s.lateness_p99_ns / 1e3,
        "rss_start_kib": rss[0], "rss_end_kib": rss[-1], "rss_max_kib": max(rss),
    }
    ratio = res["lateness_p99_flood_us"] / max(res["lateness_p99_idle_us"], 1e-3)
    drift = (res["rss_max_kib"] - res["rss_start_kib"]) / 1024
    print(f"flood {a.seconds:.0f} s into a {a.rate_hz} Hz twin node, target {nominal * a.factor:.0f} chunks/s "
          f"({a.factor:.0f}x nominal {nominal}/s)")
    print(f"  writer written {out['written']} ({out['written_per_s']:.0f}/s = {out['written_per_s'] / nominal:.0f}x nominal)")
    print(f"  node received  {s.received}  exact={res['exact']}  conserved={res['conserved']}  dropped={res['dropped']}")
    print(f"  tick lateness p99: idle {res['lateness_p99_idle_us']:.0f} us, flood {res['lateness_p99_flood_us']:.0f} us "
          f"({ratio:.2f}x; floor <= 2x)")
    print(f"  RSS {rss[0] / 1024:.1f} -> {rss[-1] / 1024:.1f} MiB (max drift {drift:.2f} MiB; floor <= 2)")
    print("  reproduce: bash bench/run_flood_bench.sh " + " ".join(sys.argv[1:]))
    print(json.dumps(res))
    ok = res["exact"] and res["conserved"] and ratio <= 2.0 and drift <= 2.0
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
