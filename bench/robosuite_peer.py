"""The robosuite 1.5.2 peer for bench/run_all.py (runs in .venv-robosuite, see setup_peers.sh).

  step:    PandaOmron in Lift, default composite controller (HYBRID_MOBILE_BASE, arm OSC_POSE),
           control_freq 20 (25 substeps of 0.002 s): wall time of env.step with a zero action.
  episode: a plain robosuite Python loop on the same task as our lockstep demo (reach the
           object, close, lift 10 cm, hold) with a scripted P policy on the observations:
           ticks/s of obs -> policy -> env.step, and whether the object was lifted.
Prints one JSON line.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np
import robosuite as suite
from robosuite.controllers import load_composite_controller_config


def make_env():
    config = load_composite_controller_config(robot="PandaOmron")
    return suite.make("Lift", robots="PandaOmron", controller_configs=config, has_renderer=False,
                      has_offscreen_renderer=False, use_camera_obs=False, control_freq=20, ignore_done=True,
                      horizon=100000)


def bench_step(steps: int) -> dict:
    env = make_env()
    env.reset()
    action = np.zeros(env.action_dim)
    action[-1] = -1.0  # mode flag: arm (robosuite's default)
    for _ in range(10):  # warm-up: numba compiles robosuite's controller math on the first steps
        env.step(action)
    times = []
    for _ in range(steps):
        t = time.perf_counter_ns()
        env.step(action)
        times.append(time.perf_counter_ns() - t)
    times.sort()
    return {"steps": steps, "action_dim": int(env.action_dim), "control_freq": env.control_freq,
            "substeps": int(round(1 / env.control_freq / env.model_timestep)),
            "median_us": statistics.median(times) / 1e3, "p99_us": times[int(0.99 * len(times))] / 1e3,
            "controller": env.robots[0].composite_controller.name if hasattr(env.robots[0], "composite_controller") else "?"}


def bench_episode(max_steps: int) -> dict:
    env = make_env()
    obs = env.reset()
    for _ in range(10):  # warm-up (numba), as in bench_step; the object settles
        obs, _, _, _ = env.step(np.r_[np.zeros(env.action_dim - 1), -1.0])
    z0 = obs["cube_pos"][2]
    lo = env.robots[0]._action_split_indexes["right"][0]  # arm OSC slots 0-5 of the 12
    phase, close_left, lifted, steps, grasp = "ALIGN", 12, 0.0, 0, None
    t0 = time.perf_counter()
    for steps in range(1, max_steps + 1):  # noqa: B007  (the count is reported after the loop)
        eef, cube = obs["robot0_eef_pos"], obs["cube_pos"]
        target = cube + {"ALIGN": [0, 0, 0.10], "DESCEND": [0, 0, 0.0], "CLOSE": [0, 0, 0.0], "LIFT": [0, 0, 0.15],
                         "HOLD": [0, 0, 0.15]}[phase]
        if phase in ("LIFT", "HOLD"):
            target = grasp + [0, 0, 0.15]
        err = target - eef
        action = np.zeros(env.action_dim)
        action[lo:lo + 3] = np.clip(err / 0.05, -0.5, 0.5)
        action[-2] = 1.0 if phase in ("CLOSE", "LIFT", "HOLD") else -1.0  # gripper
        action[-1] = -1.0
        obs, _, _, _ = env.step(action)
        lifted = max(lifted, obs["cube_pos"][2] - z0)
        if phase == "ALIGN" and np.linalg.norm(err) < 0.01:
            phase = "DESCEND"
        elif phase == "DESCEND" and np.linalg.norm(err) < 0.005:
            phase, grasp = "CLOSE", eef.copy()
        elif phase == "CLOSE":
            close_left -= 1
            phase = "LIFT" if close_left == 0 else phase
        elif phase == "LIFT" and np.linalg.norm(err) < 0.01:
            phase, hold_left = "HOLD", 40
        elif phase == "HOLD":
            hold_left -= 1
            if hold_left == 0:
                break
    wall = time.perf_counter() - t0
    return {"ticks": steps, "wall_s": wall, "ticks_per_s": steps / wall, "speed_x_real_time": steps / 20 / wall,
            "lift_m": float(lifted), "phase": phase}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("mode", choices=["step", "episode"])
    ap.add_argument("--steps", type=int, default=400)
    a = ap.parse_args()
    out = bench_step(a.steps) if a.mode == "step" else bench_episode(a.steps)
    out["robosuite"] = suite.__version__
    import mujoco
    out["mujoco"] = mujoco.__version__
    print(json.dumps(out))


if __name__ == "__main__":
    main()
