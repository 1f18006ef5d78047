"""The policy loop against its floors, side by side in one run: steps per
second of

  floor          openral_hal.MujocoBackend.step in-process, robosuite's 12-D action, 20 Hz (25 substeps)
  env            OpenRalEnv.step on a lockstep 20 Hz node over DDS (one openral_hal.PolicyLink), no cameras
  render floor   the same physics step plus two 128x128 renders (bench_camera_render's node-default row of
                 the scene the node renders)
  env cameras    OpenRalEnv.step with two 128x128 cameras (node.yaml's), each step's frames in the observation
  vector K=2     OpenRalVectorEnv with 2 nodes, total env steps per second, against one env's
  links K=2      the vector env's two PolicyLinks alone (send both traces, await both ticks), against one
                 link's: the transport's own ceiling for the vector env on this host

Rounds of `--steps` steps, the median round. Within a round the loops compared take turns every
`--block` steps (the floor and the env; the vector env and one env), so both see the same seconds
of the host: this VM's speed moves by tens of percent from one second to the next, and loops
timed a round apart compare that, not themselves. Beside the rates, the CPU time each step costs (the floor's process;
the env's Python process, its Cyclone threads included, and its node), which a loaded host
inflates far less than wall time: floor CPU / (env Python + node CPU) bounds what the serial
lockstep loop can reach against the floor on a quiet host, and the vector env's CPU per env step
(its process and both nodes) bounds K = 2: cores / that CPU is its rate with every core busy.

  .venv/bin/python bench/env_step.py [--steps 300] [--rounds 3] [--block 10] [--json out/env_step.json]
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


class Floor:
    """openral_hal.MujocoBackend stepped in-process with ACTION: the physics floor."""

    def __init__(self) -> None:
        import openral_hal as hal

        d = hal.RobotDescription.load(str(REPO / "config" / "panda_mobile" / "robot.yaml"))
        self.backend = hal.MujocoBackend(d, LAYOUT, 50_000_000)
        self.action = hal.EnvAction(ACTION)
        self.backend.step(self.action)

    def run(self, steps: int, cpu: list) -> float:
        """@return the wall time of `steps` steps; their CPU time [s] is added to cpu[0]."""
        step, action = self.backend.step, self.action
        c0, t0 = time.process_time(), time.perf_counter()
        for _ in range(steps):
            step(action)
        cpu[0] += time.process_time() - c0
        return time.perf_counter() - t0


def timed(loop, nodes: list[int], cpu: list) -> float:
    """Run loop(); its CPU time [s] is added: this process' (every thread) to cpu[0], the `nodes`'
    processes' to cpu[1]. @return its wall time."""
    c0, n0, t0 = time.process_time(), sum(map(cpu_seconds, nodes)), time.perf_counter()
    loop()
    wall = time.perf_counter() - t0
    cpu[0] += time.process_time() - c0
    cpu[1] += sum(map(cpu_seconds, nodes)) - n0
    return wall


class EnvLoop:
    """An OpenRalEnv stepped with ACTION; cpu: [Python process, node] seconds."""

    def __init__(self, env) -> None:
        self.env = env
        env.step(ACTION)

    def run(self, steps: int, cpu: list) -> float:
        env = self.env

        def loop() -> None:
            for _ in range(steps):
                env.step(ACTION)

        return timed(loop, [env._proc.pid], cpu)


class VectorLoop:
    """An OpenRalVectorEnv stepped with ACTION in every env; run() counts env steps."""

    def __init__(self, envs) -> None:
        self.envs = envs
        self.actions = np.tile(ACTION, (envs.num_envs, 1))
        envs.step(self.actions)

    def run(self, steps: int, cpu: list) -> float:
        envs, actions = self.envs, self.actions

        def loop() -> None:
            for _ in range(steps // envs.num_envs):
                envs.step(actions)

        return timed(loop, [e._proc.pid for e in envs.envs], cpu)


class BareLinks:
    """The vector env's transport alone: each env's openral_hal.PolicyLink sent its trace, then
    every link's tick awaited, no observation, info or Gymnasium (the most a vector env of these
    nodes can reach on this host); run() counts env steps."""

    def __init__(self, envs) -> None:
        self.envs = list(envs)

    def run(self, steps: int, cpu: list) -> float:
        envs = self.envs
        t0 = time.perf_counter()
        for _ in range(steps // len(envs)):
            for e in envs:
                e._trace += 1
                e.link.send(ACTION, e._trace)
            for e in envs:
                s = e.link.wait_status("applied", e._trace, 10.0)
                if s is None or e.link.wait_tick(s.sim_time_ns, 10.0) is None:
                    raise RuntimeError(f"no tick for trace {e._trace}")
        return time.perf_counter() - t0


def interleaved(loops: dict, steps: int, rounds: int, block: int) -> tuple[dict, dict]:
    """Rounds of `steps` steps of each loop, taken in turns of `block` steps: every loop sees the
    same seconds of the host (this VM's speed moves by tens of percent within a second).
    @return (steps/s of each round, CPU seconds per step of each round) by loop name."""
    rates: dict[str, list[float]] = {k: [] for k in loops}
    cpus: dict[str, list[list[float]]] = {k: [] for k in loops}
    for _ in range(rounds):
        wall = dict.fromkeys(loops, 0.0)
        cpu = {k: [0.0, 0.0] for k in loops}
        for _ in range(max(1, steps // block)):
            for k, loop in loops.items():
                wall[k] += loop.run(block, cpu[k])
        n = max(1, steps // block) * block
        for k in loops:
            rates[k].append(n / wall[k])
            cpus[k].append([c / n for c in cpu[k]])
    return rates, cpus


def measure(build: Path, steps: int, rounds: int, block: int = 10) -> dict:
    from openral_client.env import OpenRalEnv
    from openral_client.vector_env import OpenRalVectorEnv

    kw = {"build_dir": build, "task": None, "timeout": 30.0}  # a loaded host starts a camera node slowly
    with OpenRalEnv(cameras=(), **kw) as env, OpenRalEnv(**kw) as cams:
        env.reset(seed=0)
        cams.reset(seed=0)
        rates, cpus = interleaved({"floor": Floor(), "env": EnvLoop(env)}, steps, rounds, block)
        cam_rates, _ = interleaved({"env_cameras": EnvLoop(cams)}, steps // 4, rounds, steps // 4)
        rates.update(cam_rates)
        n_cams = len(cams.cameras)
    envs = OpenRalVectorEnv(num_envs=2, cameras=(), **kw)
    try:
        envs.reset(seed=0)
        with OpenRalEnv(cameras=(), **kw) as one:
            one.reset(seed=0)
            vec, vec_cpus = interleaved({"vector2": VectorLoop(envs), "env_beside_vector": EnvLoop(one),
                                  "links2": BareLinks(envs.envs), "link_beside_links": BareLinks([one])}, steps,
                                 rounds, 2 * block)
            rates.update(vec)
    finally:
        envs.close()
    cpu = {"floor": [c[0] * 1e6 for c in cpus["floor"]], "python": [c[0] * 1e6 for c in cpus["env"]],
           "node": [c[1] * 1e6 for c in cpus["env"]],
           "vector2": [(c[0] + c[1]) * 1e6 for c in vec_cpus["vector2"]]}
    frame_ms, scene = render_ms(build)
    med = {k: statistics.median(v) for k, v in rates.items()}
    ratio = [e / f for e, f in zip(rates["env"], rates["floor"])]
    cpu_us = {k: statistics.median(v) for k, v in cpu.items()}
    render_floor = 1.0 / (1.0 / med["floor"] + n_cams * frame_ms / 1e3)
    return {
        "steps": steps, "rounds": rounds, "cores": os.cpu_count(), "load_avg": os.getloadavg()[0],
        "rounds_steps_per_s": rates, "median_steps_per_s": med, "cameras": n_cams, "render_128_ms": frame_ms,
        "render_scene": scene,
        "render_floor_steps_per_s": render_floor,
        "block": block,
        "env_vs_floor": statistics.median(ratio), "env_vs_floor_rounds": ratio,
        "env_cameras_vs_render_floor": med["env_cameras"] / render_floor,
        "vector2_vs_one_env": statistics.median(
            v / e for v, e in zip(rates["vector2"], rates["env_beside_vector"])),
        "links2_vs_one_link": statistics.median(
            v / e for v, e in zip(rates["links2"], rates["link_beside_links"])),
        "cpu_us_per_step": cpu_us,
        # With every core busy all the time, K = 2 can step no faster than cores / (its CPU per
        # env step, policy process and both nodes): the most it can reach on this host.
        "vector2_cpu_bound_vs_one_env": statistics.median(
            os.cpu_count() / (us * 1e-6) / e for us, e in zip(cpu["vector2"], rates["env_beside_vector"])),
        "floor_cpu_vs_env_cpu": cpu_us["floor"] / (cpu_us["python"] + cpu_us["node"]),
    }


def print_table(r: dict) -> None:
    m = r["median_steps_per_s"]
    print(f"policy loop vs its floors: {r['steps']} steps x {r['rounds']} rounds (median), in turns of "
          f"{r['block']} steps, 20 Hz lockstep, "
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
    print(f"| its transport alone: 2 links sent, then both ticks awaited | {m['links2']:.0f} | "
          f"{r['links2_vs_one_link']:.2f}x one link's ({m['link_beside_links']:.0f}) |")
    c = r["cpu_us_per_step"]
    print(f"CPU per step [us]: floor {c['floor']:.0f}; env: Python {c['python']:.0f} (Cyclone threads included) + node "
          f"{c['node']:.0f}; floor / env = {r['floor_cpu_vs_env_cpu']:.2f}")
    print(f"K = 2: {c['vector2']:.0f} us of CPU per env step (its Python process and both nodes), so with all "
          f"{r['cores']} cores busy it would reach {r['vector2_cpu_bound_vs_one_env']:.2f}x one env's rate at most")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.environ.get("OPENRAL_BUILD_DIR", str(REPO / "build")))
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--block", type=int, default=10, help="steps of one loop before the other's turn")
    ap.add_argument("--json", type=Path, default=None)
    a = ap.parse_args()
    r = measure(Path(a.build), a.steps, a.rounds, a.block)
    print_table(r)
    print(f"reproduce: .venv/bin/python bench/env_step.py --steps {a.steps} --rounds {a.rounds} --block {a.block}")
    if a.json:
        a.json.write_text(json.dumps(r, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
