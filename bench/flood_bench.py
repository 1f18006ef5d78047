"""Flood benchmark: a C++ writer floods a twin node at `--factor` x the nominal chunk
rate (3 chunks per tick at `--rate-hz`) for `--seconds`, then checks the accounting against the
writer's own count and compares tick lateness and RSS with idle nodes.

    bash bench/run_flood_bench.sh [--seconds 60] [--rate-hz 100] [--factor 100] [--domain 170]
                                  [--depth N] [--writer-depth D]

Two idle references, because a shared machine's load moves between minutes: an idle node run
alone before the flood (as the issue words it), and an idle *control* node run at the same time
as the flooded one, on its own domain, so it sees the same outside load and the same writer
process; flood vs control isolates what the flood costs the flooded node's own tick. The 1-min
load average is printed per phase, and the flooded node's CPU time per thread (where the flood's
work lands: Cyclone's receive thread `recvUC`, which runs the node's command listener, and the tick).

Prints one row per figure and a JSON line. Floors: writer written == node received,
conservation exact, lateness p99 under flood <= 2x idle (both references), RSS drift <= 2 MiB.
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

import openral_hal  # noqa: E402
from node_latency import ROBOT_YAML, thread_cpu_ns  # noqa: E402
from openral_client import process  # noqa: E402
from openral_client.env import dropped_by_reason  # noqa: E402


def rss_kib(pid: int) -> int:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    raise RuntimeError("no VmRSS")


def thread_cpu_s(pid: int) -> dict[str, float]:
    """CPU seconds per thread name of process `pid` (threads of one name summed)."""
    out: dict[str, float] = {}
    for (_, name), ns in thread_cpu_ns(pid).items():
        out[name] = out.get(name, 0.0) + ns / 1e9
    return out


def load1() -> float:
    return os.getloadavg()[0]


def node(exe: Path, config: Path, domain: int) -> subprocess.Popen:
    return process.start_node(None, domain, "--config", str(config), exe=exe, stdout=subprocess.DEVNULL)


def stop(proc: subprocess.Popen) -> None:
    process.stop_node(proc, timeout=10)


def observe(domain: int) -> openral_hal.PolicyLink:
    """A link that only reads: its status is the newest the node published (it sends nothing)."""
    link = openral_hal.PolicyLink(domain, robot_yaml=str(ROBOT_YAML))
    if link.wait_status("any", 0, 20.0) is None:
        link.close()
        raise TimeoutError(f"no status from the node on domain {domain}")
    return link


def settled_status(link: openral_hal.PolicyLink, quiet_s: float = 1.0, timeout: float = 30.0):
    """The status once `received` stopped changing for quiet_s."""
    last, since, end = None, time.monotonic(), time.monotonic() + timeout
    while time.monotonic() < end:
        s = link.status
        if last is None or s.received != last.received or s.pending:
            last, since = s, time.monotonic()
        elif time.monotonic() - since >= quiet_s:
            return s
        time.sleep(0.05)
    return last


def node_config(tmp: Path, rate_hz: int, depth: int = 0) -> Path:
    config = tmp / "node.yaml"
    # A plain DDS tool may announce no RIHS01 hash: allow it, or it is refused WRONG_TYPE.
    config.write_text(
        f"robot_description: {REPO / 'config/panda_mobile/robot.yaml'}\nbackend: twin\nrate_hz: {rate_hz}\n"
        "command_timeout: 1.0\nallow_hashless_writers: true\n" + (f"command_qos_depth: {depth}\n" if depth else ""))
    return config


def idle_status(exe: Path, config: Path, domain: int, seconds: float):
    """The status of a node that ran idle for `seconds` (the "idle before" reference, `lateness_p99_idle_us`)."""
    proc = node(exe, config, domain)
    link = observe(domain)
    time.sleep(seconds)
    s = link.status
    link.close()
    stop(proc)
    return s


def flood(exe: Path, build: Path, config: Path, domain: int, seconds: float, rate_hz: int, chunks_per_s: float,
          writer_depth: int = 0, control_domain: int | None = None) -> dict:
    """e2e_client floods a fresh node at `chunks_per_s` (0 = flat out) for `seconds`, its writers
    KEEP_LAST `writer_depth` (0: KEEP_ALL); the node's settled status against the writer's own
    count, the node's RSS and CPU per thread during the flood, the 1-min load average, and, with
    `control_domain`, the lateness of an idle control node run beside it on that domain."""
    control = node(exe, config, control_domain) if control_domain is not None else None
    control_link = observe(control_domain) if control_domain is not None else None
    proc = node(exe, config, domain)
    link = observe(domain)
    time.sleep(2.0)
    load = {"flood_start": load1()}
    cpu0, t_cpu0 = thread_cpu_s(proc.pid), time.monotonic()
    writer = subprocess.Popen(
        [str(build / "bench" / "e2e_client"), "--domain", str(domain), "--rate", str(rate_hz),
         "--flood", str(seconds), "--flood-rate", str(chunks_per_s), "--flood-depth", str(writer_depth)],
        stdout=subprocess.PIPE, text=True)
    time.sleep(min(5.0, seconds / 4))  # past start-up: pools and queues at their working size
    rss = [rss_kib(proc.pid)]
    while writer.poll() is None:
        time.sleep(1.0)
        rss.append(rss_kib(proc.pid))
    cpu1, t_cpu1 = thread_cpu_s(proc.pid), time.monotonic()
    load["flood_end"] = load1()
    control_status = control_link.status if control_link is not None else None
    out = json.loads(writer.stdout.read().strip().splitlines()[-1])
    s = settled_status(link)
    rss.append(rss_kib(proc.pid))
    link.close()
    stop(proc)
    if control is not None:
        control_link.close()
        stop(control)
    wall = t_cpu1 - t_cpu0
    cpu = {k: round(100.0 * (cpu1.get(k, 0.0) - v) / wall, 1) for k, v in cpu0.items() if cpu1.get(k, 0.0) - v > 0.05 * wall}
    return {"load1": load, "flood_node_cpu_percent_by_thread": cpu,
            "lateness_p99_control_us": control_status.lateness_p99_ns / 1e3 if control_status else None,
            "seconds": seconds, "rate_hz": rate_hz, "nominal_chunks_per_s": 3 * rate_hz, "target_chunks_per_s": chunks_per_s,
            "writer_written": out["written"], "writer_per_s": out["written_per_s"], "node_received": int(s.received),
            "received_per_s": int(s.received) / seconds, "node_applied": int(s.applied), "conserved": s.conserved(),
            "exact": int(s.received) == out["written"], "dropped": dropped_by_reason(s),
            "lateness_p99_flood_us": s.lateness_p99_ns / 1e3,
            "rss_start_kib": rss[0], "rss_end_kib": rss[-1], "rss_max_kib": max(rss),
            "rss_drift_mib": (max(rss) - rss[0]) / 1024}


def main() -> int:
    p = argparse.ArgumentParser()
    p.add_argument("--seconds", type=float, default=60.0)
    p.add_argument("--rate-hz", type=int, default=100)
    p.add_argument("--factor", type=float, default=100.0, help="x the nominal chunk rate; 0 = flat out")
    p.add_argument("--domain", type=int, default=170)
    p.add_argument("--depth", type=int, default=0, help="command_qos_depth of the node (0: its default)")
    p.add_argument("--writer-depth", type=int, default=0,
                   help="KEEP_LAST depth of the flood writers (0: KEEP_ALL); their overwrites are counted SEQUENCE_GAP")
    p.add_argument("--build", type=Path, default=Path(os.environ.get("OPENRAL_BUILD_DIR", REPO / "build")))
    a = p.parse_args()
    exe = Path(os.environ.get("OPENRAL_NODE_EXE", a.build / "hal_node" / "panda_mobile_hal"))
    nominal = 3 * a.rate_hz
    with tempfile.TemporaryDirectory() as tmp:
        config = node_config(Path(tmp), a.rate_hz, a.depth)
        idle_start = load1()
        idle = idle_status(exe, config, a.domain, a.seconds)
        idle_end = load1()
        res = flood(exe, a.build, config, a.domain + 1, a.seconds, a.rate_hz, nominal * a.factor,
                    a.writer_depth, control_domain=a.domain + 2)
    res["load1"].update(idle_start=idle_start, idle_end=idle_end)
    res["lateness_p99_idle_us"] = idle.lateness_p99_ns / 1e3
    ratio = res["lateness_p99_flood_us"] / max(res["lateness_p99_idle_us"], 1e-3)
    ratio_control = res["lateness_p99_flood_us"] / max(res["lateness_p99_control_us"], 1e-3)
    drift = res["rss_drift_mib"]
    target = f"target {nominal * a.factor:.0f} chunks/s ({a.factor:.0f}x nominal {nominal}/s)" if a.factor else "flat out"
    print(f"flood {a.seconds:.0f} s into a {a.rate_hz} Hz twin node, {target}")
    print(f"  writer written {res['writer_written']} "
          f"({res['writer_per_s']:.0f}/s = {res['writer_per_s'] / nominal:.0f}x nominal)")
    print(f"  node received  {res['node_received']}  exact={res['exact']}  conserved={res['conserved']}  "
          f"dropped={res['dropped']}")
    print(f"  tick lateness p99: idle before {res['lateness_p99_idle_us']:.0f} us, flood {res['lateness_p99_flood_us']:.0f} us "
          f"({ratio:.2f}x; floor <= 2x)")
    print(f"  tick lateness p99: idle control beside the flood {res['lateness_p99_control_us']:.0f} us "
          f"({ratio_control:.2f}x; floor <= 2x)")
    print("  load average (1 min): idle {idle_start:.1f}..{idle_end:.1f}, "
          "flood {flood_start:.1f}..{flood_end:.1f}".format(**res["load1"]))
    print(f"  flooded node CPU % by thread: {res['flood_node_cpu_percent_by_thread']}")
    print(f"  RSS {res['rss_start_kib'] / 1024:.1f} -> {res['rss_end_kib'] / 1024:.1f} MiB "
          f"(max drift {drift:.2f} MiB; floor <= 2)")
    print("  reproduce: bash bench/run_flood_bench.sh " + " ".join(sys.argv[1:]))
    print(json.dumps(res))
    ok = res["exact"] and res["conserved"] and ratio <= 2.0 and ratio_control <= 2.0 and drift <= 2.0
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
