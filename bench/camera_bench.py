"""The cameras' cost on the node: tick lateness, node CPU, frames rendered and delivered.

For each (tick rate, camera rate) the MuJoCo node runs real-time for `--seconds` with cameras off
and with two 128² cameras (robot0_eye_in_hand, robot0_agentview_left); a client subscribes to
both image topics. Reported: tick lateness p50/p99 (the node's own histogram), node CPU [% of
one core], frames/s each camera published and skipped (HalStatus), and the share of the frames
due that the subscriber received. Goals: lateness p99 with the cameras on within 1.2x of off at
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

from openral_client import process  # noqa: E402
from openral_client.cameras import CameraReader  # noqa: E402
from openral_client.client import HalClient  # noqa: E402

CAMERAS = ("robot0_eye_in_hand", "robot0_agentview_left")


def cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def config_with_camera_rate(rate_hz: float, tmp: Path) -> Path:
    """node.yaml + robot.yaml copies whose cameras run at `rate_hz`."""
    robot = (REPO / "config" / "panda_mobile" / "robot.yaml").read_text()
    robot = robot.replace("model: ../../sim_backend", f"model: {REPO}/sim_backend").replace(
        "rate_hz: 20}", f"rate_hz: {rate_hz:g}}}")
    (tmp / "robot.yaml").write_text(robot)
    node = (REPO / "config" / "panda_mobile" / "node.yaml").read_text()
    (tmp / "node.yaml").write_text(node.replace("robot_description: robot.yaml", f"robot_description: {tmp}/robot.yaml"))
    return tmp / "node.yaml"


def run(build: Path, domain: int, rate: int, seconds: float, cameras: bool, camera_rate: float) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        config = config_with_camera_rate(camera_rate, Path(tmp))
        proc = process.start_node(build, domain, "--config", str(config), "--backend", "mujoco", "--rate", str(rate),
                                  "--duration", str(seconds + 3), cameras=",".join(CAMERAS) if cameras else "none")
        client = HalClient(domain)
        readers = [CameraReader(client.participant, n, history=256) for n in CAMERAS] if cameras else []
        try:
            client.wait_status(lambda s: s.tick > rate)  # a second in: GL set up, readers matched
            first, cpu0, t0 = client.latest_status(), cpu_seconds(proc.pid), time.monotonic()
            for r in readers:
                r.poll()
                r.frames.images.clear()
            while time.monotonic() - t0 < seconds:
                for r in readers:
                    r.poll()
                time.sleep(0.05)
            last, cpu1, t1 = client.latest_status(), cpu_seconds(proc.pid), time.monotonic()
            for r in readers:
                r.poll()
        finally:
            client.close()
            process.stop_node(proc)
    wall = t1 - t0
    out = {"rate_hz": rate, "camera_rate_hz": camera_rate if cameras else 0, "cameras": len(readers),
           "seconds": wall, "ticks": last.tick - first.tick,
           "lateness_p50_us": last.lateness_p50_ns / 1e3, "lateness_p99_us": last.lateness_p99_ns / 1e3,
           "lateness_max_us": last.lateness_max_ns / 1e3, "overruns": last.overruns,
           "node_cpu_pct": 100 * (cpu1 - cpu0) / wall, "per_camera": []}
    due = (last.tick - first.tick) * camera_rate / rate
    for i, r in enumerate(readers):
        rendered = last.frames_rendered[i] - first.frames_rendered[i]
        skipped = last.frames_skipped[i] - first.frames_skipped[i]
        out["per_camera"].append({"name": r.name, "frames_per_s": rendered / wall, "skipped_per_s": skipped / wall,
                                  "delivered_pct": 100 * min(len(r.frames.images), due) / due if due else 0.0})
    return out


def measure(build: Path, domain: int, seconds: float) -> dict:
    res = {}
    for rate, camera_rate in ((20, 20), (100, 20), (100, 100)):
        for cams in (False, True):
            if camera_rate == 100 and not cams:
                continue  # the same as (100, 20) off
            key = f"{rate}Hz_{'cams' + str(camera_rate) if cams else 'off'}"
            res[key] = run(build, domain, rate, seconds, cams, camera_rate)
            domain += 1
    return res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.environ.get("OPENRAL_BUILD_DIR", str(REPO / "build")))
    ap.add_argument("--domain", type=int, default=190)
    ap.add_argument("--seconds", type=float, default=20)
    a = ap.parse_args()
    res = measure(Path(a.build), a.domain, a.seconds)
    for key, r in res.items():
        cams = ", ".join(f"{c['name']} {c['frames_per_s']:.1f}/s (skipped {c['skipped_per_s']:.1f}/s, "
                         f"delivered {c['delivered_pct']:.1f} %)" for c in r["per_camera"]) or "cameras off"
        print(f"{key:16s} lateness p50 {r['lateness_p50_us']:.0f} p99 {r['lateness_p99_us']:.0f} us, "
              f"node CPU {r['node_cpu_pct']:.0f} %, {cams}")
    print(json.dumps(res))
    print("reproduce: .venv/bin/python bench/camera_bench.py --seconds", a.seconds)


if __name__ == "__main__":
    main()
