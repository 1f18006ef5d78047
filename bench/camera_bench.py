"""The cameras' cost on the node: tick lateness, node CPU, frames rendered and delivered.

For each (tick rate, camera rate) the MuJoCo node runs real-time for `--seconds` with cameras off
and with two 128² cameras (robot0_eye_in_hand, robot0_agentview_left); the subscriber is an
openral_hal.PolicyLink (the one transport, docs/policy.md) with open_cameras(CAMERAS) and
history=True: it takes every status and every frame in Cyclone's listener as they arrive, as
OpenRalEnv's link does. There are no rows of a subscriber polling on a clock of its own (the
former _poll rows): a listener-based link takes each sample on arrival whatever the Python side
does, so such a consumer would measure the same path as the event rows. Reported: tick lateness
p50/p99 over the measured window (from each tick's status: phases tick_start_ns -
tick_deadline_ns), and since start (the node's own histogram, which also holds the GL set-up and
the renderer's first frames), node CPU [% of one core], frames/s each camera published and
skipped (camera_frames_rendered/skipped), and the share of the frames due that the link took
(frames_received). Goals: lateness p99 over the window with the cameras on within 1.2x of off at
20 Hz, >= 95 % of frames delivered.

Reproduce: bash bench/run_all.sh --only cameras   (or .venv/bin/python bench/camera_bench.py)
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
os.environ["CYCLONEDDS_URI"] = (REPO / "config" / "cyclonedds-loopback.xml").as_uri()

import openral_hal  # noqa: E402
from node_latency import cpu_seconds, percentile  # noqa: E402
from openral_client import process  # noqa: E402
from openral_client.env import ROBOT_YAML  # noqa: E402

CAMERAS = ("robot0_eye_in_hand", "robot0_agentview_left")


def config_with_camera_rate(rate_hz: float, tmp: Path) -> Path:
    """node.yaml + robot.yaml copies whose cameras run at `rate_hz`."""
    robot = (REPO / "config" / "panda_mobile" / "robot.yaml").read_text()
    robot = robot.replace("model: ../../sim_backend", f"model: {REPO}/sim_backend").replace(
        "rate_hz: 20}", f"rate_hz: {rate_hz:g}}}")
    (tmp / "robot.yaml").write_text(robot)
    node = (REPO / "config" / "panda_mobile" / "node.yaml").read_text()
    (tmp / "node.yaml").write_text(node.replace("robot_description: robot.yaml", f"robot_description: {tmp}/robot.yaml"))
    return tmp / "node.yaml"


def decode_cost(sizes=((128, 128), (224, 224), (640, 480)), repeats: int = 50) -> list[dict]:
    """Time to decode one rgb8 sensor_msgs/Image sample and get its pixels as bytes [ms], with
    the binding's generated type (a Python int per byte) and with openral_client's ImageBytes_."""
    import numpy as np
    from builtin_interfaces.msg.dds_ import Time_
    from openral_client.image_msg import ImageBytes_
    from sensor_msgs.msg.dds_ import Image_
    from std_msgs.msg.dds_ import Header_

    def ms(decode) -> float:
        t0 = time.perf_counter()
        for _ in range(repeats):
            decode()
        return (time.perf_counter() - t0) / repeats * 1e3

    rows = []
    for w, h in sizes:
        pixels = np.random.default_rng(0).integers(0, 256, size=w * h * 3, dtype=np.uint8)
        wire = Image_(header=Header_(stamp=Time_(sec=1, nanosec=0), frame_id="camera_optical_frame"), height=h,
                      width=w, encoding="rgb8", is_bigendian=0, step=3 * w, data=pixels.tolist()).serialize()
        rows.append({"width": w, "height": h,
                     "generated_ms": ms(lambda wire=wire: bytes(Image_.deserialize(wire).data)),
                     "image_bytes_ms": ms(lambda wire=wire: bytes(ImageBytes_.deserialize(wire).data))})
    return rows


TICK_DEADLINE, TICK_START = 0, 1  # LinkStatus.phases: tick_deadline_ns, tick_start_ns, ...


def window_lateness_us(statuses: list, first_tick: int, last_tick: int) -> list[float]:
    """Wake-up lateness [us] of each tick in (first_tick, last_tick] that has a status (one per tick
    with status_every_ticks 1), from the tick's own phase stamps."""
    seen = {s.tick: s for s in statuses if first_tick < s.tick <= last_tick}
    return [(s.phases[TICK_START] - s.phases[TICK_DEADLINE]) / 1e3 for s in seen.values()]


def per_camera(status, name: str, field: str) -> int:
    """`field` (camera_frames_rendered or camera_frames_skipped) of camera `name` in `status`."""
    return int(getattr(status, field)[list(status.camera_names).index(name)])


def wait_second(link: openral_hal.PolicyLink, proc, rate: int, timeout: float = 10.0) -> None:
    """Until a status past tick `rate` (a second in: GL set up, readers matched). @throws
    TimeoutError if none comes within `timeout` or the node exits first (no SCHED_FIFO)."""
    deadline = time.monotonic() + timeout
    while link.wait_status("after_tick", rate, 0.5) is None:
        if proc.poll() is not None or time.monotonic() > deadline:
            raise TimeoutError(f"no status after tick {rate} within {timeout:g} s (node exit code {proc.poll()})")


def run(build: Path, domain: int, rate: int, seconds: float, cameras: bool, camera_rate: float,
        extra: tuple[str, ...] = ()) -> dict:
    """One node run, its outputs taken through one PolicyLink as they arrive."""
    with tempfile.TemporaryDirectory() as tmp:
        config = config_with_camera_rate(camera_rate, Path(tmp))
        proc = process.start_node(build, domain, "--config", str(config), "--backend", "mujoco", "--rate", str(rate),
                                  "--duration", str(seconds + 3), *extra, cameras=",".join(CAMERAS) if cameras else "none")
        link = None
        try:
            link = openral_hal.PolicyLink(domain, robot_yaml=str(ROBOT_YAML),
                                          history=True)
            if cameras:
                link.open_cameras(list(CAMERAS))
            wait_second(link, proc, rate)
            # History emptied before `first` is read: every status after first's tick is kept.
            link.take_history()
            first, frames0, cpu0, t0 = link.status, list(link.frames_received), cpu_seconds(proc.pid), time.monotonic()
            statuses: list = []
            while time.monotonic() - t0 < seconds:
                statuses += link.take_history()[0]  # every tick's status, for the window's lateness
                time.sleep(0.1)
            last, frames1, cpu1, t1 = link.status, list(link.frames_received), cpu_seconds(proc.pid), time.monotonic()
            statuses += link.take_history()[0]
        finally:
            if link:
                link.close()
            process.stop_node(proc)
    wall = t1 - t0
    late = window_lateness_us(statuses, first.tick, last.tick)
    names = list(CAMERAS) if cameras else []
    out = {"rate_hz": rate, "camera_rate_hz": camera_rate if cameras else 0, "cameras": len(names),
           "seconds": wall, "window_lateness_us": late, "ticks": last.tick - first.tick, "ticks_with_status": len(late),
           "lateness_p50_us": percentile(late, 0.50), "lateness_p99_us": percentile(late, 0.99),
           "lateness_max_us": max(late, default=0.0),
           "since_start_lateness_p99_us": last.lateness_p99_ns / 1e3, "overruns": last.overruns,
           "node_cpu_pct": 100 * (cpu1 - cpu0) / wall, "per_camera": []}
    due = (last.tick - first.tick) * camera_rate / rate
    for i, name in enumerate(names):
        rendered = per_camera(last, name, "camera_frames_rendered") - per_camera(first, name, "camera_frames_rendered")
        skipped = per_camera(last, name, "camera_frames_skipped") - per_camera(first, name, "camera_frames_skipped")
        taken = frames1[i] - frames0[i]
        out["per_camera"].append({"name": name, "frames_per_s": rendered / wall, "skipped_per_s": skipped / wall,
                                  "delivered_pct": 100 * min(taken, due) / due if due else 0.0})
    return out


def pooled(runs: list[dict]) -> dict:
    """One row from interleaved runs of the same setting: lateness percentiles over every run's
    ticks together, CPU and frame figures averaged, each run's p99 kept."""
    late = [v for r in runs for v in r.pop("window_lateness_us")]
    out = dict(runs[0])
    out.update(seconds=sum(r["seconds"] for r in runs), ticks=sum(r["ticks"] for r in runs),
               ticks_with_status=len(late), lateness_p50_us=percentile(late, 0.50),
               lateness_p99_us=percentile(late, 0.99), lateness_max_us=max(late, default=0.0),
               since_start_lateness_p99_us=max(r["since_start_lateness_p99_us"] for r in runs),
               node_cpu_pct=sum(r["node_cpu_pct"] for r in runs) / len(runs),
               runs_lateness_p99_us=[r["lateness_p99_us"] for r in runs],
               per_camera=[{"name": c[0]["name"], **{k: sum(x[k] for x in c) / len(c) for k in
                                                     ("frames_per_s", "skipped_per_s", "delivered_pct")}}
                           for c in zip(*(r["per_camera"] for r in runs))])
    return out


DOMAINS = 16  # runs take turns on this many domain ids from --domain (a DDS domain id is <= 232)
FIFO = ("--rt-priority", "80", "--require-rt")  # the tick as a real-time host runs it


def measure(build: Path, domain: int, seconds: float, pairs: int = 8) -> dict:
    """The 20 Hz goal's two settings run as `pairs` interleaved off/on pairs of `seconds` each
    and are pooled: a host's wake-up noise comes in bursts of seconds, so two runs of the same
    node can differ by more than cameras do, and interleaving spreads the bursts over both arms.
    They run twice: with the node's default scheduling, and with the tick thread
    SCHED_FIFO 80 (keys ending _fifo; skipped where the node cannot get it). The 100 Hz settings
    run once, default scheduling."""
    plan = [(20, 20, cams, sched) for _ in range(pairs) for sched in ("", "_fifo") for cams in (False, True)]
    plan += [(100, 20, False, ""), (100, 20, True, ""), (100, 100, True, "")]
    runs: dict[str, list[dict]] = {}
    fifo = True
    for i, (rate, camera_rate, cams, sched) in enumerate(plan):
        if sched == "_fifo" and not fifo:
            continue
        key = f"{rate}Hz_{'cams' + str(camera_rate) if cams else 'off'}{sched}"
        try:
            runs.setdefault(key, []).append(run(build, domain + i % DOMAINS, rate, seconds, cams, camera_rate,
                                                FIFO if sched == "_fifo" else ()))
            print(f"camera_bench: run {i + 1}/{len(plan)} {key}: lateness p99 {runs[key][-1]['lateness_p99_us']:.0f} us",
                  flush=True)
        except TimeoutError as e:
            if sched != "_fifo":
                raise
            print(f"camera_bench: no SCHED_FIFO rows (the node exits without it): {e}")
            fifo = False
    return {key: pooled(rs) for key, rs in runs.items() if rs and (fifo or not key.endswith("_fifo"))}


SCHEDULES = {"": "default scheduling", "_fifo": "tick SCHED_FIFO 80"}
GOAL_RATIO = 1.2  # lateness p99 with two cameras at 20 Hz over cameras off


def goal_ratios(res: dict) -> list[tuple[str, float]]:
    """(setting, lateness p99 on/off at 20 Hz) of every setting `res` has both arms of."""
    out = []
    for sched, what in SCHEDULES.items():
        off, on = res.get(f"20Hz_off{sched}"), res.get(f"20Hz_cams20{sched}")
        if off and on:
            out.append((what, on["lateness_p99_us"] / max(off["lateness_p99_us"], 1.0)))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.environ.get("OPENRAL_BUILD_DIR", str(REPO / "build")))
    ap.add_argument("--domain", type=int, default=190)
    ap.add_argument("--seconds", type=float, default=10, help="each run's window")
    ap.add_argument("--pairs", type=int, default=8, help="interleaved off/on pairs at 20 Hz")
    a = ap.parse_args()
    for d in decode_cost():
        print(f"decode {d['width']}x{d['height']} rgb8: generated Image_ {d['generated_ms']:.2f} ms, "
              f"ImageBytes_ {d['image_bytes_ms']:.3f} ms")
    res = measure(Path(a.build), a.domain, a.seconds, a.pairs)
    for key, r in res.items():
        cams = ", ".join(f"{c['name']} {c['frames_per_s']:.1f}/s (skipped {c['skipped_per_s']:.1f}/s, "
                         f"delivered {c['delivered_pct']:.1f} %)" for c in r["per_camera"]) or "cameras off"
        print(f"{key:16s} lateness p50 {r['lateness_p50_us']:.0f} p99 {r['lateness_p99_us']:.0f} us "
              f"(runs' p99 {', '.join(f'{v:.0f}' for v in r['runs_lateness_p99_us'])} us), "
              f"node CPU {r['node_cpu_pct']:.0f} %, {cams}")
    for what, ratio in goal_ratios(res):
        print(f"goal 20 Hz, {what}: lateness p99 on/off {ratio:.2f}x, "
              f"{'met' if ratio <= GOAL_RATIO else 'NOT met'} (<= {GOAL_RATIO}x)")
    print(json.dumps(res))
    print(f"reproduce: .venv/bin/python bench/camera_bench.py --seconds {a.seconds:g} --pairs {a.pairs}")


if __name__ == "__main__":
    main()
