"""End-to-end latency and tick lateness of the HAL node (twin backend), with ddsperf as floor.

  End-to-end: a Python writer publishes the last chunk of a trace; we stop the clock when the
  `rt/joint_states` of the tick that applied it arrives (matched through the status of that
  tick: same sim-time stamp). Measured at 100 Hz and 500 Hz. Chunks are sent at a random
  phase of the tick, so about T/2 of the figure is waiting for the next tick by design.
  Floor: `ddsperf ping pong` round trip on the same loopback config (one-way ≈ half of it).
  Tick lateness: the node's own histogram (p50/p99/max of wake-up lateness) over a 60 s run
  at 500 Hz and at 1 kHz, read from its final rt/openral/hal/status.
  --secure: instead, the cost of DDS Security (SROS2 keystore from scripts/keystore.sh, the
  node as /panda_mobile_hal, the client as /policy, governance: encrypt everything): the same
  end-to-end runs with security off and on, and the CPU time node and client spent on them.

Reproduce: bash bench/run_node_bench.sh [--secure]   (or: .venv/bin/python bench/node_latency.py --help)
"""

from __future__ import annotations

import argparse
import contextlib
import os
import random
import re
import signal
import statistics
import struct
import subprocess
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
os.environ["CYCLONEDDS_URI"] = (REPO / "config" / "cyclonedds-loopback.xml").as_uri()

from e2e_breakdown import rows_from  # noqa: E402
from openral_client import process  # noqa: E402
from openral_client.env import ROBOT_YAML  # noqa: E402
from openral_client.latency import trace_latencies_ms  # noqa: E402
from openral_client.process import loopback_env  # noqa: E402
from openral_client.sros2_qos import security_env  # noqa: E402


def percentile(values, q):
    s = sorted(values)
    return s[min(len(s) - 1, int(q * len(s)))]


def start_node(exe: Path, domain: int, rate: int, *extra: str, prefix: tuple = ()) -> subprocess.Popen:
    """A twin node; `prefix` runs it under another command, e.g. ("taskset", "-c", "0")."""
    # The node runs as its own enclave; ROS_SECURITY_ENCLAVE_OVERRIDE would make it the client's.
    env = {k: v for k, v in loopback_env().items() if k != "ROS_SECURITY_ENCLAVE_OVERRIDE"}
    return process.start_node(None, domain, "--backend", "twin", "--rate", str(rate), *extra, exe=exe,
                              prefix=prefix, env=env)


def stat_cpu_seconds(stat: str) -> float:
    """utime + stime [s] from the text of a /proc/.../stat file (fields 14 and 15)."""
    fields = stat.rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def cpu_seconds(pid: int) -> float:
    """utime + stime of a process so far [s]."""
    return stat_cpu_seconds(Path(f"/proc/{pid}/stat").read_text())


def thread_cpu_ns(pid: int) -> dict[tuple[int, str], int]:
    """(tid, name) -> ns on CPU so far (/proc/<pid>/task/<tid>/schedstat: nanoseconds, not clock
    ticks), for every thread of `pid` alive now."""
    out = {}
    for task in Path(f"/proc/{pid}/task").iterdir():
        try:
            name = (task / "comm").read_text().strip()
            out[(int(task.name), name)] = int((task / "schedstat").read_text().split()[0])
        except (OSError, ValueError, IndexError):
            continue  # gone meanwhile
    return out


def stop_node(proc: subprocess.Popen) -> str:
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
    out, _ = proc.communicate(timeout=10)
    return out


def end_to_end(exe: Path, domain: int, rate: int, traces: int, cpu: dict | None = None,
               rows: list | None = None) -> list[float]:
    """Latencies [ms] of the Python client (openral_hal.PolicyLink, the one transport the
    project's clients use); `cpu` gets the node's and this process's CPU use [%] while traces
    flowed, `rows` the per-trace timestamps for e2e_breakdown.breakdown(). As bench/e2e_client
    does, joint_states is stamped where it is taken: in the link's listener."""
    import openral_hal

    proc = start_node(exe, domain, rate)
    try:
        link = openral_hal.PolicyLink(domain, robot_yaml=str(ROBOT_YAML), history=True)
        if not link.wait_matched(10.0):
            raise TimeoutError("the link's chunk writers matched no node")
        # The default layout: base (vx vy wz), arm OSC delta, gripper opening: three chunks.
        action = [0.05, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.04]
        period = 1.0 / rate
        sent: dict[int, int] = {}
        rng = random.Random(1)
        time.sleep(0.5)
        link.take_history()
        t0, node0, own0 = time.monotonic(), cpu_seconds(proc.pid), time.process_time()
        for trace in range(1, traces + 1):
            link.send(action, trace)
            sent[trace] = time.monotonic_ns()
            time.sleep(period * (2 + rng.random()))  # a fresh trace every 2-3 ticks, random phase
        wall = time.monotonic() - t0
        if cpu is not None:
            cpu["node"] = 100 * (cpu_seconds(proc.pid) - node0) / wall
            cpu["client"] = 100 * (time.process_time() - own0) / wall
        time.sleep(0.5)
        statuses, joint_states = link.take_history()
        link.close()
        js_arrival: dict[int, int] = {}
        for r in joint_states:
            js_arrival.setdefault(r.stamp_ns, r.arrival_ns)
        ticks = {s.tick: (s.sim_time_ns, list(s.phases)) for s in statuses}
        tick_by_trace: dict[int, int] = {}
        status_by_trace: dict[int, int] = {}
        for s in statuses:
            if s.trace_id:
                tick_by_trace.setdefault(s.trace_id, s.tick)
                status_by_trace.setdefault(s.trace_id, s.sim_time_ns)
        if rows is not None:
            rows.extend(rows_from(sent, tick_by_trace, ticks, js_arrival))
        return trace_latencies_ms(sent, status_by_trace, js_arrival)
    finally:
        stop_node(proc)


def security_cost(exe: Path, domain: int, traces: int) -> None:
    """End-to-end latency and CPU with DDS Security off, then on, at 100 and 500 Hz."""
    with tempfile.TemporaryDirectory(prefix="openral-bench-keystore-") as tmp:
        subprocess.run(["bash", str(REPO / "scripts" / "keystore.sh"), tmp], check=True, stdout=subprocess.DEVNULL)
        for rate in (100, 500):
            for n, secure in enumerate((False, True)):
                for k in [k for k in os.environ if k.startswith("ROS_SECURITY_")]:
                    del os.environ[k]
                if secure:  # node: its default enclave /panda_mobile_hal; client: the link's /policy
                    os.environ.update(security_env(tmp))
                cpu: dict = {}
                # A fresh domain per run: Cyclone keeps one security set-up per domain and process.
                lat = end_to_end(exe, domain + 10 + 2 * rate // 100 + n, rate, traces, cpu)
                print(f"e2e    {rate:4d} Hz security {'ON ' if secure else 'off'}: median {statistics.median(lat):.2f} ms, "
                      f"p99 {percentile(lat, 0.99):.2f} ms (n={len(lat)}/{traces}); CPU node {cpu['node']:.1f} %, "
                      f"client {cpu['client']:.1f} %", flush=True)


# The ddsperf of the Cyclone DDS the node runs on (scripts/build_cyclonedds.sh); OPENRAL_DDSPERF
# names another one, e.g. a system Cyclone's for a node built with -DOPENRAL_CYCLONEDDS=system.
DDSPERF = os.environ.get("OPENRAL_DDSPERF") or str(REPO / ".deps" / "cyclonedds" / "bin" / "ddsperf")


def ddsperf_floor(seconds: int, domain: int, mode: str = "listener", cpus: tuple = ()) -> tuple[float, float]:
    """Round-trip median/p99 [µs] from `ddsperf ping` against `ddsperf pong`. `mode` listener
    (ddsperf's default: both ends take in Cyclone's receive thread) or waitset (an application
    thread wakes on each end, as in the node and in our clients). `cpus` = (ping's, pong's)
    pins each end to one CPU; by default the scheduler places them."""
    ping_pin, pong_pin = (["taskset", "-c", str(c)] for c in cpus) if cpus else ([], [])
    pong = subprocess.Popen([*pong_pin, DDSPERF, "-D", str(seconds + 2), "-i", str(domain), "pong", mode],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        out = subprocess.run([*ping_pin, DDSPERF, "-D", str(seconds), "-i", str(domain), "ping", "100Hz",
                              "size", "256", mode],
                             capture_output=True, text=True, timeout=seconds + 10).stdout
    finally:
        pong.wait(timeout=seconds + 10)
    # lines like: "... mean 52.3us min 40.1us 50% 50.2us 90% 60.0us 99% 80.1us max 120us ..."
    med = [float(m) for m in re.findall(r"50%\s+([\d.]+)us", out)]
    p99 = [float(m) for m in re.findall(r"99%\s+([\d.]+)us", out)]
    if not med:
        raise RuntimeError("ddsperf printed no latency figures:\n" + out)
    return statistics.median(med), max(p99)


@contextlib.contextmanager
def cpu_dma_latency(max_us: int):
    """Holds a PM QoS request on /dev/cpu_dma_latency (as the node's --cpu-dma-latency-us does)
    for the block: yields True, or False where the device is not writable (not root)."""
    try:
        fd = os.open("/dev/cpu_dma_latency", os.O_WRONLY | os.O_CLOEXEC)
    except OSError:
        yield False
        return
    try:
        os.write(fd, struct.pack("i", max_us))
        yield True
    finally:
        os.close(fd)


def lateness(exe: Path, domain: int, rate: int, seconds: int, extra: list[str]) -> dict:
    """The node's own tick figures from the newest status a link saw before the node exited."""
    import openral_hal

    proc = start_node(exe, domain, rate, "--duration", str(seconds), *extra)
    link = openral_hal.PolicyLink(domain, robot_yaml=str(ROBOT_YAML))
    try:
        end = time.monotonic() + seconds + 15
        while proc.poll() is None and time.monotonic() < end:
            time.sleep(0.2)
        s = link.status
    finally:
        link.close()
        stop_node(proc)
    if s is None:
        raise TimeoutError(f"no status from the {rate} Hz node on domain {domain}")
    return {"ticks": s.tick, "overruns": s.overruns, "missed": s.missed_ticks,
            "p50_us": s.lateness_p50_ns / 1e3, "p99_us": s.lateness_p99_ns / 1e3,
            "max_us": s.lateness_max_ns / 1e3, "work_p50_us": s.work_p50_ns / 1e3,
            "work_p99_us": s.work_p99_ns / 1e3}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=str(REPO / "build"))
    ap.add_argument("--domain", type=int, default=150)
    ap.add_argument("--traces", type=int, default=400)
    ap.add_argument("--lateness-seconds", type=int, default=60)
    ap.add_argument("--rt", action="store_true", help="run the lateness runs with --rt-priority 80 --lock-memory")
    ap.add_argument("--secure", action="store_true", help="only the cost of DDS Security: e2e and CPU, off vs on")
    args = ap.parse_args()
    exe = Path(args.build) / "hal_node" / "panda_mobile_hal"
    if args.secure:
        print("# DDS Security cost (twin backend, loopback DDS, SROS2 keystore, governance: encrypt all)")
        security_cost(exe, args.domain, args.traces)
        print("reproduce: bash bench/run_node_bench.sh --secure")
        return

    print("# HAL node latency benchmark (twin backend, loopback DDS)")
    rt_med, rt_p99 = ddsperf_floor(10, args.domain)
    print(f"floor  ddsperf ping-pong round trip: median {rt_med:.1f} us, p99 {rt_p99:.1f} us "
          f"(one way ~{rt_med / 2:.1f} us)")
    for rate in (100, 500):
        lat = end_to_end(exe, args.domain + 1, rate, args.traces)
        print(f"e2e    {rate:4d} Hz: last chunk written -> joint_states of the applying tick: "
              f"median {statistics.median(lat):.2f} ms, p99 {percentile(lat, 0.99):.2f} ms "
              f"(n={len(lat)}/{args.traces}; T/2 = {500 / rate:.2f} ms is tick phase)")
    extra = ["--rt-priority", "80", "--lock-memory"] if args.rt else []
    for rate in (500, 1000):
        r = lateness(exe, args.domain + 2, rate, args.lateness_seconds, extra)
        print(f"tick   {rate:4d} Hz x {args.lateness_seconds} s{' (SCHED_FIFO 80, mlockall)' if args.rt else ''}: "
              f"lateness p50 {r['p50_us']:.0f} us, p99 {r['p99_us']:.0f} us, max {r['max_us']:.0f} us; "
              f"work p50 {r['work_p50_us']:.0f} us p99 {r['work_p99_us']:.0f} us; "
              f"overruns {r['overruns']}, missed {r['missed']}, ticks {r['ticks']}")
    print("reproduce: bash bench/run_node_bench.sh")


if __name__ == "__main__":
    main()
