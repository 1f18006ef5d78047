"""OpenRalEnv: the HAL node as a Gymnasium env with robosuite 1.5 PandaOmron's conventions.

  from openral_client.env import OpenRalEnv
  with OpenRalEnv() as env:                     # starts a lockstep MuJoCo node on a fresh domain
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
openral/hal/reset).

Transport: one openral_hal.PolicyLink (C++ on the project's Cyclone DDS, docs/design.md §16):
the trace is inverted from the flat action in C++ and every wait releases the GIL.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from openral_reset_results import RESULT_DONE

from openral_client import process
from openral_client.base_response import apply_to_action as with_robosuite_base
from openral_client.dispatcher import Layout
from openral_client.errors import NodeError
from openral_client.observation import OBJECT_KEYS, VECTOR_KEYS
from openral_client.tasks import Task

ROBOT_YAML = process.DATA / "config" / "panda_mobile" / "robot.yaml"
LAYOUT = "robosuite_panda_omron"
COUNTERS = ("publish_dropped", "drop_events_lost", "cmd_vel_dropped", "frames_skipped")  # besides `dropped`
_SLICE_S = 0.25  # a wait gives the node's process a look this often


class OpenRalEnv(gym.Env):
    """A panda_mobile HAL node as a Gymnasium env (see the module doc)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(self, *, link=None, build_dir=None, domain: int | None = None, namespace: str = "/",
                 backend: str = "mujoco", rate: int = 20, lockstep: bool = True, node_args=(),
                 task: str | Path | Task | None = "pick_kettle", cameras="auto", image_convention: str = "opencv",
                 robot_yaml: Path | str = ROBOT_YAML, render_mode: str | None = None, timeout: float = 10.0,
                 node_log: Path | str | None = None, base_response: str = "direct") -> None:
        """link None: start a node (`backend`, `rate`, `lockstep`, `node_args`) on `domain`
        (None: process.fresh_domain()) through openral_client.process, stopped by close(), and
        connect to it with an openral_hal.PolicyLink (enclave /policy).
        link given: drive that PolicyLink's node (`lockstep` must say how it runs); see
        OpenRalEnv.connect for a node that runs already.
        cameras: "auto" (every camera the node renders, from its status' camera_names; a node
        the env starts renders node.yaml's selection), a list of names (rendered and read), or
        () (none: a node the env starts renders none, which saves its rendering time).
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
        self._robot_yaml = Path(robot_yaml)
        self._stack = contextlib.ExitStack()
        self._proc = None
        self._log_path = None
        self._recorder = None
        try:
            if link is None:
                link = self._start(build_dir, domain, backend, rate, lockstep, tuple(node_args), node_log,
                                   _node_cameras(cameras))
            self.link = link
            status = self._first_tick()
            self._open_cameras(cameras, status)
        except BaseException:
            self._stack.close()
            raise
        from openral_hal import RobotDescription

        # The node's own parse of the layout (the link inverts it in C++); only its base slots here.
        layout = Layout.from_hal(RobotDescription.load(self._robot_yaml).layout(LAYOUT))
        base = next(s for s in layout.slices if s.source == "body_twist")
        self._base_slots = (base.start, base.scale) if base_response == "robosuite" else None
        self.has_object = self.link.has_object
        status = self.link.status
        self._trace = int(status.last_applied_trace_id)
        self._request = int(status.reset_request_id)
        self.reset_supported = True
        self._counters = _counters(status)
        self._steps_since_start = 0
        self.episode_id = int(status.episode_id)
        self.tick, self.sim_time_ns = int(status.tick), int(status.sim_time_ns)  # the last observation's
        self.stale_images = 0  # observations so far with an earlier tick's image of some camera
        self._check = None
        self._last_obs = None
        self._recorded: set = set()  # (key, stamp or tick) this episode's bag has
        self._held: list = []  # recorded samples of ticks after the last observation
        self.action_space = spaces.Box(-1.0, 1.0, shape=(self.link.action_size,), dtype=np.float32)
        obs_spaces = {k: spaces.Box(-np.inf, np.inf, shape=(n,), dtype=np.float64) for k, n in VECTOR_KEYS.items()}
        if self.has_object:
            obs_spaces.update({k: spaces.Box(-np.inf, np.inf, shape=(n,), dtype=np.float64)
                               for k, n in OBJECT_KEYS.items()})
        for name, (h, w) in self.camera_shapes.items():
            obs_spaces[f"{name}_image"] = spaces.Box(0, 255, shape=(h, w, 3), dtype=np.uint8)
        self.observation_space = spaces.Dict(obs_spaces)

    @classmethod
    def connect(cls, domain: int, namespace: str = "/", *, robot_yaml: Path | str = ROBOT_YAML, **kwargs):
        """An env on a node that runs already (on `domain`, under `namespace`)."""
        return cls(link=make_link(domain, namespace, robot_yaml, kwargs.get("timeout", 10.0)), domain=domain,
                   namespace=namespace, robot_yaml=robot_yaml, **kwargs)

    @property
    def recorder(self):
        """A BagRecorder (openral_client.bag) that gets, from the next reset() on, the chunks
        each step sends and everything the node publishes (cameras included); None: off."""
        return self._recorder

    @recorder.setter
    def recorder(self, value) -> None:
        self._recorder = value
        self.link.recording = value is not None

    @property
    def trace_id(self) -> int:
        """The last trace step() sent (ids keep increasing across episodes, as the node needs)."""
        return self._trace

    @property
    def status(self):
        """The node's newest status (openral_hal.LinkStatus)."""
        return self.link.status

    # --- node life -------------------------------------------------------------------------
    def _start(self, build_dir, domain, backend, rate, lockstep, node_args, node_log, cameras):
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
        link = make_link(domain, self.namespace, self._robot_yaml, self.timeout, self._alive)
        self._stack.callback(link.close)
        self.domain = domain
        return link

    def _alive(self) -> None:
        if self._proc is not None and self._proc.poll() is not None:
            raise NodeError(f"the node exited with {self._proc.returncode}: {self.node_log_tail()}")

    def _await(self, call, what: str):
        """call(slice_s) until it returns something, the node's process checked between slices."""
        end = time.monotonic() + self.timeout
        while True:
            got = call(min(_SLICE_S, max(0.0, end - time.monotonic())))
            if got is not None:
                return got
            self._alive()
            if time.monotonic() >= end:
                raise NodeError(f"no {what} within {self.timeout:.1f} s")

    def _first_tick(self):
        """A status and its tick. Whether the node has an object is known by then (the link
        matched its object_pose writer, which the node makes before its status writer and only
        for a scene with one), so that tick waits for its object pose too."""
        status = self._await(lambda t: self.link.wait_status("any", 0, t), "status from the node")
        self._await(lambda t: self.link.wait_tick(status.sim_time_ns, t, False, 0.0), "first tick from the node")
        return status

    def _open_cameras(self, cameras, status) -> None:
        names = sorted(status.camera_names) if cameras == "auto" else list(cameras or ())
        self.camera_shapes: dict[str, tuple[int, int]] = {}
        self.cameras = names
        if not names:
            return
        self.link.open_cameras(names)

        def any_frames(t):
            # The image size, from the first frame of each camera (a lockstep node re-sends its
            # initial state, images included, until the first trace).
            tick = self.link.wait_tick(self.link.status.sim_time_ns, t, False, t)
            return tick

        tick = self._await(any_frames, f"images from {names}")
        for name, img in zip(names, tick.images):
            self.camera_shapes[name] = (int(img.shape[0]), int(img.shape[1]))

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
        self._send_reset(seed, options)
        return self._await_reset()

    def _send_reset(self, seed: int | None, options: dict | None) -> None:
        """reset() in two halves, for the vector env: the request written, ..."""
        super().reset(seed=seed)
        self._reset_seed = int(seed) if seed is not None else int(self.np_random.integers(0, 2**63 - 1))
        initial_state = (options or {}).get("initial_state")
        link = self.link
        if not self.lockstep and not link.status.watchdog_tripped:
            # A real-time node resets only while its watchdog holds the robot: stay silent
            # until it does (command_timeout after the last trace).
            self._await(lambda t: link.wait_status("watchdog", 0, t), "watchdog hold")
        self._request += 1
        if not link.send_reset(self._request, self._reset_seed, initial_state):
            raise NodeError(f"reset request {self._request} could not be written")

    def _await_reset(self):
        """... then its answer and the episode's first tick, as reset()'s (obs, info)."""
        link = self.link
        status = self._await(lambda t: link.wait_status("reset", self._request, t),
                             f"answer to reset request {self._request}")
        if status.last_reset_result != RESULT_DONE:
            from openral_reset_results import NAMES

            raise NodeError(f"the node refused reset {self._request}: "
                            f"{NAMES.get(status.last_reset_result, status.last_reset_result)}")
        stamp = int(status.episode_start_ns)
        self._recorded = set()
        self._episode_start_ns = stamp
        if self._recorder is not None:  # a bag holds this episode, from its first tick
            self._record(stamp, new_episode=True)
        obs = self._observation(stamp)
        self._check = self.task.checker() if self.task else None
        if self._check:
            self._check.update(obs)
        self._counters = self._episode_counters = _counters(self.link.status)
        self._last_obs = obs
        self._episode_start_ns, self._episode_steps, self._stale0 = stamp, 0, self.stale_images
        self.episode_id = int(status.episode_id)
        self.tick, self.sim_time_ns = int(status.tick), stamp
        return obs, {"seed": self._reset_seed}

    def step(self, action):
        a = self._prepared(action)
        self._trace += 1
        got = self.link.step(a, self._trace, _SLICE_S, self.lockstep)  # send and both waits in one call
        if got is None:
            return self._await_step()
        return self._step_result(*got)

    def _prepared(self, action) -> np.ndarray:
        a = np.clip(np.asarray(action, dtype=np.float64).reshape(-1), -1.0, 1.0)
        if a.shape != (self.link.action_size,):
            raise ValueError(f"action of shape {np.shape(action)}: expected ({self.link.action_size},)")
        return self._as_sent(a)

    def _as_sent(self, a: np.ndarray) -> np.ndarray:
        """A clipped action of action_size as its trace carries it (robosuite's base response)."""
        if self._check is None and self.task is not None:
            raise gym.error.ResetNeeded("call reset() before step()")
        if self._base_slots is not None:
            a = with_robosuite_base(a, *self._base_slots)
        return a

    def _send_trace(self, a: np.ndarray) -> None:
        """step() in two halves, for the vector env: every env's trace sent first (an action as
        _as_sent gives it: the vector env clips all K at once), ..."""
        self._trace += 1
        self.link.send(a, self._trace)

    def _await_step(self):
        """step()'s 5-tuple once a slice passed without the tick that applied the trace."""
        return self._step_result(*self._await_applied())

    def _await_applied(self):
        """... then (status, tick or None) of the tick that applied the last trace sent."""
        got = self.link.await_applied(self._trace, _SLICE_S, self.lockstep)
        if got is not None:
            return got
        return self._await(lambda t: self.link.wait_status("applied", self._trace, t),
                           f"status of the tick that applied trace {self._trace}"), None

    def _step_result(self, status, tick):
        obs = self._observation(int(status.sim_time_ns), tick)
        return self._finish_step(obs, status)

    def _finish_step(self, obs, status):
        """step()'s 5-tuple from the observation of the tick that `status` reports."""
        self._steps_since_start += 1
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
                **{k: counters[k] - self._counters[k] for k in COUNTERS},
                "watchdog_tripped": bool(status.watchdog_tripped),
                "stale_images": self.stale_images - self._stale0}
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
    def _observation(self, stamp: int, tick=None) -> dict:
        return self._tick_observation(self._took(stamp, tick))

    def _tick_observation(self, tick) -> dict:
        # openral_hal's observation is state_observation's, computed without Python objects per field.
        if not self._flip:
            return tick.observation(self.cameras)
        obs = tick.observation()
        obs.update({f"{k}_image": v.copy() for k, v in zip(self.cameras, self._images(tick))})
        return obs

    def _took(self, stamp: int, tick=None):
        """The tick at `stamp` (awaited if not given), its stale images counted and recorded."""
        if tick is None:
            tick = self._await(lambda t: self.link.wait_tick(stamp, t, self.lockstep, 0.05),
                               f"state of the tick at {stamp} ns")
        self.stale_images += bool(tick.stale_images)
        if self._recorder is not None:
            self._record(stamp)
        return tick

    def _images(self, tick) -> list:
        """`tick`'s images in self.cameras order, as read-only views in this env's convention."""
        return [v[::-1] for v in tick.images] if self._flip else tick.images

    def _record(self, up_to: int, new_episode: bool = False) -> None:
        """Write what the link recorded into the bag: this episode's ticks, each once (a
        lockstep node re-sends its initial state, which may arrive late), the chunks as sent."""
        rec = self._recorder
        keep = []
        for key, stamp, tick, cdr in self._held + self.link.take_recorded():
            if (new_episode and key in _CHUNK_KEYS) or (key not in _CHUNK_KEYS and stamp < self._episode_start_ns):
                continue  # before this episode
            if key not in _CHUNK_KEYS and stamp > up_to:
                keep.append((key, stamp, tick, cdr))
                continue
            ident = (key, tick if key == "status" else stamp)
            if key not in _CHUNK_KEYS and ident in self._recorded:
                continue
            self._recorded.add(ident)
            rec.write_cdr(key, cdr, stamp)
        self._held = keep


_CHUNK_KEYS = ("cartesian_delta", "gripper_position", "body_twist")


def make_link(domain: int, namespace: str = "/", robot_yaml: Path | str = ROBOT_YAML, timeout: float = 10.0,
              alive=lambda: None):
    """A PolicyLink (openral_hal) to the node on `domain` under `namespace`, its chunk writers
    matched. Enclave /policy (ROS_SECURITY_ENCLAVE_OVERRIDE wins)."""
    import openral_hal

    link = openral_hal.PolicyLink(domain, namespace=namespace, robot_yaml=str(robot_yaml), layout=LAYOUT,
                                  check_constants=False)
    end = time.monotonic() + timeout
    while not link.wait_matched(min(_SLICE_S, max(0.0, end - time.monotonic()))):
        alive()
        if time.monotonic() >= end:
            link.close()
            raise NodeError(f"the link's chunk writers matched no node on domain {domain} within {timeout:.1f} s")
    return link


def _node_cameras(cameras) -> str | None:
    """The --cameras of a node the env starts: "auto" renders node.yaml's selection, () none."""
    if cameras == "auto":
        return None
    return ",".join(cameras) if cameras else "none"


def _drop_reasons() -> list[str]:
    from openral_drop_reasons import NAMES

    return [NAMES.get(i, f"REASON_{i}") for i in range(24)]


DROP_REASONS = _drop_reasons()


def dropped_by_reason(status) -> dict[str, int]:
    """A status' non-zero drop counts (openral_hal.LinkStatus.dropped), by reason name."""
    return {DROP_REASONS[i]: int(n) for i, n in enumerate(status.dropped) if n}


def _delta(now: np.ndarray, then: np.ndarray) -> dict:
    """The reasons whose count changed, by how much."""
    if now.tobytes() == then.tobytes():  # the usual step: nothing dropped, and no numpy calls
        return {}
    d = now.astype(np.int64) - then.astype(np.int64)
    return {DROP_REASONS[i]: int(d[i]) for i in np.flatnonzero(d)}


def _counters(status) -> dict:
    """The node's loss counters in a status: drops by reason, and every other dropped /
    skipped / lost count (tick records the publisher missed, frames not rendered, ...)."""
    out: dict = {"dropped": status.dropped}
    for name in COUNTERS:
        out[name] = int(getattr(status, name))
    return out
