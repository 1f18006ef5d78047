"""Every benchmark figure in one run, peers side by side: one table on stdout, one JSON file.

  bash bench/run_all.sh [--quick] [--json out/bench.json]

Figures (bench/README.md explains each): backend step vs bare mj_step; robosuite 1.5.2
PandaOmron env.step; closed-loop episode throughput (lockstep node over DDS vs a plain
robosuite loop); end-to-end latency from C++ and Python vs the ddsperf round trip; tick
lateness at 500 Hz and 1 kHz, idle and under stress-ng; flood throughput; RSS and heap calls
per tick of the node process; rendered cameras; openral-eval's episodes per hour; OpenRalEnv.step
and the K = 2 vector env against the in-process floors; the same 12-D actions on robosuite
PandaOmron and on OpenRalEnv.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
os.environ["CYCLONEDDS_URI"] = (REPO / "config" / "cyclonedds-loopback.xml").as_uri()

import flood_bench  # noqa: E402
import node_latency  # noqa: E402
from e2e_breakdown import breakdown, print_breakdown  # noqa: E402
from openral_client import process  # noqa: E402
from openral_client.client import HalClient  # noqa: E402

ROWS: list[tuple[str, str, str, str]] = []  # figure, ours, peer / floor, verdict


def row(figure: str, ours: str, peer: str = "", verdict: str = "") -> None:
    ROWS.append((figure, ours, peer, verdict))
    print(f"  {figure:44s} {ours:34s} {peer:34s} {verdict}", flush=True)


def machine() -> dict:
    cpu = next((line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                if line.startswith("model name")), platform.processor())
    git = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    return {"cpu": cpu, "cores": os.cpu_count(), "kernel": platform.release(),
            "preempt_rt": "PREEMPT_RT" in platform.version(), "python": platform.python_version(),
            "load_avg_at_start": os.getloadavg(), "git": git, "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}


def backend_step(build: Path) -> dict:
    out = subprocess.run([str(build / "bench" / "bench_backend_step"), "20"], capture_output=True, text=True,
                         check=True).stdout
    res = {}
    for line in out.splitlines():
        m = re.match(r"(\d+ ?Hz)\s+(\d+)\s+(\d+)\s+\|\s+([\d.]+)\s+([\d.]+)\s+\|\s+([\d.]+)\s+([\d.]+)\s+(-?[\d.]+)%\s+\|"
                     r"\s+([\d.]+)\s+([\d.]+)\s+(-?[\d.]+)%", line.strip())
        if m:
            res[m.group(1).replace(" ", "")] = {
                "substeps": int(m.group(2)), "step_med_us": float(m.group(4)), "step_p99_us": float(m.group(5)),
                "floor_med_us": float(m.group(6)), "floor_p99_us": float(m.group(7)), "overhead_pct": float(m.group(8)),
                "held_med_us": float(m.group(9)), "held_p99_us": float(m.group(10)), "overhead_held_pct": float(m.group(11))}
    if not res:
        raise RuntimeError("bench_backend_step printed no table:\n" + out)
    return res


def robosuite(mode: str, steps: int) -> dict | None:
    py = Path(os.environ.get("OPENRAL_ROBOSUITE_VENV", REPO / ".venv-robosuite")) / "bin" / "python"
    if not py.exists():
        return None
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["MUJOCO_GL"] = "disable"
    r = subprocess.run([str(py), str(REPO / "bench" / "robosuite_peer.py"), mode, "--steps", str(steps)],
                       capture_output=True, text=True, env=env, timeout=900)
    if r.returncode != 0:
        raise RuntimeError(f"robosuite_peer {mode} failed:\n{r.stderr[-3000:]}")
    return json.loads(r.stdout.strip().splitlines()[-1])


def lockstep_episode(build: Path, domain: int, out: Path) -> dict:
    r = subprocess.run([sys.executable, str(REPO / "demo" / "pick_demo.py"), "--lockstep", "--build", str(build),
                        "--domain", str(domain), "--out", str(out), "--no-plot", "--no-frames", "--no-gifs"],
                       capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        raise RuntimeError("lockstep demo failed:\n" + r.stdout[-3000:] + r.stderr[-2000:])
    return json.loads((out / "summary-mujoco.json").read_text())


def node_memory(build: Path, domain: int, out: Path, ticks: int) -> dict:
    """RSS of a lockstep MuJoCo node and its heap calls per tick (all threads, LD_PRELOAD counter)."""
    count_file = out / "node-allocs.bin"
    count_file.unlink(missing_ok=True)
    env = dict(os.environ, LD_PRELOAD=str(build / "bench" / "alloc_counter.so"), OPENRAL_ALLOC_COUNT_FILE=str(count_file))
    proc = process.start_node(build, domain, "--lockstep", "--backend", "mujoco", env=env)
    try:
        client = HalClient(domain)
        client.wait_matched(timeout=15)
        client.wait_status(lambda s: s.tick == 0)

        def run(first: int, n: int) -> None:
            for t in range(first, first + n):
                client.send_trace(t, cartesian=[[0.0, 0, 0.05 * ((t // 20) % 2 * 2 - 1), 0, 0, 0]], gripper=[0.04],
                                  body_twist=[[0.0, 0, 0, 0, 0, 0]])
                client.wait_status(lambda s, t=t: s.last_applied_trace_id == t, poll_s=0.0002)
                client.received["status"].samples.clear()
                client.received["joint_states"].samples.clear()

        run(1, 50)  # warm-up: DDS buffers and caches reach their steady size
        c0 = int.from_bytes(count_file.read_bytes()[:8], "little")
        run(51, ticks)
        c1 = int.from_bytes(count_file.read_bytes()[:8], "little")
        status = Path(f"/proc/{proc.pid}/status").read_text()
        kib = {k: int(re.search(rf"{k}:\s+(\d+)", status).group(1)) for k in ("VmRSS", "VmHWM")}
        return {"ticks": ticks, "allocs_per_tick": (c1 - c0) / ticks, "rss_kib": kib["VmRSS"], "hwm_kib": kib["VmHWM"]}
    finally:
        node_latency.stop_node(proc)


SPIN_US = 60  # the tick's median wake-up lateness here is ~45 us
TICK_CORE_SPIN_US = 100  # over the ~70 us a timer wake-up from a halted vCPU takes here: no tick sleeps into it
# The tick-core layout: the tick thread alone on one CPU, the node's DDS threads and the policy on the other.
TICK_CPU, REST_CPU = 1, 0


def e2e_cpp(build: Path, domain: int, rate: int, traces: int, node: tuple = (), client: str = "", chunks: int = 3,
            prefix: tuple = ()) -> dict:
    """bench/e2e_client (or `client`) against a twin node: its JSON line, with per-trace rows.
    `node` = (executable, *extra args) replaces the build's node with its default options;
    `chunks` 3 = a trace of three typed chunks, 1 = one CARTESIAN_DELTA chunk; `prefix` runs
    both node and client under it (e.g. taskset)."""
    exe, *extra = node or (build / "hal_node" / "panda_mobile_hal",)
    proc = node_latency.start_node(Path(exe), domain, rate, *extra, prefix=prefix)
    try:
        r = subprocess.run([*prefix, client or str(build / "bench" / "e2e_client"), "--domain", str(domain), "--rate", str(rate),
                            "--traces", str(traces), "--chunks", str(chunks)], capture_output=True, text=True, timeout=300)
        return json.loads(r.stdout.strip().splitlines()[-1])
    finally:
        node_latency.stop_node(proc)


def e2e(a, build: Path, traces: int, res: dict) -> None:
    """C++ and Python clients vs the ddsperf round trip, each split into its parts (e2e_breakdown)."""
    rtt_med, rtt_p99 = node_latency.ddsperf_floor(10, a.domain + 1)
    res["ddsperf_rtt_us"] = {"p50": rtt_med, "p99": rtt_p99}
    row("ddsperf round trip p50/p99", "", f"{rtt_med:.0f} / {rtt_p99:.0f} us", "RTT of the goal")
    ws_med, ws_p99 = node_latency.ddsperf_floor(10, a.domain + 1, "waitset")
    res["ddsperf_rtt_waitset_us"] = {"p50": ws_med, "p99": ws_p99}
    row("ddsperf round trip p50/p99, waitset mode", "", f"{ws_med:.0f} / {ws_p99:.0f} us",
        "an app thread wakes per sample, as in node and clients")
    res["e2e"] = {}
    blocks = []
    # The C++ client stratifies its phases over the tick grid (bench/e2e_client.cpp), and takes 5x
    # the traces, so its p50 is not a draw of a few hundred phases.
    cpp_traces = 5 * traces

    def goals(rate: int, rtt: tuple) -> tuple[float, float]:
        """(p50, p99) goal [ms] at `rate` for a ddsperf round trip `rtt` = (p50, p99) [us]."""
        t_ms = 1000 / rate
        return t_ms / 2 + 2 * rtt[0] / 1e3, t_ms + 4 * rtt[1] / 1e3

    def cpp_run(domain: int, rate: int, *node_args: str, chunks: int = 3, prefix: tuple = ()) -> dict:
        """e2e_cpp against the build's node with `node_args`, its rows split by e2e_breakdown."""
        node = (build / "hal_node" / "panda_mobile_hal", *node_args) if node_args else ()
        r = e2e_cpp(build, domain, rate, cpp_traces, node, chunks=chunks, prefix=prefix)
        r["breakdown"] = breakdown(r.pop("rows", []), 1e9 / rate)
        return r

    def report(label: str, r: dict, rate: int, rtt: tuple) -> None:
        """One table row for client run `r` (p50_ms, p99_ms, n, breakdown), judged against the
        goals of round trip `rtt`, and its breakdown block."""
        goal50, goal99 = goals(rate, rtt)
        met50, met99 = r["p50_ms"] <= goal50, r["p99_ms"] <= goal99
        b = r["breakdown"]
        row(f"{label} p50/p99", f"{r['p50_ms']:.2f} / {r['p99_ms']:.2f} ms (n={r['n']})",
            f"goal {goal50:.2f} / {goal99:.2f} ms",
            ("met" if met50 and met99 else f"p50 {'met' if met50 else 'NOT met'}, p99 {'met' if met99 else 'NOT met'}")
            + (f"; lateness {b['parts']['tick wake-up lateness']['median_us']:.0f} us, beyond the phase wait "
               f"{b['overhead_median_us']:.0f} us (2 RTT = {2 * rtt[0]:.0f})" if b else ""))
        blocks.append((label, b, rtt[0]))

    def tick_core(domain: int, held_rtt: tuple) -> None:
        """The real-time layout (docs/realtime.md) on 2 CPUs: the tick alone on CPU 1,
        spinning to its deadline; the node's DDS threads and the policy on CPU 0; idle CPUs poll."""
        for ping, pong in ((REST_CPU, REST_CPU), (REST_CPU, TICK_CPU)):
            with node_latency.cpu_dma_latency(0):
                r = node_latency.ddsperf_floor(10, domain, cpus=(ping, pong))
            res[f"ddsperf_rtt_cpu_dma_latency_0_cpus_{ping}{pong}_us"] = {"p50": r[0], "p99": r[1]}
            row(f"ddsperf round trip p50/p99, polling, ping/pong on CPUs {ping}/{pong}",
                "", f"{r[0]:.0f} / {r[1]:.0f} us", "context; the rows below take the unpinned RTT")
        for rate in (100, 500):
            r = res["e2e"][f"{rate}_tick_core"] = cpp_run(
                domain, rate, "--cpu", str(TICK_CPU), "--spin-us", str(TICK_CORE_SPIN_US), "--cpu-dma-latency-us", "0",
                prefix=("taskset", "-c", str(REST_CPU)))
            report(f"e2e {rate} Hz, C++ client, tick alone on CPU {TICK_CPU}, rest on CPU {REST_CPU}", r, rate, held_rtt)

    rtt = (rtt_med, rtt_p99)
    for rate in (100, 500):
        cpp = cpp_run(a.domain + 2, rate)
        py_rows: list = []
        py = node_latency.end_to_end(build / "hal_node" / "panda_mobile_hal", a.domain + 3, rate, traces, rows=py_rows)
        py_r = {"n": len(py), "p50_ms": statistics.median(py), "p99_ms": node_latency.percentile(py, 0.99),
                "breakdown": breakdown(py_rows, 1e9 / rate)}
        goal50, goal99 = goals(rate, rtt)
        res["e2e"][rate] = {"cpp": cpp, "python": py_r, "goal_p50_ms": goal50, "goal_p99_ms": goal99}
        report(f"e2e {rate} Hz, C++ client", cpp, rate, rtt)
        report(f"e2e {rate} Hz, Python client (PolicyLink)", py_r, rate, rtt)
    # The tick's wake-up lateness spun away (--spin-us): what it buys with the policy on the same 2 cores.
    spin = res["e2e"]["500_spin"] = cpp_run(a.domain + 7, 500, "--spin-us", str(SPIN_US))
    report(f"e2e 500 Hz, C++ client, node --spin-us {SPIN_US}", spin, 500, rtt)
    # Idle CPUs held to poll (the node's --cpu-dma-latency-us 0, cyclictest's default): no wake-up
    # from a halted vCPU on either side. The goal's RTT is measured under the same hold.
    with node_latency.cpu_dma_latency(0) as held:
        held_rtt = node_latency.ddsperf_floor(10, a.domain + 1) if held else None
    if held_rtt is None:
        row("e2e, node --cpu-dma-latency-us 0", "", "", "skipped: /dev/cpu_dma_latency not writable (needs root)")
    else:
        res["ddsperf_rtt_cpu_dma_latency_0_us"] = {"p50": held_rtt[0], "p99": held_rtt[1]}
        row("ddsperf round trip p50/p99, idle CPUs polling", "", f"{held_rtt[0]:.0f} / {held_rtt[1]:.0f} us",
            "RTT of the goal of the rows below")
        # Three typed chunks are three packets into the node's receive thread; a single-surface
        # policy (one chunk per trace) sends one, as ddsperf does.
        for chunks, rate in ((3, 100), (3, 500), (1, 100), (1, 500)):
            r = res["e2e"][f"{rate}_{chunks}chunk_cpu_dma_latency_0"] = cpp_run(
                a.domain + 8, rate, "--cpu-dma-latency-us", "0", chunks=chunks)
            report(f"e2e {rate} Hz, C++ client, {chunks}-chunk traces, node --cpu-dma-latency-us 0", r, rate, held_rtt)
        if (os.cpu_count() or 1) >= 2:
            tick_core(a.domain + 9, held_rtt)
        else:
            row("e2e, the tick on a core of its own", "", "", "skipped: needs 2 CPUs")
    print("  where the e2e time goes (bench/e2e_breakdown.py):")
    for title, b, rtt_p50 in blocks:
        print_breakdown(title, b, rtt_p50)


def flood_rows(build: Path, domain: int, seconds: float, res: dict) -> None:
    """bench/flood_bench.py's measurement, shorter: 100 Hz twin node idle, then flooded by a
    back-pressured KEEP_ALL writer at 100x nominal (run_flood_bench.sh's default) and flat out."""
    exe = build / "hal_node" / "panda_mobile_hal"
    with tempfile.TemporaryDirectory() as tmp:
        config = flood_bench.node_config(Path(tmp), 100)
        idle = flood_bench.idle_status(exe, config, domain, seconds)
        res["flood"] = {"lateness_p99_idle_us": idle.lateness_p99_ns / 1e3}
        for name, rate in (("100x", 30000.0), ("flat_out", 0.0)):
            f = res["flood"][name] = flood_bench.flood(exe, build, config, domain + 1, seconds, 100, rate)
            ratio = f["lateness_p99_flood_us"] / max(res["flood"]["lateness_p99_idle_us"], 1e-3)
            drift = f["rss_drift_mib"]
            row(f"flood {seconds:.0f} s -> 100 Hz node, {'100x nominal' if rate else 'flat out'}",
                f"{f['received_per_s']:.0f} chunks/s received, written {'==' if f['exact'] else '!='} received "
                f"({f['node_received']})",
                f"lateness p99 idle {res['flood']['lateness_p99_idle_us']:.0f} -> {f['lateness_p99_flood_us']:.0f} us "
                f"({ratio:.2f}x), RSS drift {drift:.2f} MiB",
                f"{'exact' if f['exact'] else 'NOT exact'}, conservation {'ok' if f['conserved'] else 'BROKEN'}; "
                f"drops {f['dropped']}")


def lateness(build: Path, domain: int, rate: int, seconds: int, load: bool, extra: tuple = ()) -> dict:
    stress = None
    if load:
        stress = subprocess.Popen(["stress-ng", "--cpu", str(os.cpu_count()), "--timeout", f"{seconds + 10}s", "--quiet"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(1)
    try:
        return node_latency.lateness(build / "hal_node" / "panda_mobile_hal", domain, rate, seconds, list(extra))
    finally:
        if stress:
            stress.terminate()
            stress.wait(timeout=15)


def eval_rows(build: Path, episodes: int, res: dict) -> None:
    """openral-eval's episodes per hour with K = 1 and 2 lockstep nodes (bench/eval_throughput.py)."""
    import eval_throughput

    res["eval"] = [eval_throughput.run(episodes, k, 0, str(build), "none") for k in (1, 2)]
    res["eval"].append(eval_throughput.run(episodes, 1, 0, str(build), "none", 2, "openral_client.policies:BatchedScriptedPick"))
    for r in res["eval"]:
        how = f"B = {r['batch_size']} (one batched policy)" if r["batch_size"] > 1 else f"K = {r['robots']}"
        row(f"openral-eval, {how}, {r['episodes']} scripted picks", f"{r['episodes_per_hour']:.0f} episodes/h",
            f"{r['steps_per_s']:.0f} steps/s, wall {r['command_wall_s']:.0f} s", f"{r['successes']}/{r['episodes']} succeeded")


def policy_rows(build: Path, steps: int, rounds: int, res: dict) -> None:
    """bench/env_step.py: OpenRalEnv.step and the K = 2 vector env against the in-process floors."""
    import env_step

    r = res["policy_loop"] = env_step.measure(build, steps, rounds)
    m = r["median_steps_per_s"]
    row("OpenRalEnv.step, no cameras (PolicyLink)", f"{m['env']:.0f} steps/s",
        f"MujocoBackend.step in-process {m['floor']:.0f} steps/s",
        f"{r['env_vs_floor']:.2f} of the floor ({'>= 0.7: met' if r['env_vs_floor'] >= 0.7 else '< 0.7: NOT met'})")
    row(f"OpenRalEnv.step, {r['cameras']} x 128² cameras", f"{m['env_cameras']:.0f} steps/s",
        f"physics + render floor {r['render_floor_steps_per_s']:.0f} steps/s",
        f"{r['env_cameras_vs_render_floor']:.2f} of the floor "
        f"({'>= 0.6: met' if r['env_cameras_vs_render_floor'] >= 0.6 else '< 0.6: NOT met'})")
    row("OpenRalVectorEnv K = 2, total", f"{m['vector2']:.0f} steps/s", f"one env beside it {m['env_beside_vector']:.0f}",
        f"{r['vector2_vs_one_env']:.2f}x ({'>= 1.6x: met' if r['vector2_vs_one_env'] >= 1.6 else '< 1.6x: NOT met'})")


def motion_rows(build: Path, res: dict) -> None:
    """bench/robosuite_motion.py: one open-loop 12-D sequence on robosuite PandaOmron and OpenRalEnv."""
    import robosuite_motion

    venv = robosuite_motion.robosuite_venv()
    if not (venv / "bin" / "python").exists():
        row("same actions, same motion as robosuite", "no .venv-robosuite: bash bench/setup_peers.sh", "", "SKIPPED")
        return
    rows = res["robosuite_motion"] = robosuite_motion.compare(venv, str(build))
    checked = [r for r in rows if r["checked"]]
    bad = [r["segment"] for r in checked if not (r["sign_ok"] and r["magnitude_ok"])]
    signs = sum(r["sign_ok"] for r in checked)
    row("same actions as robosuite: segments within ±20 %", f"{len(checked) - len(bad)}/{len(checked)}",
        f"sign agrees in {signs}/{len(checked)}", ("outside: " + ", ".join(bad)) if bad else "all")


def camera_rows(build: Path, domain: int, seconds: float, pairs: int, res: dict) -> None:
    import camera_bench

    out = subprocess.run([str(build / "bench" / "bench_camera_render"), "30"], capture_output=True, text=True, check=True)
    render = [json.loads(line) for line in out.stderr.splitlines() if line.startswith("{")]
    decode = camera_bench.decode_cost()
    node = camera_bench.measure(build, domain, seconds, pairs)
    res["cameras"] = {"render": render, "decode": decode, "node": node}
    for d in decode:
        row(f"decode {d['width']}x{d['height']} rgb8 image in Python", f"{d['image_bytes_ms']:.3f} ms (ImageBytes_)",
            f"{d['generated_ms']:.2f} ms (generated Image_)")
    for r in render:
        row(f"render {r.get('scene', 'primitive')} {r['width']}x{r['height']}, {r['quality']}",
            f"{r['median_ms']:.1f} ms (p90 {r['p90_ms']:.1f})",
            f"GL {r['gl']}")
    for key, r in node.items():
        cams = r["per_camera"]
        row(f"cameras {key}: lateness p50/p99, node CPU", f"{r['lateness_p50_us']:.0f} / {r['lateness_p99_us']:.0f} us, "
            f"{r['node_cpu_pct']:.0f} %", ", ".join(f"{c['frames_per_s']:.1f} fps, {c['delivered_pct']:.1f} % delivered"
                                                     for c in cams) or "off")
    for what, ratio in camera_bench.goal_ratios(node):
        row(f"cameras on vs off, 20 Hz, {what}: lateness p99", f"{ratio:.2f}x",
            f"goal <= {camera_bench.GOAL_RATIO}x ({pairs} interleaved pairs pooled)",
            "met" if ratio <= camera_bench.GOAL_RATIO else "NOT met")
    delivered = min(c["delivered_pct"] for c in node["20Hz_cams20"]["per_camera"])
    row("frames delivered, 2 x 128² at 20 Hz", f"{delivered:.1f} %", "goal >= 95 %", "met" if delivered >= 95 else "NOT met")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.environ.get("OPENRAL_BUILD_DIR", str(REPO / "build")))
    ap.add_argument("--domain", type=int, default=180)
    ap.add_argument("--json", default=str(REPO / "out" / "bench.json"))
    ap.add_argument("--quick", action="store_true", help="short runs (lateness 5 s, 100 traces): a smoke test")
    ap.add_argument("--only", default="",
                    help="comma list of sections to run: step,episode,memory,e2e,lateness,flood,cameras,eval,policy,"
                    "motion")
    a = ap.parse_args()
    want = lambda name: not a.only or name in a.only.split(",")  # noqa: E731
    build, out = Path(a.build), Path(a.json).parent
    out.mkdir(parents=True, exist_ok=True)
    late_s, traces, rs_steps = (5, 100, 100) if a.quick else (30, 400, 400)
    res: dict = {"machine": machine(), "command": " ".join(["bash bench/run_all.sh", *(["--quick"] if a.quick else []),
                                                              *([f"--only {a.only}"] if a.only else [])])}
    print(f"# openral HAL benchmark - {res['machine']['cpu']}, {res['machine']['cores']} cores, "
          f"kernel {res['machine']['kernel']}, load {res['machine']['load_avg_at_start'][0]:.1f}")
    print(f"  {'figure':44s} {'ours':34s} {'peer / floor':34s} verdict")

    if want("step"):
        b = res["backend_step"] = backend_step(build)
        for rate, x in b.items():
            row(f"backend step {rate} ({x['substeps']} substeps) med/p99", f"{x['step_med_us']:.0f} / {x['step_p99_us']:.0f} us",
                f"mj_step {x['floor_med_us']:.0f} / {x['floor_p99_us']:.0f} us (held {x['held_med_us']:.0f})",
                f"{x['overhead_pct']:+.1f} % vs floor, {x['overhead_held_pct']:+.1f} % vs held")

        rs = res["robosuite_step"] = robosuite("step", rs_steps)
        ours20 = b["20Hz"]["step_med_us"]
        if rs:
            row("20 Hz control step med/p99 (OSC, 25 substeps)", f"{ours20:.0f} / {b['20Hz']['step_p99_us']:.0f} us",
                f"robosuite {rs['robosuite']} env.step {rs['median_us']:.0f} / {rs['p99_us']:.0f} us",
                f"ours {rs['median_us'] / ours20:.1f}x faster")
        else:
            row("20 Hz control step (robosuite peer)", f"{ours20:.0f} us",
                "no .venv-robosuite: bash bench/setup_peers.sh", "SKIPPED")

    if want("episode"):
        ep = res["lockstep_episode"] = lockstep_episode(build, a.domain, out / "lockstep")
        again = res["lockstep_episode_again"] = lockstep_episode(build, a.domain, out / "lockstep-again")
        e = ep["episode"]
        rse = res["robosuite_episode"] = robosuite("episode", 400)
        row("closed-loop pick episode (policy over DDS)",
            f"{e['ticks_per_s']:.0f} ticks/s = {e['speed_x_real_time']:.1f}x RT",
            f"robosuite loop {rse['ticks_per_s']:.0f} ticks/s = {rse['speed_x_real_time']:.1f}x RT" if rse else "SKIPPED",
            f"{'>= 10x RT: met' if e['speed_x_real_time'] >= 10 else '< 10x RT: NOT met'}; {ep['result']}"
            + (f"; robosuite lift {rse['lift_m'] * 100:.0f} cm" if rse else ""))
        same = ep["joint_states_sha256"] == again["joint_states_sha256"]
        row("lockstep joint_states sha256, two runs", ep["joint_states_sha256"]["digest"][:16] + "...",
            f"{again['joint_states_sha256']['digest'][:16]}... ({ep['joint_states_sha256']['ticks']} ticks)",
            "identical" if same else "DIFFERENT")
    if want("memory"):
        mem = res["node_memory"] = node_memory(build, a.domain + 6, out, 100 if a.quick else 500)
        row("node RSS (lockstep MuJoCo episode)", f"{mem['rss_kib'] / 1024:.1f} MiB (peak {mem['hwm_kib'] / 1024:.1f})")
        row("heap calls per tick, whole node process", f"{mem['allocs_per_tick']:.1f}",
            "tick thread itself: 0 (openral_tick_alloc_test)",
            "DDS de/serialization in the I/O threads")

    if want("e2e"):
        e2e(a, build, traces, res)

    if want("lateness"):
        res["lateness"] = {}
        have_stress = shutil.which("stress-ng") is not None
        spin = ("--spin-us", str(SPIN_US))
        for key, rate, load, extra in (("500", 500, False, ()), ("500_loaded", 500, True, ()),
                                       ("1000", 1000, False, ()), ("1000_loaded", 1000, True, ()),
                                       ("500_spin", 500, False, spin)):
            if load and not have_stress:
                row(f"tick lateness {rate} Hz, loaded", "no stress-ng: bash bench/setup_peers.sh", "", "SKIPPED")
                continue
            r = res["lateness"][key] = lateness(build, a.domain + 4, rate, late_s, load, extra)
            row(f"tick lateness {rate} Hz x {late_s} s, {'stress-ng all CPUs' if load else 'idle'}"
                + (f", --spin-us {SPIN_US}" if extra else ""),
                f"p50 {r['p50_us']:.0f} p99 {r['p99_us']:.0f} max {r['max_us']:.0f} us",
                f"overruns {r['overruns']}, missed {r['missed']}", f"work p99 {r['work_p99_us']:.0f} us"
                + (f"; the spin costs {SPIN_US * rate / 1e4:.0f} % of a core" if extra else ""))

    if want("flood"):
        flood_rows(build, a.domain + 5, 3.0 if a.quick else 10.0, res)

    if want("cameras"):
        camera_rows(build, a.domain + 7, 5.0 if a.quick else 10.0, 1 if a.quick else 8, res)

    if want("eval"):
        eval_rows(build, 4 if a.quick else 40, res)

    if want("policy"):
        policy_rows(build, 100 if a.quick else 300, 1 if a.quick else 3, res)

    if want("motion"):
        from openral_client.process import use_loopback_dds

        use_loopback_dds()
        motion_rows(build, res)

    res["table"] = [dict(zip(("figure", "ours", "peer_or_floor", "verdict"), r)) for r in ROWS]
    Path(a.json).write_text(json.dumps(res, indent=2, default=str))
    print(f"wrote {a.json}; reproduce: {res['command']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
