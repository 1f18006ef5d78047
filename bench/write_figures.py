"""Write the benchmark tables of docs/benchmarks.md from a bench/run_all.py JSON file.

  .venv/bin/python bench/write_figures.py [JSON] [--doc docs/benchmarks.md] [--check]

JSON defaults to docs/benchmarks.json (a copy of a full run's out/bench.json, committed). The
tables replace whatever lies between the `<!-- figures:begin -->` and `<!-- figures:end -->`
lines of the document; the prose around them is left alone. A section the JSON does not hold
(a run with --only, or a skipped peer) gets a table saying "not measured in this run", so a
partial run never leaves figures of another run standing beside its own. --check writes
nothing and exits 1 if the document is not what this JSON gives.

Standard library only: it needs no build, no DDS and no venv.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import e2e_goal

REPO = Path(__file__).resolve().parents[1]
BEGIN = "<!-- figures:begin -->"
END = "<!-- figures:end -->"
NOT_MEASURED = "not measured in this run"


def num(x, digits: int = 0) -> str:
    """A figure as text: fixed digits, thin groups of three for big integers, '–' if missing."""
    if x is None:
        return "–"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int) or (digits == 0 and abs(x) >= 10000):
        return f"{round(x):,}".replace(",", " ")
    return f"{x:.{digits}f}"


def us(x) -> str:
    """A time in µs: one decimal below 10 µs (a spinning tick's lateness is a fraction of one)."""
    return num(x, 1) if x is not None and abs(x) < 10 else num(x)


def table(header: list[str], rows: list[list[str]]) -> list[str]:
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return out


def missing(header: list[str]) -> list[str]:
    return table(header, [[NOT_MEASURED] + [""] * (len(header) - 1)])


def goals(rate: int, rtt: dict | None) -> tuple[float, float] | None:
    """run_all's goal (e2e_goal.py) for a measured round trip {"p50", "p99"} [us]; None without one."""
    return e2e_goal.goals(rate, rtt["p50"], rtt["p99"]) if rtt else None


def machine_line(res: dict) -> list[str]:
    m = res.get("machine")
    if not m:
        return ["No run recorded: every table below is " + NOT_MEASURED + "."]
    load = m.get("load_avg_at_start") or [None]
    rt = "PREEMPT_RT" if m.get("preempt_rt") else "no PREEMPT_RT"
    return [f"Run of {m.get('date_utc', '?')}, git `{m.get('git', '?')}`, `{res.get('command', 'bash bench/run_all.sh')}`: "
            f"{m.get('cpu', '?')}, {m.get('cores', '?')} cores, kernel {m.get('kernel', '?')} ({rt}), "
            f"load average {num(load[0], 1)} at the start."] + [
        f"Its {name} section was run again at git `{r.get('git', '?')}` ({r.get('date_utc', '?')}, `{r.get('command', '?')}`): "
        f"{r.get('why', '')}." for name, r in (res.get("sections_rerun") or {}).items()]


def section_step(res: dict) -> list[str]:
    out = ["### Backend step against bare `mj_step`", ""]
    header = ["rate", "substeps", "step med / p99 [µs]", "bare `mj_step` med / p99 [µs]", "overhead",
              "held med [µs]", "overhead vs held"]
    b = res.get("backend_step")
    if not b:
        return out + missing(header)
    rows = [[rate, num(x.get("substeps")), f"{num(x.get('step_med_us'), 1)} / {num(x.get('step_p99_us'), 1)}",
             f"{num(x.get('floor_med_us'), 1)} / {num(x.get('floor_p99_us'), 1)}", f"{x.get('overhead_pct', 0):+.1f} %",
             num(x.get("held_med_us"), 1), f"{x.get('overhead_held_pct', 0):+.1f} %"] for rate, x in b.items()]
    out += table(header, rows)
    rs = res.get("robosuite_step")
    ours = b.get("20Hz", {})
    out += ["", "### 20 Hz control step against robosuite", ""]
    header = ["", "med / p99 [µs]", "ratio"]
    if not rs or not ours:
        return out + missing(header)
    out += table(header, [
        ["ours: `Backend::step`, OSC, 25 substeps", f"{num(ours['step_med_us'])} / {num(ours['step_p99_us'])}", ""],
        [f"robosuite {rs.get('robosuite', '?')} PandaOmron `env.step` (mujoco {rs.get('mujoco', '?')})",
         f"{num(rs.get('median_us'))} / {num(rs.get('p99_us'))}",
         f"ours {rs['median_us'] / ours['step_med_us']:.1f}× faster"]])
    return out


def section_episode(res: dict) -> list[str]:
    out = ["### Closed-loop pick episode, policy over DDS", ""]
    header = ["run", "ticks/s", "× real time", "result", "`joint_states` SHA-256"]
    ep = res.get("lockstep_episode")
    if not ep:
        return out + missing(header)
    rows = []
    for label, key in (("lockstep node, first run", "lockstep_episode"), ("lockstep node, second run", "lockstep_episode_again")):
        r = res.get(key)
        if r:
            e = r.get("episode", {})
            d = r.get("joint_states_sha256", {})
            rows.append([label, num(e.get("ticks_per_s")), num(e.get("speed_x_real_time"), 1), r.get("result", ""),
                         f"`{d.get('digest', '')[:16]}…` ({num(d.get('ticks'))} ticks)"])
    rse = res.get("robosuite_episode")
    if rse:
        rows.append(["plain robosuite loop (peer)", num(rse.get("ticks_per_s")), num(rse.get("speed_x_real_time"), 1),
                     f"lifted the cube {num(rse.get('lift_m', 0) * 100)} cm", ""])
    else:
        rows.append(["plain robosuite loop (peer)", NOT_MEASURED, "", "", ""])
    out += table(header, rows)
    again = res.get("lockstep_episode_again")
    if again:
        same = ep.get("joint_states_sha256") == again.get("joint_states_sha256")
        out += ["", f"The two lockstep runs' digests are {'identical' if same else 'DIFFERENT'}."]
    return out


def section_memory(res: dict) -> list[str]:
    out = ["### Memory and heap calls of the node process", ""]
    header = ["figure", "value"]
    m = res.get("node_memory")
    if not m:
        return out + missing(header)
    return out + table(header, [
        ["RSS, lockstep MuJoCo node (peak)", f"{m['rss_kib'] / 1024:.1f} MiB ({m['hwm_kib'] / 1024:.1f} MiB)"],
        [f"heap calls per tick, whole process ({num(m.get('ticks'))} ticks)", num(m.get("allocs_per_tick"), 1)],
        ["heap calls per tick, tick thread (`openral_tick_alloc_test`)", "0"]])


# e2e rows: (key in res["e2e"], client sub-key or None, label, rate, RTT key of the goal)
E2E_ROWS = (
    ("100", "cpp", "100 Hz, C++ client", 100, "ddsperf_rtt_us"),
    ("100", "python", "100 Hz, Python client", 100, "ddsperf_rtt_us"),
    ("500", "cpp", "500 Hz, C++ client", 500, "ddsperf_rtt_us"),
    ("500", "python", "500 Hz, Python client", 500, "ddsperf_rtt_us"),
    ("500_spin", None, "500 Hz, C++, node `--spin-us 60`", 500, "ddsperf_rtt_us"),
    ("100_3chunk_cpu_dma_latency_0", None, "100 Hz, C++, idle CPUs polling", 100, "ddsperf_rtt_cpu_dma_latency_0_us"),
    ("500_3chunk_cpu_dma_latency_0", None, "500 Hz, C++, idle CPUs polling", 500, "ddsperf_rtt_cpu_dma_latency_0_us"),
    ("100_1chunk_cpu_dma_latency_0", None, "100 Hz, C++, polling, 1-chunk traces", 100, "ddsperf_rtt_cpu_dma_latency_0_us"),
    ("500_1chunk_cpu_dma_latency_0", None, "500 Hz, C++, polling, 1-chunk traces", 500, "ddsperf_rtt_cpu_dma_latency_0_us"),
    ("100_tick_core", None, "**100 Hz, C++, the tick alone on CPU 1**", 100, "ddsperf_rtt_cpu_dma_latency_0_us"),
    ("500_tick_core", None, "**500 Hz, C++, the tick alone on CPU 1**", 500, "ddsperf_rtt_cpu_dma_latency_0_us"),
)

RTT_ROWS = (
    ("ddsperf_rtt_us", "listener (ddsperf's default): the RTT of the default rows' goal"),
    ("ddsperf_rtt_waitset_us", "waitset mode: an application thread wakes per sample"),
    ("ddsperf_rtt_cpu_dma_latency_0_us", "listener, idle CPUs polling: the RTT of the polling and tick-core rows' goal"),
    ("ddsperf_rtt_cpu_dma_latency_0_cpus_00_us", "idle CPUs polling, ping and pong both on CPU 0"),
    ("ddsperf_rtt_cpu_dma_latency_0_cpus_01_us", "idle CPUs polling, ping on CPU 0, pong on CPU 1"),
)


def e2e_runs(res: dict):
    """(label, run dict, rate, goal RTT) of every e2e row the JSON holds."""
    e2e = res.get("e2e") or {}
    for key, client, label, rate, rtt_key in E2E_ROWS:
        r = e2e.get(key)
        if r is not None and client is not None:
            r = r.get(client)
        if r:
            yield label, r, rate, res.get(rtt_key)


def section_e2e(res: dict) -> list[str]:
    out = ["### ddsperf round trip (the floor of the e2e goal)", ""]
    header = ["mode", "p50 / p99 [µs]"]
    rtt_rows = [[label, f"{num(res[k]['p50'])} / {num(res[k]['p99'])}"] for k, label in RTT_ROWS if res.get(k)]
    out += table(header, rtt_rows) if rtt_rows else missing(header)
    out += ["", "### End-to-end latency: command written → `joint_states` of the tick that applied it", ""]
    header = ["run", "p50 / p99 [ms]", "n", "goal p50 / p99 [ms]", "verdict", "beyond the phase wait, median / mean [µs]",
              "2·RTT [µs]"]
    rows = []
    for label, r, rate, rtt in e2e_runs(res):
        g = goals(rate, rtt)
        if g:
            met50, met99 = r["p50_ms"] <= g[0], r["p99_ms"] <= g[1]
            verdict = "met" if met50 and met99 else f"p50 {'met' if met50 else 'not met'}, p99 {'met' if met99 else 'not met'}"
            goal = f"{g[0]:.2f} / {g[1]:.2f}"
        else:
            verdict, goal = "no RTT measured", "–"
        b = r.get("breakdown") or {}
        beyond = f"{num(b.get('overhead_median_us'))} / {num(b.get('overhead_mean_us'))}" if b else "–"
        rows.append([label, f"{r['p50_ms']:.2f} / {r['p99_ms']:.2f}", num(r.get("n")), goal, verdict, beyond,
                     num(2 * rtt["p50"]) if rtt else "–"])
    out += table(header, rows) if rows else missing(header)
    out += ["", "### Where the e2e time goes: median of each part [µs]", ""]
    runs = [(label, r["breakdown"]) for label, r, _, _ in e2e_runs(res) if r.get("breakdown")]
    if not runs:
        return out + missing(["part", "median [µs]"])
    parts = list(runs[0][1]["parts"])
    header = ["part"] + [label.replace("**", "") for label, _ in runs]
    rows = [[p] + [us(b["parts"].get(p, {}).get("median_us")) for _, b in runs] for p in parts]
    rows.append(["**e2e minus the phase wait**"] + [f"**{num(b.get('overhead_median_us'))}**" for _, b in runs])
    rows.append(["traces that lost a whole tick"] + [num(b.get("missed_previous_tick")) for _, b in runs])
    return out + table(header, rows)


LATENESS_ROWS = (
    ("500", "500 Hz, idle"),
    ("500_loaded", "500 Hz, stress-ng on all CPUs"),
    ("1000", "1 kHz, idle"),
    ("1000_loaded", "1 kHz, stress-ng on all CPUs"),
    ("500_spin", "500 Hz, idle, `--spin-us 60`"),
)


def section_lateness(res: dict) -> list[str]:
    out = ["### Tick wake-up lateness (the node's own histogram, twin backend)", ""]
    header = ["run", "p50 / p99 / max [µs]", "overruns", "missed ticks", "work p50 / p99 [µs]", "ticks"]
    lat = res.get("lateness") or {}
    rows = [[label, f"{us(r['p50_us'])} / {us(r['p99_us'])} / {us(r['max_us'])}", num(r.get("overruns")),
             num(r.get("missed")), f"{us(r.get('work_p50_us'))} / {us(r.get('work_p99_us'))}", num(r.get("ticks"))]
            for key, label in LATENESS_ROWS for r in [lat.get(key)] if r]
    return out + (table(header, rows) if rows else missing(header))


def section_flood(res: dict) -> list[str]:
    out = ["### Flood into a 100 Hz twin node", ""]
    header = ["writer", "chunks/s received", "written / received", "exact", "conservation", "lateness p99 idle → flood [µs]",
              "RSS drift [MiB]", "drops by reason"]
    f = res.get("flood") or {}
    idle = f.get("lateness_p99_idle_us")
    rows = []
    for key, label in (("100x", "KEEP_ALL, 100× nominal (30 000 chunks/s)"), ("flat_out", "KEEP_ALL, flat out")):
        r = f.get(key)
        if r:
            drops = ", ".join(f"{k} {num(v)}" for k, v in sorted((r.get("dropped") or {}).items()) if v)
            rows.append([label, num(r.get("received_per_s")), f"{num(r.get('writer_written'))} / {num(r.get('node_received'))}",
                         num(r.get("exact")), "holds" if r.get("conserved") else "BROKEN",
                         f"{num(idle)} → {num(r.get('lateness_p99_flood_us'))}", num(r.get("rss_drift_mib"), 2), drops or "none"])
    return out + (table(header, rows) if rows else missing(header))


def section_cameras(res: dict) -> list[str]:
    out = ["### Cameras (MuJoCo backend, headless software GL)", "",
           "Render time per frame, by visual quality and size (`bench_camera_render`):", ""]
    header = ["scene, quality", "128×128 [ms]", "224×224 [ms]", "640×480 [ms]"]
    c = res.get("cameras") or {}
    by_quality: dict[str, dict] = {}
    for r in c.get("render") or []:
        key = f"{r.get('scene', 'primitive')}, {r['quality']}"
        by_quality.setdefault(key, {})[f"{r['width']}x{r['height']}"] = r
    size_keys = ("128x128", "224x224", "640x480")
    rows = [[q] + [f"{num(v[k]['median_ms'], 1)} (p90 {num(v[k]['p90_ms'], 1)})" if k in v else "–" for k in size_keys]
            for q, v in by_quality.items()]
    out += table(header, rows) if rows else missing(header)
    header = ["image", "generated `Image_` [ms]", "`ImageBytes_` [ms]"]
    rows = [[f"{d['width']}×{d['height']} rgb8", num(d["generated_ms"], 2), num(d["image_bytes_ms"], 3)]
            for d in c.get("decode") or []]
    out += ["", "A Python subscriber's decoding of one image and getting its pixels as bytes, with the cyclonedds "
            "binding's generated type (a Python int per byte) and with `openral_client`'s `ImageBytes_` "
            "(`camera_bench.decode_cost`):", ""]
    out += table(header, rows) if rows else missing(header)
    polling = any(k.endswith("_poll") for k in c.get("node") or {})  # a HalClient subscriber's rows
    subscriber = ("a WaitSet, as `openral_client`'s env did; the _poll rows wake on a 50 ms clock of their own instead"
                  if polling else "an `openral_hal.PolicyLink`, in Cyclone's listener, as `openral_client`'s env does")
    out += ["", "The node with two 128² cameras (robot0_eye_in_hand, robot0_agentview_left) against cameras off, a "
            f"subscriber taking both as they arrive ({subscriber}); tick lateness over the measured windows (at 20 Hz, "
            "interleaved off/on pairs pooled; `bench/camera_bench.py`):", ""]
    header = ["tick rate, cameras", "lateness p50 / p99 [µs]", "node CPU [% of a core]", "frames/s per camera",
              "skipped/s", "delivered to a subscriber"]
    rows = []
    for key, label in (("20Hz_off", "20 Hz, off"), ("20Hz_cams20", "20 Hz, 2 × 20 Hz"),
                       ("20Hz_off_fifo", "20 Hz, off, tick SCHED_FIFO 80"),
                       ("20Hz_cams20_fifo", "20 Hz, 2 × 20 Hz, tick SCHED_FIFO 80"),
                       ("20Hz_off_poll", "20 Hz, off, subscriber polling every 50 ms"),
                       ("20Hz_cams20_poll", "20 Hz, 2 × 20 Hz, subscriber polling every 50 ms"), ("100Hz_off", "100 Hz, off"),
                       ("100Hz_cams20", "100 Hz, 2 × 20 Hz"), ("100Hz_cams100", "100 Hz, 2 × 100 Hz")):
        r = (c.get("node") or {}).get(key)
        if not r:
            continue
        cams = r.get("per_camera") or []
        rows.append([label, f"{us(r['lateness_p50_us'])} / {us(r['lateness_p99_us'])}", num(r.get("node_cpu_pct")),
                     " / ".join(num(x["frames_per_s"], 1) for x in cams) or "–",
                     " / ".join(num(x["skipped_per_s"], 1) for x in cams) or "–",
                     " / ".join(f"{num(x['delivered_pct'], 1)} %" for x in cams) or "–"])
    return out + (table(header, rows) if rows else missing(header))


def section_eval(res: dict) -> list[str]:
    out = ["### openral-eval: episodes per hour", "",
           "The built-in scripted pick, lockstep MuJoCo nodes without cameras, K nodes in parallel; wall time of the "
           "whole command, node start-up included (`bench/eval_throughput.py`):", ""]
    header = ["robots (K)", "episodes", "successes", "wall [s]", "episodes/hour", "steps/s"]
    rows = [[num(r["robots"]), num(r["episodes"]), num(r["successes"]), num(r["command_wall_s"], 1),
             num(r["episodes_per_hour"]), num(r["steps_per_s"])] for r in res.get("eval") or []]
    return out + (table(header, rows) if rows else missing(header))


def section_motion(res: dict) -> list[str]:
    out = ["### Same actions, same motion as robosuite PandaOmron", "",
           "One open-loop 12-D sequence on robosuite 1.5.2 and on `OpenRalEnv(base_response=\"robosuite\")`, "
           "the last column with the node's own base (`bench/robosuite_motion.py`; "
           "[robosuite-motion.md](robosuite-motion.md) explains each row and where the base differs):", ""]
    header = ["segment", "slot = value", "steps", "measured", "robosuite 1.5.2", "OpenRalEnv", "ratio", "sign", "±20 %",
              "base_response direct"]
    unit = {"gripper": "mm", "base_forward": "mm", "base_yaw": "mrad"}
    rows = []
    for r in res.get("robosuite_motion") or []:
        u = unit.get(r["measure"], "mrad" if r["measure"][-2] == "r" else "mm")
        ok = ("yes" if r["sign_ok"] else "NO", "yes" if r["magnitude_ok"] else "NO") if r["checked"] else ("–", "–")
        rows.append([r["segment"], f"{r['slot']} = {r['value']:+g}", r["steps"], f"{r['measure']} [{u}]",
                     f"{r['robosuite'] * 1000:+.1f}", f"{r['openral'] * 1000:+.1f}", num(r["ratio"], 2), *ok,
                     f"{r['openral_direct'] * 1000:+.1f}" if "openral_direct" in r else "–"])
    return out + (table(header, rows) if rows else missing(header))


def render(res: dict) -> str:
    lines = [BEGIN, "<!-- written by bench/write_figures.py from docs/benchmarks.json; do not edit by hand -->", ""]
    lines += machine_line(res)
    for section in (section_step, section_episode, section_memory, section_e2e, section_lateness, section_flood,
                    section_cameras, section_eval, section_motion):
        lines += [""] + section(res)
    lines += ["", END]
    return "\n".join(lines)


def rewrite(doc: str, block: str) -> str:
    try:
        head, rest = doc.split(BEGIN, 1)
        _, tail = rest.split(END, 1)
    except ValueError:
        raise SystemExit(f"write_figures: the document has no {BEGIN} ... {END} region") from None
    return head + block + tail


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("json", nargs="?", default=str(REPO / "docs" / "benchmarks.json"))
    ap.add_argument("--doc", default=str(REPO / "docs" / "benchmarks.md"))
    ap.add_argument("--check", action="store_true", help="exit 1 if the document is out of date; write nothing")
    a = ap.parse_args()
    path = Path(a.json)
    res = json.loads(path.read_text()) if path.exists() else {}
    doc_path = Path(a.doc)
    old = doc_path.read_text()
    new = rewrite(old, render(res))
    if a.check:
        if new != old:
            print(f"write_figures: {doc_path} is out of date with {path}; run: python3 bench/write_figures.py {a.json}",
                  file=sys.stderr)
            return 1
        return 0
    if new != old:
        doc_path.write_text(new)
        print(f"wrote the figures of {path} into {doc_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
