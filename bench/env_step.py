"""The policy loop against its floors, side by side in one run: steps per
second of

  floor          openral_hal.MujocoBackend.step in-process, robosuite's 12-D action, 20 Hz (25 substeps)
  env            OpenRalEnv.step on a lockstep 20 Hz node over DDS (one openral_hal.PolicyLink), no cameras
  render floor   the same physics step plus two 128x128 renders (bench_camera_render's node-default row of
                 the scene the node renders)
  env cameras    OpenRalEnv.step with two 128x128 cameras (node.yaml's), each step's frames in the observation
  vector K=2     OpenRalVectorEnv with 2 nodes, total env steps per second, against one env's

Rounds of `--steps` steps, the median round; the variants take turns round by round, so each sees
the load of the same minutes. Beside the rates, the CPU time each step costs (the floor's process;
the env's Python process, its Cyclone threads included, and its node), which a loaded host
inflates far less than wall time: floor CPU / (env Python + node CPU) bounds what the serial
lockstep loop can reach against the floor on a quiet host.

  .venv/bin/python bench/env_step.py [--steps 300] [--rounds 3] [--json out/env_step.json]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
os.environ["CYCLONEDDS_URI"] = (REPO / "config" / "cyclonedds-loopback.xml").as_uri()

import cpp_bench  # noqa: E402
import numpy as np  # noqa: E402
from node_latency import cpu_seconds  # noqa: E402

ACTION = np.array([0.0, 0.0, 0.2, 0.0, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0, 1.0, -1.0])
LAYOUT = "robosuite_panda_omron"


def physics_floor(steps: int, cpu: list | None = None) -> float:
    import openral_hal as hal

    d = hal.RobotDescription.load(str(REPO / "config" / "panda_mobile" / "robot.yaml"))
    backend = hal.MujocoBackend(d, LAYOUT, 50_000_000)
    action = hal.EnvAction(ACTION)
    backend.step(action)
    c0, t0 = time.process_time(), time.perf_counter()
    for _ in range(steps):
        backend.step(action)
    rate = steps / (time.perf_counter() - t0)
    if cpu is not None:
        cpu.append((time.process_time() - c0) / steps * 1e6)
    return rate


def render_ms(build: Path) -> tuple[float, str]:
    """Median ms of one 128x128 frame at the node's default quality (bench_camera_render), of the
    scene the node renders: robosuite's look where it is installed (node.yaml camera_render.scene),
    else the model's own primitives. @return (ms, scene)."""
    rows = {r["scene"]: r["median_ms"] for r in cpp_bench.results(build / "bench" / "bench_camera_render", "20",
                                                                  timeout=600)
            if r["shadow_size"] == 0 and r["multisamples"] == 0 and (r["width"], r["height"]) == (128, 128)}
    for scene in ("robosuite", "primitive"):
        if scene in rows:
            return rows[scene], scene
    raise RuntimeError(f"bench_camera_render gave no node-default 128x128 result: {rows}")


def env_rate(env, steps: int, cpu: dict | None = None) -> float:
    env.step(ACTION)
    node = env._proc.pid
    c0, n0, t0 = time.process_time(), cpu_seconds(node), time.perf_counter()
    for _ in range(steps):
        env.step(ACTION)
    rate = steps / (time.perf_counter() - t0)
    if cpu is not None:
        cpu["python"].append((time.process_time() - c0) / steps * 1e6)  # every thread
        cpu["node"].append((cpu_seconds(node) - n0) / steps * 1e6)
    return rate


def vector_rate(envs, steps: int) -> float:
    actions = np.tile(ACTION, (envs.num_envs, 1))
    envs.step(actions)
    t0 = time.perf_counter()
    for _ in range(steps):
        envs.step(actions)
    return envs.num_envs * steps / (time.perf_counter() - t0)


def measure(build: Path, steps: int, rounds: int) -> dict:
    from openral_client.env import OpenRalEnv
    from openral_client.vector_env import OpenRalVectorEnv

    kw = {"build_dir": build, "task": None, "timeout": 30.0}  # a loaded host starts a camera node slowly
    rates: dict[str, list[float]] = {k: [] for k in ("floor", "env", "env_cameras", "vector2", "env_beside_vector")}
    cpu: dict[str, list[float]] = {"floor": [], "python": [], "node": []}
    with OpenRalEnv(cameras=(), **kw) as env, OpenRalEnv(**kw) as cams:
        env.reset(seed=0)
        cams.reset(seed=0)
        for _ in range(rounds):
            rates["floor"].append(physics_floor(steps, cpu["floor"]))
            rates["env"].append(env_rate(env, steps, cpu))
            rates["env_cameras"].append(env_rate(cams, steps // 4))
        n_cams = len(cams.cameras)
    envs = OpenRalVectorEnv(num_envs=2, cameras=(), **kw)
    try:
        envs.reset(seed=0)
        with OpenRalEnv(cameras=(), **kw) as one:
            one.reset(seed=0)
            for _ in range(rounds):
                rates["vector2"].append(vector_rate(envs, steps))
                rates["env_beside_vector"].append(env_rate(one, steps))
    finally:
        envs.close()
    frame_ms, scene = render_ms(build)
    med = {k: statistics.median(v) for k, v in rates.items()}
    cpu_us = {k: statistics.median(v) for k, v in cpu.items()}
    render_floor = 1.0 / (1.0 / med["floor"] + n_cams * frame_ms / 1e3)
    return {
        "steps": steps, "rounds": rounds, "cores": os.cpu_count(), "load_avg": os.getloadavg()[0],
        "rounds_steps_per_s": rates, "median_steps_per_s": med, "cameras": n_cams, "render_128_ms": frame_ms,
        "render_scene": scene,
        "render_floor_steps_per_s": render_floor,
        "env_vs_floor": med["env"] / med["floor"],
        "env_cameras_vs_render_floor": med["env_cameras"] / render_floor,
        "vector2_vs_one_env": med["vector2"] / med["env_beside_vector"],
        "cpu_us_per_step": cpu_us,
        "floor_cpu_vs_env_cpu": cpu_us["floor"] / (cpu_us["python"] + cpu_us["node"]),
    }


def print_table(r: dict) -> None:
    m = r["median_steps_per_s"]
    print(f"policy loop vs its floors: {r['steps']} steps x {r['rounds']} rounds (median), 20 Hz lockstep, "
          f"{r['cores']} cores, load {r['load_avg']:.1f}")
    print("| loop | steps/s | against the floor |")
    print("|---|---|---|")
    print(f"| in-process physics floor: `openral_hal.MujocoBackend.step`, 12-D action, 25 substeps | {m['floor']:.0f} | 1 |")
    print(f"| `OpenRalEnv.step` (lockstep node over a PolicyLink), no cameras | {m['env']:.0f} | {r['env_vs_floor']:.2f} |")
    print(f"| physics + {r['cameras']} x 128² render floor ({r['render_scene']} scene, {r['render_128_ms']:.1f} ms a frame) | "
          f"{r['render_floor_steps_per_s']:.0f} | 1 |")
    print(f"| `OpenRalEnv.step`, {r['cameras']} 128² cameras | {m['env_cameras']:.0f} | "
          f"{r['env_cameras_vs_render_floor']:.2f} |")
    print(f"| `OpenRalVectorEnv` K = 2, total | {m['vector2']:.0f} | {r['vector2_vs_one_env']:.2f}x one env's "
          f"({m['env_beside_vector']:.0f}) |")
    c = r["cpu_us_per_step"]
    print(f"CPU per step [us]: floor {c['floor']:.0f}; env: Python {c['python']:.0f} (Cyclone threads included) + node "
          f"{c['node']:.0f}; floor / env = {r['floor_cpu_vs_env_cpu']:.2f}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.environ.get("OPENRAL_BUILD_DIR", str(REPO / "build")))
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--json", type=Path, default=None)
    a = ap.parse_args()
    r = measure(Path(a.build), a.steps, a.rounds)
    print_table(r)
    print(f"reproduce: .venv/bin/python bench/env_step.py --steps {a.steps} --rounds {a.rounds}")
    if a.json:
        a.json.write_text(json.dumps(r, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
