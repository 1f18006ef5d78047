"""Closed-loop pick-up demo over DDS: the policy side of the panda_mobile HAL node.

Every tick the policy outputs one flat env action in the node's default layout (robot.yaml), and
the policy link (openral_hal.PolicyLink: the slot dispatcher's exact inverse in C++) splits it
into one trace = three typed chunks on three topics (CARTESIAN_DELTA for the arm,
GRIPPER_POSITION, BODY_TWIST for the base), sharing a trace_id — the ADR's 12-D RoboCasa split.
It closes the loop on what the node publishes (rt/joint_states, rt/openral/hal/ee_pose,
rt/openral/hal/object_pose) and runs the scripted task
(openral_hal.ScriptedPick, the same C++ script the sim tests run in-process): drive the base to
the table, reach the kettle's handle, close the gripper, lift, hold, then drive back a little.

With --backend twin the same loop runs against the digital twin, where (ADR-0028c) cartesian
deltas are recorded but do not move the arm: an open-loop version of the phases runs and the
summary reports the twin semantics instead of claiming a pick-up.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
os.environ.setdefault("CYCLONEDDS_URI", (REPO / "config" / "cyclonedds-loopback.xml").as_uri())

import numpy as np  # noqa: E402
import openral_hal as hal  # noqa: E402
from openral_client import process  # noqa: E402
from openral_client.digest import trajectory_digest  # noqa: E402
from openral_client.errors import NodeError  # noqa: E402
from openral_client.latency import first_tick_stamps, trace_latencies_ms  # noqa: E402
from openral_client.sros2_qos import security_env  # noqa: E402

RETURN_TICKS = 30          # drive back this long after the hold
RETURN_SPEED = -0.15       # [m/s]
LIFT_REQUIRED = 0.10       # [m]
ROBOT_YAML = REPO / "config" / "panda_mobile" / "robot.yaml"  # the node's; its default layout is the action


@dataclass
class Tick:
    t: float
    phase: str
    ee: list
    gripper: float
    base: list
    object_z: float
    arm: list
    position: list = field(default_factory=list)      # 11 joints, wire order
    object_pose: list = field(default_factory=list)   # x y z qx qy qz qw


@dataclass
class Run:
    backend: str
    ticks: list = field(default_factory=list)
    phases: list = field(default_factory=list)  # (t, name)
    sent_chunks: int = 0
    sent_at: dict = field(default_factory=dict)  # trace -> monotonic ns after the last chunk


def log(msg: str) -> None:
    print(msg, flush=True)


def tag(args) -> str:
    """File-name suffix of this run: the backend, plus the namespace when there is one."""
    ns = args.namespace.strip("/").replace("/", "_")
    return f"{args.backend}-{ns}" if ns else args.backend


def start_node(args, out_dir: Path) -> subprocess.Popen:
    exe = Path(args.build) / "hal_node" / "panda_mobile_hal"
    if not exe.exists():
        sys.exit(f"pick_demo: {exe} not built (run scripts/setup.sh)")
    node_log = open(out_dir / f"node-{tag(args)}.log", "w")
    node_args = ["--backend", args.backend, "--domain", str(args.domain), "--rate", str(args.rate),
                 "--namespace", args.namespace]
    if args.lockstep:
        # The wall-time wait for a trace's missing chunks: generous, so a busy host that
        # delays this process between two writes cannot turn a trace into a partial one.
        node_args += ["--lockstep", "--lockstep-wait", "1.0"]
    # The cameras node.yaml selects (the GIFs are made from them), or none with --no-gifs. Secured,
    # none: scripts/keystore.sh's permissions grant the node no camera topics, and a node that
    # cannot create one exits.
    cameras = None if args.gifs and not args.secure else "none"
    proc = process.start_node(None, None, *node_args, exe=exe, stdout=node_log, env=dict(os.environ), cameras=cameras)
    log(f"[setup] starting {' '.join(proc.args[1:])} (log: {node_log.name})")
    return proc


class Observer:
    """One Snapshot per tick from the policy link (openral_hal.PolicyLink: joint_states, ee_pose,
    object_pose and camera images by tick stamp), the run's history (every status and
    joint_states, for the summary, the digest and the latencies) and the frames for the GIFs."""

    GIF_FRAMES = 150  # frames kept per camera at most
    CHUNKS = ("cartesian_delta", "gripper_position", "body_twist")

    def __init__(self, link, lockstep: bool) -> None:
        self.link = link
        self.lockstep = lockstep
        self.last_stamp = -1
        self.recorder = None
        self.record_from = None  # first stamp the bag holds
        self.cameras: list[str] = []
        self.frames: dict[str, list] = {}  # camera -> [(stamp, H x W x 3)]
        self.stride: dict[str, int] = {}   # camera -> ticks between two kept frames
        self.statuses: list = []           # every status, in arrival order
        self.js: dict[int, object] = {}    # stamp -> joint_states (position, velocity)
        self.js_arrival: dict[int, int] = {}  # stamp -> when it arrived (monotonic ns)
        self._recorded: set = set()
        self._held: list = []

    def start(self, timeout: float, cameras: bool) -> list[str]:
        """Wait for the node's first tick; subscribe to every camera it publishes. @return them."""
        status = self._wait(lambda t: self.link.wait_status("any", 0, t), timeout, "a status from the node")
        if cameras and status.camera_names:
            self.cameras = sorted(status.camera_names)
            self.link.open_cameras(self.cameras)
        self.frames = {name: [] for name in self.cameras}
        self.stride = {name: 2 for name in self.cameras}  # 10 frames/s at 20 Hz
        return self.cameras

    @staticmethod
    def _wait(call, timeout: float, what: str):
        end = time.monotonic() + timeout
        while True:
            got = call(min(0.25, max(0.0, end - time.monotonic())))
            if got is not None:
                return got
            if time.monotonic() >= end:
                raise NodeError(f"no {what} within {timeout:.1f} s")

    def drain(self) -> None:
        """Move the link's history (and, recording, its samples) into this run's."""
        statuses, joint_states = self.link.take_history()
        self.statuses += statuses
        for r in joint_states:
            self.js.setdefault(r.stamp_ns, _JointStates(r.stamp_ns, list(r.position), list(r.velocity)))
            self.js_arrival.setdefault(r.stamp_ns, r.arrival_ns)
        if self.recorder is not None and self.record_from is not None:
            self._record(2**63 - 1)

    def _record(self, up_to: int) -> None:
        """The bag gets each tick from the first complete one on, once (a lockstep node re-sends
        its initial state), and every chunk sent."""
        keep = []
        for key, stamp, tick, cdr in self._held + self.link.take_recorded():
            if key in self.CHUNKS:
                self.recorder.write_cdr(key, cdr, stamp)
                continue
            if stamp < self.record_from:
                continue
            if stamp > up_to:
                keep.append((key, stamp, tick, cdr))
                continue
            ident = (key, tick if key == "status" else stamp)
            if ident not in self._recorded:
                self._recorded.add(ident)
                self.recorder.write_cdr(key, cdr, stamp)
        self._held = keep

    def next_snapshot(self, timeout: float = 5.0, applied: int = 0):
        """Block until a newer tick has all its parts and the node has applied trace `applied`
        (so a trace sent just after a tick cannot be followed by a second one in the same tick,
        which would supersede it); @return (stamp, Snapshot)."""
        end = time.monotonic() + timeout
        while True:
            status = self._wait(lambda t: self.link.wait_status("applied", applied, t),
                                max(0.0, end - time.monotonic()), "matching status")
            if status.sim_time_ns > self.last_stamp:
                break
            self.link.wait_status("after_tick", status.tick, min(0.25, max(0.0, end - time.monotonic())))
        stamp = int(status.sim_time_ns)
        if self.record_from is None:
            # The bag starts at the first complete tick: before it, the output readers may have
            # matched the node at different ticks (a joint_states without its status).
            self.record_from = stamp
        tick = self._wait(lambda t: self.link.wait_tick(stamp, t, self.lockstep, 0.05),
                          max(0.0, end - time.monotonic()), f"state of the tick at {stamp} ns")
        self.drain()
        if self.recorder is not None:
            self._record(stamp)
        self.last_stamp = stamp
        for name, image in zip(self.cameras, tick.images):
            frames = self.frames[name]
            if not frames or stamp - frames[-1][0] >= self.stride[name] * status.period_ns:
                frames.append((stamp, np.array(image)))  # a copy: the GIF outlives the link's frame
            if len(frames) > self.GIF_FRAMES:  # a long run: every other frame, and half as many from now on
                del frames[1::2]
                self.stride[name] *= 2
        return stamp, snapshot_from(tick)


@dataclass
class _Stamp:
    sec: int
    nanosec: int


@dataclass
class _Header:
    stamp: _Stamp


class _JointStates:
    """A joint_states of the link's history as trajectory_digest reads one."""

    def __init__(self, stamp: int, position: list, velocity: list) -> None:
        self.header = _Header(_Stamp(stamp // 1_000_000_000, stamp % 1_000_000_000))
        self.position, self.velocity = position, velocity


def snapshot_from(tick):
    """The scripted pick's input (openral_hal.Snapshot) from one tick's state (openral_hal.TickState)."""
    snap = hal.Snapshot()
    snap.sim_time_ns = tick.stamp_ns
    position = list(tick.position)
    snap.position = position
    snap.base_pose = position[0:3]
    snap.gripper_opening = position[10]
    ee = list(tick.ee)
    snap.ee_position = ee[:3]
    snap.ee_orientation = ee[3:]
    if tick.obj is not None:
        o = list(tick.obj)
        snap.has_object = True
        snap.object_position = o[:3]
        snap.object_orientation = o[3:]
    return snap


def write_gifs(obs: Observer, out_dir: Path) -> dict:
    """out/pick-<camera>.gif from the frames the demo received (one every `stride` ticks)."""
    from PIL import Image

    written = {}
    for name, frames in obs.frames.items():
        if not frames:
            continue
        path = out_dir / f"pick-{name}.gif"
        period_s = (frames[1][0] - frames[0][0]) / 1e9 if len(frames) > 1 else 0.1
        images = [Image.fromarray(f) for _, f in frames]
        images[0].save(path, save_all=True, append_images=images[1:], duration=max(20, int(period_s * 1000)), loop=0)
        written[name] = {"path": str(path), "frames": len(frames)}
    return written


def ee_in_base(snap) -> np.ndarray:
    """End-effector position in the base frame (x, y, yaw base)."""
    x, y, yaw = snap.base_pose
    c, s = math.cos(yaw), math.sin(yaw)
    d = np.asarray(snap.ee_position) - np.array([x, y, 0.0])
    return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]])


def carry_delta(snap, target_in_base: np.ndarray) -> list:
    """OSC delta holding the EE where it was in the base frame while the base moves: a zero
    delta would only hold the *current* pose each tick and let the load's sag accumulate."""
    err = (target_in_base - ee_in_base(snap)) / 0.05  # output_max: 0.05 m per unit delta
    return [*np.clip(err, -0.5, 0.5), 0.0, 0.0, 0.0]


class Policy:
    """The scripted pick as a policy with a flat action: the script's TickCommand packed into the
    node's default (ADR 10-D) layout, the env action a learned policy would output; the link
    splits it back into the typed chunks of one trace."""

    def __init__(self, robot_yaml: Path) -> None:
        description = hal.RobotDescription.load(str(robot_yaml))
        self.packer = hal.Packer(description)
        # Chunks a trace carries: one per commanded surface of the layout.
        self.chunk_count = len({s.source for s in description.layout("").slices} - {hal.SliceSource.CONSTANT})

    def action(self, cmd) -> np.ndarray:
        return self.packer.pack(cmd)


def send(link, run: Run, trace: int, action, chunk_count: int) -> None:
    """One trace from the flat action (a recording link puts its chunks in the bag)."""
    link.send(action, trace)
    run.sent_at[trace] = time.monotonic_ns()
    run.sent_chunks += chunk_count


def twin_command(tick: int):
    """Open-loop phases for the twin (it has no kinematics to close the loop on)."""
    cmd = hal.TickCommand()
    cmd.gripper_commanded = True
    cmd.gripper_opening = 0.08
    plan = [("DRIVE", 30), ("REACH", 20), ("CLOSE", 10), ("LIFT", 20), ("RETURN", 20)]
    start = 0
    for name, n in plan:
        if tick < start + n:
            if name == "DRIVE":
                cmd.base_twist.twist = [0.3, 0, 0, 0, 0, 0]
            elif name == "REACH":
                cmd.cartesian.delta = [0.5, 0, -0.5, 0, 0, 0]
            elif name in ("CLOSE", "LIFT", "RETURN"):
                cmd.gripper_opening = 0.0
                if name == "LIFT":
                    cmd.cartesian.delta = [0, 0, 1.0, 0, 0, 0]
                if name == "RETURN":
                    cmd.base_twist.twist = [-0.2, 0, 0, 0, 0, 0]
            return name, cmd
        start += n
    return "DONE", cmd


def run_demo(args) -> int:
    out_dir = Path(args.out)
    out_dir.mkdir(parents=True, exist_ok=True)
    t_start = time.monotonic()
    node = None if args.no_node else start_node(args, out_dir)
    run = Run(args.backend)
    # Enclave /policy (ROS_SECURITY_* as the node reads them); the node's default layout.
    link = hal.PolicyLink(args.domain, namespace=args.namespace, robot_yaml=str(ROBOT_YAML), history=True)
    # Recording from before the node matches: the first samples come at once, and a lockstep node
    # sends its initial tick again only until the first trace.
    link.recording = bool(args.record)
    recorder = None
    try:
        if not link.wait_matched(15.0):
            raise NodeError(f"the link's chunk writers matched no node on domain {args.domain} within 15 s")
        obs = Observer(link, args.lockstep)
        if args.record:
            from openral_client.bag import BagRecorder
            recorder = BagRecorder(Path(args.record), storage=args.record_storage)
            obs.recorder = recorder
        cameras = obs.start(timeout=15, cameras=args.gifs)
        if cameras:
            log(f"[setup] cameras {', '.join(cameras)}: subscribed to camera/<name>/image_raw")
        s0, snap = obs.next_snapshot(timeout=15)
        log(f"[setup] node up after {time.monotonic() - t_start:.1f} s; sim time {s0 / 1e9:.2f} s")
        z0 = snap.object_position[2] if snap.has_object else 0.0
        arm0 = list(snap.position[3:10])
        script = hal.ScriptedPick()
        policy = Policy(ROBOT_YAML)
        phase, trace, return_left, lift_max, hold_lift = None, 0, RETURN_TICKS, 0.0, None
        deadline = time.monotonic() + args.max_seconds
        loop_start = time.monotonic()
        while time.monotonic() < deadline:
            if args.backend == "mujoco":
                cmd = script.next(snap)
                name = script.phase.name
                if script.phase == hal.PickPhase.DONE:
                    if hold_lift is None:
                        hold_lift = snap.object_position[2] - z0
                        carry = ee_in_base(snap)
                    name = "RETURN"
                    cmd.base_twist.twist = [RETURN_SPEED, 0, 0, 0, 0, 0]
                    cmd.cartesian.delta = carry_delta(snap, carry)
                    return_left -= 1
                    if return_left < 0:
                        break
                elif script.phase == hal.PickPhase.FAILED:
                    name = "FAILED"
            else:
                name, cmd = twin_command(trace)
            if name != phase:
                t = (snap.sim_time_ns - s0) / 1e9
                extra = ""
                if snap.has_object:
                    extra = f", object z {snap.object_position[2]:.3f} m"
                log(f"[{t:6.2f} s] phase {name:8s} ee ({snap.ee_position[0]:.3f}, {snap.ee_position[1]:.3f}, "
                    f"{snap.ee_position[2]:.3f}) gripper {snap.gripper_opening * 1000:.1f} mm, base x "
                    f"{snap.base_pose[0]:.3f} m{extra}")
                run.phases.append((t, name))
                phase = name
            if name in ("FAILED", "DONE"):
                break
            trace += 1
            send(link, run, trace, policy.action(cmd), policy.chunk_count)
            run.ticks.append(Tick((snap.sim_time_ns - s0) / 1e9, name, list(snap.ee_position), snap.gripper_opening,
                                  list(snap.base_pose), snap.object_position[2] if snap.has_object else math.nan,
                                  list(snap.position[3:10]), list(snap.position),
                                  list(snap.object_position) + list(snap.object_orientation)))
            if snap.has_object:
                lift_max = max(lift_max, snap.object_position[2] - z0)
            _, snap = obs.next_snapshot(applied=trace)
        # Let the last trace land, then stop the node (its final status is published). A
        # lockstep node has already run the last trace's tick and runs no more until told to.
        for _ in range(0 if args.lockstep else 3):
            _, snap = obs.next_snapshot()
        loop_wall = time.monotonic() - loop_start
        digest, digest_ticks = trajectory_digest(obs.js.values(), until_ns=snap.sim_time_ns)
        final_lift = snap.object_position[2] - z0 if snap.has_object else 0.0
        if node is not None:
            node.send_signal(signal.SIGTERM)
            node.wait(timeout=10)
        time.sleep(0.2)
        obs.drain()
        statuses = obs.statuses
        last = statuses[-1]
        lat = trace_latencies_ms(run.sent_at, first_tick_stamps(statuses), obs.js_arrival)
        summary = summarize(args, run, last, statuses, lat, arm0, snap, lift_max, hold_lift, final_lift,
                            time.monotonic() - t_start)
        summary["lockstep"] = args.lockstep
        summary["episode"] = {"sim_s": (snap.sim_time_ns - s0) / 1e9, "wall_s": loop_wall,
                              "speed_x_real_time": (snap.sim_time_ns - s0) / 1e9 / loop_wall,
                              "ticks_per_s": len(run.ticks) / loop_wall}
        summary["joint_states_sha256"] = {"digest": digest, "ticks": digest_ticks}
        if recorder:
            recorder.close()
            summary["bag"] = {"path": args.record, "messages": recorder.counts}
        if args.plot:
            from plot_run import plot
            plot(run, Path(args.plot))
            summary["plot"] = args.plot
        if args.frames and args.backend == "mujoco":
            summary["frames"] = render_frames(args, run, out_dir)
        if obs.frames:
            summary["gifs"] = write_gifs(obs, out_dir)
        print_summary(summary)
        (out_dir / f"summary-{tag(args)}.json").write_text(json.dumps(summary, indent=2))
        return 0 if summary["success"] else 1
    finally:
        link.close()
        if node is not None and node.poll() is None:
            node.kill()


def conserved(status) -> bool:
    return status.conserved()


def summarize(args, run, last, statuses, lat, arm0, snap, lift_max, hold_lift, final_lift, wall) -> dict:
    one_step = all(s.physics_steps == s.tick and s.sim_time_ns == s.tick * s.period_ns for s in statuses)
    from openral_client.env import dropped_by_reason

    dropped = dropped_by_reason(last)
    summary = {
        "backend": args.backend,
        "namespace": args.namespace,
        "ticks": int(last.tick),
        "sim_time_s": last.sim_time_ns / 1e9,
        "ticks_times_period_s": last.tick * last.period_ns / 1e9,
        "physics_steps": int(last.physics_steps),
        "one_physics_step_per_tick": one_step,
        "chunks_sent": run.sent_chunks,
        "chunks_received": int(last.received),
        "chunks_applied": int(last.applied),
        "chunks_pending": int(last.pending),
        "dropped": dropped,
        "partial_flushes": int(last.partial_flushes),
        "watchdog_ticks": sorted({st.tick for st in statuses if st.watchdog_tripped and st.tick > 0}),
        "conserved": conserved(last),
        "overruns": int(last.overruns),
        "latency_ms": {"p50": statistics.median(lat) if lat else None,
                       "p99": float(np.percentile(lat, 99)) if lat else None, "n": len(lat)},
        "wall_s": round(wall, 1),
    }
    if args.backend == "mujoco":
        lifted = hold_lift is not None and hold_lift >= LIFT_REQUIRED and final_lift >= LIFT_REQUIRED
        summary["lift_m"] = {"max": lift_max, "at_hold_end": hold_lift, "after_drive_back": final_lift}
        reason = None
        if not lifted:
            reason = f"kettle not lifted {LIFT_REQUIRED * 100:.0f} cm (phase {run.phases[-1][1] if run.phases else '?'})"
        elif not one_step:
            reason = "a tick did not make exactly one physics step"
        elif dropped:
            reason = f"chunks dropped: {dropped}"
        summary["success"] = reason is None
        summary["result"] = "picked up the kettle" if reason is None else reason
    else:
        arm_moved = max(abs(a - b) for t in run.ticks for a, b in zip(t.arm, arm0))
        base_span = max(t.base[0] for t in run.ticks) - run.ticks[0].base[0]
        closed = min(t.gripper for t in run.ticks)
        ok = arm_moved == 0.0 and base_span > 0.3 and closed < 0.005 and one_step and not dropped
        summary["twin"] = {
            "arm_joint_change_max_rad": arm_moved,
            "cartesian_deltas_sent": sum(1 for t in run.ticks if t.phase in ("REACH", "LIFT")),
            "cartesian_deltas_recorded": sorted({tuple(map(float, x.last_cartesian_delta)) for x in statuses}
                                                - {(0.0,) * 6}),
            "base_forward_m": base_span,
            "gripper_min_m": closed,
        }
        summary["success"] = ok
        summary["result"] = ("twin semantics shown: cartesian deltas recorded, arm unchanged; gripper and base moved "
                             "(no physics, so no pick-up is claimed)") if ok else "twin run did not show the ADR semantics"
    return summary


def render_frames(args, run: Run, out_dir: Path) -> dict:
    from render import render_at_phases
    return render_at_phases(args, run, out_dir)


def print_summary(s: dict) -> None:
    log("=" * 78)
    log(f"RESULT: {'SUCCESS' if s['success'] else 'FAILURE'} - {s['result']}")
    if "lift_m" in s:
        lift = s["lift_m"]
        log(f"  lift height      max {lift['max'] * 100:.1f} cm, end of hold "
            f"{(lift['at_hold_end'] or 0) * 100:.1f} cm, after driving back {lift['after_drive_back'] * 100:.1f} cm")
    if "twin" in s:
        t = s["twin"]
        log(f"  twin             arm joints changed by {t['arm_joint_change_max_rad']:.3g} rad over "
            f"{t['cartesian_deltas_sent']} cartesian deltas (the twin recorded {t['cartesian_deltas_recorded']}); "
            f"base moved {t['base_forward_m']:.2f} m; gripper closed to {t['gripper_min_m'] * 1000:.1f} mm")
    log(f"  ticks            {s['ticks']}   sim time {s['sim_time_s']:.3f} s = ticks x T {s['ticks_times_period_s']:.3f} s; "
        f"physics steps {s['physics_steps']} (one per tick: {s['one_physics_step_per_tick']})")
    log(f"  chunks           sent {s['chunks_sent']}, received {s['chunks_received']}, applied {s['chunks_applied']}, "
        f"pending {s['chunks_pending']}, dropped {s['dropped'] or 0}, partial flushes {s['partial_flushes']}, "
        f"conservation {'ok' if s['conserved'] else 'BROKEN'}")
    lat = s["latency_ms"]
    if lat["n"]:
        log(f"  latency          last chunk sent -> joint_states of the applying tick: p50 {lat['p50']:.2f} ms, "
            f"p99 {lat['p99']:.2f} ms (n={lat['n']})")
    log(f"  overruns         {s['overruns']}")
    e = s["episode"]
    log(f"  speed            {e['sim_s']:.2f} s sim in {e['wall_s']:.2f} s wall = {e['speed_x_real_time']:.1f}x real time "
        f"({e['ticks_per_s']:.0f} ticks/s{', lockstep' if s['lockstep'] else ', wall clock'})")
    d = s["joint_states_sha256"]
    log(f"  joint_states     sha256 {d['digest']} over {d['ticks']} ticks")
    for key in ("plot", "bag", "frames", "gifs"):
        if key in s:
            log(f"  {key:16s} {s[key]}")
    log(f"  wall time        {s['wall_s']} s")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--backend", choices=["mujoco", "twin"], default="mujoco")
    ap.add_argument("--build", default=os.environ.get("OPENRAL_BUILD_DIR", str(REPO / "build")))
    ap.add_argument("--domain", type=int, default=int(os.environ.get("OPENRAL_DEMO_DOMAIN", "42")))
    ap.add_argument("--rate", type=int, default=20, help="tick rate [Hz] (the script's gains assume 20)")
    ap.add_argument("--out", default=str(REPO / "out"))
    ap.add_argument("--plot", default=None, help="PNG path (default: <out>/pick-<backend>.png)")
    ap.add_argument("--no-plot", action="store_true")
    ap.add_argument("--frames", action="store_true", default=True, help="render grasp/lift frames (MuJoCo)")
    ap.add_argument("--no-frames", dest="frames", action="store_false")
    ap.add_argument("--no-gifs", dest="gifs", action="store_false",
                    help="do not subscribe to the node's cameras (default: out/pick-<camera>.gif when it has any)")
    ap.add_argument("--record", default=None,
                    help="write the chunks sent and joint_states, status, ee_pose received as a ROS 2 bag here")
    ap.add_argument("--lockstep", action="store_true",
                    help="run the node in lockstep: a tick per trace, as fast as the loop goes")
    ap.add_argument("--record-storage", choices=["sqlite3", "mcap"], default="sqlite3")
    ap.add_argument("--max-seconds", type=float, default=60.0)
    ap.add_argument("--secure", action="store_true",
                    help="DDS Security (SROS2, Enforce) with a keystore made on the fly by scripts/keystore.sh")
    ap.add_argument("--namespace", default="/", help="ROS 2 namespace of the node's topics, e.g. /robot1")
    ap.add_argument("--robots", type=int, default=1,
                    help="run N namespaced robots (/robot1../robotN) on one domain, each picking its kettle")
    ap.add_argument("--no-node", action="store_true",
                    help="do not start a node: drive one already running (e.g. on another host)")
    args = ap.parse_args()
    if args.robots > 1:
        from fleet_demo import run_fleet
        return run_fleet(args)
    if args.plot is None and not args.no_plot:
        args.plot = str(Path(args.out) / f"pick-{tag(args)}.png")
    if args.no_plot:
        args.plot = None
    if not args.secure:
        return run_demo(args)
    with tempfile.TemporaryDirectory(prefix="openral-keystore-") as keystore:
        subprocess.run(["bash", str(REPO / "scripts" / "keystore.sh"), keystore], check=True)
        # The node runs as its default enclave /panda_mobile_hal, the policy link as /policy.
        os.environ.update(security_env(keystore))
        os.environ.pop("ROS_SECURITY_ENCLAVE_OVERRIDE", None)
        log(f"[setup] DDS Security on (Enforce): node /panda_mobile_hal, client /policy, keystore {keystore}")
        return run_demo(args)


if __name__ == "__main__":
    sys.exit(main())
