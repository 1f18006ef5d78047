"""OpenRalEnv: the HAL node as a Gymnasium env with robosuite 1.5 PandaOmron's conventions.

  from openral_client.env import OpenRalEnv
  with OpenRalEnv(seed_base=0) as env:          # starts a lockstep MuJoCo node on a fresh domain
      obs, info = env.reset(seed=1)
      obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

Actions: robosuite PandaOmron's 12-D composite action in [-1, 1] (robot.yaml's layout
`robosuite_panda_omron`: arm OSC delta 0-5, torso 6, base forward/side/yaw 7-9, gripper 10
with +1 closed, mode flag 11), clipped to [-1, 1] as robosuite's controllers clip their input,
split by the slot dispatcher into the typed chunks of one trace. The panda_mobile has no torso
and no base/arm mode switch: slots 6 and 11 are accepted and ignored (robosuite's defaults, 0
and -1, are what the node does).

Observations: openral_client.observation (robosuite keys and conventions), plus
`<camera>_image` for every camera the node publishes (auto-detected).

Lockstep node: step() sends one trace and returns the observation of the tick that applied it.
Real-time node: step() sends one trace and waits for the tick that applied it, so a loop of
step() runs at the node's tick rate. reset() is the node's episode reset (topic
openral/hal/reset); a node without it runs one episode, and a second reset() raises.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from openral_client import process
from openral_client.base_response import apply_to_action as with_robosuite_base
from openral_client.dispatcher import Dispatcher
from openral_client.observation import OBJECT_KEYS, VECTOR_KEYS, observation
from openral_client.tasks import Task
from openral_client.ticks import NodeError, TickReader

ROBOT_YAML = process.REPO / "config" / "panda_mobile" / "robot.yaml"
LAYOUT = "robosuite_panda_omron"
RESULT_DONE = 1  # ResetRequest.RESULT_DONE (the build's openral_reset_results names them all)


class OpenRalEnv(gym.Env):
    """A panda_mobile HAL node as a Gymnasium env (see the module doc)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(self, *, client=None, build_dir=None, domain: int | None = None, namespace: str = "/",
                 backend: str = "mujoco", rate: int = 20, lockstep: bool = True, node_args=(),
                 task: str | Path | Task | None = "pick_kettle", cameras="auto", image_convention: str = "opencv",
                 robot_yaml: Path | str = ROBOT_YAML, render_mode: str | None = None, timeout: float = 10.0,
                 node_log: Path | str | None = None, base_response: str = "direct") -> None:
        """client None: start a node (`backend`, `rate`, `lockstep`, `node_args`) on `domain`
        (None: process.fresh_domain()) through openral_client.process, stopped by close().
        client given: drive that HalClient's node (`lockstep` must say how it runs).
        cameras: "auto" (every camera/<name>/image_raw the node publishes; a node the env starts
        renders node.yaml's selection), a list of names (rendered and read), or () (none: a
        node the env starts renders none, which saves its rendering time).
        image_convention: "opencv" (row 0 at the top, as ROS images) or "opengl" (flipped, as
        robosuite's default macros.IMAGE_CONVENTION).
        base_response: "direct" (the node's base tracks the commanded twist) or "robosuite"
        (each twist component less robosuite 1.5 Omron base's friction dead band, so a policy
        trained there gets its base motion; openral_client.base_response)."""
        super().__init__()
        process.use_loopback_dds()
        self.lockstep = lockstep
        self.timeout = timeout
        self.render_mode = render_mode
        self.namespace = namespace
        self.task = task if isinstance(task, Task) or task is None else Task.load(task)
        if image_convention not in ("opencv", "opengl"):
            raise ValueError("image_convention is 'opencv' or 'opengl'")
        self._flip = image_convention == "opengl"
        if base_response not in ("direct", "robosuite"):
            raise ValueError("base_response is 'direct' or 'robosuite'")
        self.dispatcher = Dispatcher.from_robot_yaml(robot_yaml, LAYOUT, check_constants=False)
        base = next(s for s in self.dispatcher.layout.slices if s.source == "body_twist")
        self._base_slots = (base.start, base.scale) if base_response == "robosuite" else None
        self._recorder = None
        self._stack = contextlib.ExitStack()
        self._proc = None
        self._log_path = None
        try:
            if client is None:
                client = self._start(build_dir, domain, backend, rate, lockstep, tuple(node_args), node_log,
                                     _node_cameras(cameras))
            self.client = client
            self._link = TickReader(client, namespace)
            self._link.wait_first_tick(self.timeout, self._alive)
            self._link.open_cameras(cameras, self.timeout, self._alive)
        except BaseException:
            self._stack.close()
            raise
        self.cameras = list(self._link.cameras)
        self.has_object = self._link.has_object
        status = self._link.status
        self._trace = int(status.last_applied_trace_id)
        self._request = int(getattr(status, "reset_request_id", 0))
        self.reset_supported = self._link.reset_writer is not None
        self._counters = _counters(status)
        self._steps_since_start = 0
        self.episode_id = int(getattr(status, "episode_id", 0))
        self.tick, self.sim_time_ns = int(status.tick), int(status.sim_time_ns)  # the last observation's
        self._check = None
        self._last_obs = None

        self.action_space = spaces.Box(-1.0, 1.0, shape=(self.dispatcher.size,), dtype=np.float32)
        obs_spaces = {k: spaces.Box(-np.inf, np.inf, shape=(n,), dtype=np.float64) for k, n in VECTOR_KEYS.items()}
        if self.has_object:
            obs_spaces.update({k: spaces.Box(-np.inf, np.inf, shape=(n,), dtype=np.float64)
                               for k, n in OBJECT_KEYS.items()})
        for name, (h, w) in self._link.camera_shapes.items():
            obs_spaces[f"{name}_image"] = spaces.Box(0, 255, shape=(h, w, 3), dtype=np.uint8)
        self.observation_space = spaces.Dict(obs_spaces)

    @property
    def recorder(self):
        """A BagRecorder (openral_client.bag) that gets, from the next reset() on, the chunks
        each step sends and everything the node publishes (cameras included); None: off."""
        return self._recorder

    @recorder.setter
    def recorder(self, value) -> None:
        self._recorder = value
        self._link.recording = value is not None

    @property
    def trace_id(self) -> int:
        """The last trace step() sent (ids keep increasing across episodes, as the node needs)."""
        return self._trace

    @property
    def stale_images(self) -> int:
        """Observations so far whose image of some camera was not the tick's own (skipped by a
        real-time node's renderer): the newest earlier frame stood in."""
        return self._link.stale_images

    # --- node life -------------------------------------------------------------------------
    def _start(self, build_dir, domain, backend, rate, lockstep, node_args, node_log, cameras):
        from openral_client.client import HalClient

        domain = process.fresh_domain() if domain is None else domain
        args = ["--backend", backend, "--rate", str(rate), "--namespace", self.namespace]
        if lockstep:
            # A trace's chunks are written back to back; a generous wait keeps a busy host from
            # splitting one into a partial trace.
            args += ["--lockstep", "--lockstep-wait", "1.0"]
        if node_log is None:
            fd, node_log = tempfile.mkstemp(prefix="openral-env-node-", suffix=".log")
            os.close(fd)
            self._stack.callback(lambda p=node_log: Path(p).unlink(missing_ok=True))
        self._log_path = Path(node_log)
        log = self._stack.enter_context(open(self._log_path, "w"))
        self._proc = self._stack.enter_context(process.hal_node(build_dir, domain, *args, *node_args, stdout=log,
                                                                cameras=cameras))
        client = HalClient(domain, namespace=self.namespace)
        self._stack.callback(client.close)
        client.wait_matched(timeout=self.timeout)
        self.domain = domain
        return client

    def _alive(self) -> None:
        if self._proc is not None and self._proc.poll() is not None:
            raise NodeError(f"the node exited with {self._proc.returncode}: {self.node_log_tail()}")

    def node_log_tail(self, n: int = 2000) -> str:
        if self._log_path is None or not self._log_path.exists():
            return "(no node log: the env did not start the node)"
        return self._log_path.read_text(errors="replace")[-n:]

    def close(self) -> None:
        self._stack.close()
        super().close()

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # --- Gymnasium API ---------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """The node's episode reset, drawn from `seed` (None: the next draw of the env's own
        generator, which reset(seed=...) seeds). options["initial_state"] = {"base_pose": [x,
        y, yaw], "arm_joints": [7], "object_pose": [x, y, z, qx, qy, qz, qw]} sets the state
        instead of drawing it. @return (obs, info)."""
        super().reset(seed=seed)
        node_seed = int(seed) if seed is not None else int(self.np_random.integers(0, 2**63 - 1))
        if self.reset_supported:
            status = self._node_reset(node_seed, (options or {}).get("initial_state"))
            stamp = int(status.episode_start_ns)
        else:
            if self._steps_since_start or (options or {}).get("initial_state"):
                raise NodeError("this node has no episode reset (no openral/hal/reset in its build): "
                                "the env runs one episode, from the node's initial state")
            status = self._link.status
            stamp = int(status.sim_time_ns)
        self._link.forget_before(stamp)  # a bag holds this episode, from its first tick
        obs = self._observation(stamp)
        self._check = self.task.checker() if self.task else None
        if self._check:
            self._check.update(obs)
        self._counters = self._episode_counters = _counters(self._link.status)
        self._last_obs = obs
        self._episode_start_ns, self._episode_steps, self._stale0 = stamp, 0, self._link.stale_images
        self.episode_id = int(getattr(status, "episode_id", 0))
        self.tick, self.sim_time_ns = int(status.tick), stamp
        return obs, {"seed": node_seed}

    def step(self, action):
        a = np.clip(np.asarray(action, dtype=np.float64).reshape(-1), -1.0, 1.0)
        if a.shape != (self.dispatcher.size,):
            raise ValueError(f"action of shape {np.shape(action)}: expected ({self.dispatcher.size},)")
        if self._check is None and self.task is not None:
            raise gym.error.ResetNeeded("call reset() before step()")
        if self._base_slots is not None:
            a = with_robosuite_base(a, *self._base_slots)
        trace = self.dispatcher.dispatch(a)
        self._trace += 1
        seen = int(self._link.status.sim_time_ns)
        record = (lambda topic, sample: self._recorder.write_chunk(topic, sample, seen)) if self._recorder else None
        trace.send(self.client, self._trace, on_write=record)
        status = self._link.wait_status(lambda s: s.last_applied_trace_id >= self._trace, self.timeout, self._alive)
        self._steps_since_start += 1
        obs = self._observation(int(status.sim_time_ns))
        terminated = truncated = False
        reward = 0.0
        if self._check is not None:
            self._check.update(obs)
            terminated, truncated = self._check.terminated, self._check.truncated
            reward = 1.0 if self._check.success else 0.0
        counters = _counters(status)
        self._episode_steps += 1
        self.tick, self.sim_time_ns = int(status.tick), int(status.sim_time_ns)
        # Relative to the episode, so the same seed and actions give the same info (Gymnasium's
        # determinism check); the node's absolute tick, stamp and trace id are attributes.
        info = {"episode_step": self._episode_steps, "episode_time_ns": self.sim_time_ns - self._episode_start_ns,
                "dropped": _delta(counters["dropped"], self._counters["dropped"]),
                "dropped_episode": _delta(counters["dropped"], self._episode_counters["dropped"]),
                **{k: v - self._counters.get(k, 0) for k, v in counters.items() if k != "dropped"},
                "watchdog_tripped": bool(status.watchdog_tripped),
                "stale_images": self._link.stale_images - self._stale0}
        if self._check is not None:
            info.update({"success": self._check.success, "failure": self._check.failure,
                         "task_progress": dict(self._check.best)})
        self._counters = counters
        self._last_obs = obs
        return obs, reward, terminated, truncated, info

    def render(self):
        """The first camera's image of the last observation (render_mode "rgb_array"), or None."""
        if self.render_mode != "rgb_array" or self._last_obs is None or not self.cameras:
            return None
        return self._last_obs[f"{self.cameras[0]}_image"]

    # --- internals -------------------------------------------------------------------------
    def _node_reset(self, seed: int, initial_state: dict | None):
        link = self._link
        if not self.lockstep and not link.status.watchdog_tripped:
            # A real-time node resets only while its watchdog holds the robot: stay silent
            # until it does (command_timeout after the last trace).
            link.wait_status(lambda s: s.watchdog_tripped, self.timeout, self._alive)
        self._request += 1
        link.send_reset(self._request, seed, initial_state)
        status = link.wait_status(lambda s: s.reset_request_id >= self._request, self.timeout, self._alive)
        if status.last_reset_result != RESULT_DONE:
            from openral_reset_results import NAMES

            raise NodeError(f"the node refused reset {self._request}: "
                            f"{NAMES.get(status.last_reset_result, status.last_reset_result)}")
        return status

    def _observation(self, stamp: int) -> dict:
        js, ee, obj, images = self._link.tick(stamp, self.timeout, self._alive, exact_images=self.lockstep)
        if self._recorder is not None:
            self._link.record(self._recorder, stamp)
        if self._flip:
            images = {k: v[::-1].copy() for k, v in images.items()}
        return observation(js, ee, obj if self.has_object else None, images)


def _node_cameras(cameras) -> str | None:
    """The --cameras of a node the env starts: "auto" renders node.yaml's selection, () none."""
    if cameras == "auto":
        return None
    return ",".join(cameras) if cameras else "none"


def _delta(now: dict, then: dict) -> dict:
    """The reasons whose count changed, by how much."""
    return {k: v - then.get(k, 0) for k, v in now.items() if v != then.get(k, 0)}


def _counters(status) -> dict:
    """The node's loss counters in a status: drops by reason, and every other *dropped* /
    *skipped* / *lost* count it has (e.g. tick records the publisher missed, frames not rendered)."""
    from openral_client.client import DROP_REASONS

    out: dict = {"dropped": {DROP_REASONS[i]: int(n) for i, n in enumerate(status.dropped) if i < len(DROP_REASONS)}}
    for name in vars(status):
        if name != "dropped" and any(w in name for w in ("dropped", "skipped", "lost")):
            value = getattr(status, name)
            if isinstance(value, int):
                out[name] = value
            elif isinstance(value, (list, tuple)) and all(isinstance(v, int) for v in value):
                out[name] = int(sum(value))
    return out
