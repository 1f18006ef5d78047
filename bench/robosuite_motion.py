"""Same actions, same motion: one open-loop sequence of robosuite PandaOmron 12-D actions applied
to robosuite 1.5.2 (bench/robosuite_motion_peer.py in .venv-robosuite) and to OpenRalEnv (a
lockstep MuJoCo node), compared segment by segment.

Segments, each `active` steps of one action slot at `value` then `settle` steps of the zero
action (arm holds its pose, base stops, gripper holds its last command):
  arm OSC along each of the six axes, + then - (slots 0-5, base frame),
  gripper open -> close -> open (slot 10, +1 closed), base forward and back (slot 7), base turn
  left and right (slot 9), at two speeds each.
Measured over a segment (active + settle), in the base frame at the segment's start: the EE
displacement along the commanded axis (rotations: that component of the rotation vector), the
change of the finger opening (robot0_gripper_qpos[0] - [1]), the base's forward displacement
and its yaw change. The check: per segment, same sign and |openral| within 20 % of |robosuite|, with OpenRalEnv's
base_response="robosuite" (robosuite's base friction dead band); the table also gives the node's
own base (base_response="direct"). Both arms start
from the same joints (the node's home; --robosuite-home: PandaOmron's own, where the EE's
z-rotation response differs from the one at the node's home).

  .venv/bin/python bench/robosuite_motion.py [--venv .venv-robosuite] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from openral_client.observation import quat_to_mat  # numpy only

REPO = Path(__file__).resolve().parents[1]
TOLERANCE = 0.20
# The node's initial arm joints (sim_backend/models/panda_mobile.xml's home keyframe).
NODE_HOME = [0.0, -math.pi / 4, 0.0, -3 * math.pi / 4, 0.0, math.pi / 2, math.pi / 4]
ARM_AXES = ("x", "y", "z", "rx", "ry", "rz")


@dataclass(frozen=True)
class Segment:
    name: str
    slot: int
    value: float
    active: int
    settle: int
    measure: str  # eef_x .. eef_rz, gripper, base_forward, base_yaw
    checked: bool = True

    def actions(self, gripper: float) -> list[list[float]]:
        hold = neutral(gripper)
        act = list(hold)
        act[self.slot] = self.value
        return [act] * self.active + [hold] * self.settle


def neutral(gripper: float) -> list[float]:
    a = [0.0] * 12
    a[10], a[11] = gripper, -1.0  # gripper command held; mode flag -1 (arm mode, robosuite's default)
    return a


def sequence() -> list[Segment]:
    segs = [Segment("gripper open (settle)", 10, -1.0, 20, 0, "gripper", checked=False)]
    for i, axis in enumerate(ARM_AXES):
        v = 0.5 if i < 3 else 0.2  # 2.5 cm / 0.1 rad of goal offset per step
        segs += [Segment(f"arm +{axis}", i, v, 8, 12, f"eef_{axis}"), Segment(f"arm -{axis}", i, -v, 8, 12, f"eef_{axis}")]
    segs += [Segment("gripper close", 10, 1.0, 20, 0, "gripper"), Segment("gripper open", 10, -1.0, 20, 0, "gripper"),
             Segment("base forward", 7, 0.3, 10, 10, "base_forward"),
             Segment("base backward", 7, -0.6, 10, 10, "base_forward"),
             Segment("base turn left", 9, 0.4, 10, 10, "base_yaw"),
             Segment("base turn right", 9, -0.8, 10, 10, "base_yaw")]
    return segs


def all_actions(segs: list[Segment]) -> tuple[list[list[float]], list[tuple[int, int]]]:
    """The whole open-loop sequence and each segment's [start, end) observation indices."""
    actions, bounds, gripper = [], [], -1.0
    for s in segs:
        if s.slot == 10:
            gripper = s.value
        a = s.actions(gripper)
        bounds.append((len(actions), len(actions) + len(a)))
        actions += a
    return actions, bounds


def _rotvec(r: np.ndarray) -> np.ndarray:
    angle = math.acos(max(-1.0, min(1.0, (np.trace(r) - 1) / 2)))
    if angle < 1e-12:
        return np.zeros(3)
    v = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return v * angle / (2 * math.sin(angle))


def _yaw(q) -> float:
    return 2.0 * math.atan2(q[2], q[3])


def measure(seg: Segment, before: dict, after: dict) -> float:
    r_base = quat_to_mat(before["robot0_base_quat"])
    if seg.measure.startswith("eef_"):
        axis = ARM_AXES.index(seg.measure[4:])
        if axis < 3:
            d = np.asarray(after["robot0_eef_pos"]) - np.asarray(before["robot0_eef_pos"])
            return float((r_base.T @ d)[axis])
        rel = quat_to_mat(after["robot0_eef_quat"]) @ quat_to_mat(before["robot0_eef_quat"]).T  # world frame
        return float((r_base.T @ _rotvec(rel))[axis - 3])
    if seg.measure == "gripper":
        return float((after["robot0_gripper_qpos"][0] - after["robot0_gripper_qpos"][1])
                     - (before["robot0_gripper_qpos"][0] - before["robot0_gripper_qpos"][1]))
    if seg.measure == "base_forward":
        d = np.asarray(after["robot0_base_pos"]) - np.asarray(before["robot0_base_pos"])
        return float((r_base.T @ d)[0])
    if seg.measure == "base_yaw":
        return math.remainder(_yaw(after["robot0_base_quat"]) - _yaw(before["robot0_base_quat"]), 2 * math.pi)
    raise ValueError(seg.measure)


def robosuite_venv() -> Path:
    return Path(os.environ.get("OPENRAL_ROBOSUITE_VENV") or REPO / ".venv-robosuite")


def run_robosuite(actions, venv: Path, arm_qpos=None) -> list[dict]:
    r = subprocess.run([str(venv / "bin" / "python"), str(REPO / "bench" / "robosuite_motion_peer.py")],
                       input=json.dumps({"actions": actions, "arm_qpos": arm_qpos}), capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        raise RuntimeError(f"robosuite peer failed: {r.stderr[-2000:]}")
    return json.loads(r.stdout.strip().splitlines()[-1])["observations"]


def run_openral(actions, build_dir=None, base_response="robosuite") -> list[dict]:
    from openral_client.env import OpenRalEnv

    keys = ("robot0_eef_pos", "robot0_eef_quat", "robot0_base_pos", "robot0_base_quat", "robot0_gripper_qpos")
    with OpenRalEnv(build_dir=build_dir, task=None, cameras=(), base_response=base_response) as env:
        obs, _ = env.reset(seed=0)
        out = [{k: obs[k].tolist() for k in keys}]
        for a in actions:
            obs, *_ = env.step(np.asarray(a, dtype=np.float32))
            out.append({k: obs[k].tolist() for k in keys})
    return out


def compare(venv: Path, build_dir=None, arm_qpos=NODE_HOME) -> list[dict]:
    """arm_qpos: robosuite's arm starts from these joints (default: the node's home, so both
    arms start alike; None: PandaOmron's own home). `openral` is OpenRalEnv with
    base_response="robosuite" (the one checked), `openral_direct` with the node's own base."""
    segs = sequence()
    actions, bounds = all_actions(segs)
    theirs = run_robosuite(actions, venv, arm_qpos)
    ours, direct = run_openral(actions, build_dir, "robosuite"), run_openral(actions, build_dir, "direct")
    rows = []
    for seg, (a, b) in zip(segs, bounds):
        rs, oral = measure(seg, theirs[a], theirs[b]), measure(seg, ours[a], ours[b])
        ratio = oral / rs if rs else math.nan
        rows.append({"segment": seg.name, "slot": seg.slot, "value": seg.value, "steps": f"{seg.active}+{seg.settle}",
                     "measure": seg.measure, "robosuite": rs, "openral": oral,
                     "openral_direct": measure(seg, direct[a], direct[b]), "ratio": ratio, "checked": seg.checked,
                     "sign_ok": math.copysign(1, rs) == math.copysign(1, oral),
                     "magnitude_ok": abs(ratio - 1) <= TOLERANCE if rs else False})
    return rows


def table(rows: list[dict]) -> str:
    unit = {"gripper": "mm", "base_forward": "mm", "base_yaw": "mrad"}
    lines = ["| segment | slot = value | steps | measured | robosuite 1.5.2 | OpenRalEnv | ratio | sign | ±20 % | "
             "base_response direct |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        u = unit.get(r["measure"], "mrad" if r["measure"][-2] == "r" else "mm")
        ok = ("yes" if r["sign_ok"] else "NO", "yes" if r["magnitude_ok"] else "NO") if r["checked"] else ("-", "-")
        lines.append(f"| {r['segment']} | {r['slot']} = {r['value']:+g} | {r['steps']} | {r['measure']} [{u}] | "
                     f"{r['robosuite'] * 1000:+.1f} | {r['openral'] * 1000:+.1f} | {r['ratio']:.2f} | {ok[0]} | {ok[1]} | "
                     f"{r['openral_direct'] * 1000:+.1f} |")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--venv", type=Path, default=robosuite_venv(), help="robosuite's venv (bench/setup_peers.sh)")
    ap.add_argument("--build", default=None, help="the node's build directory (default: OPENRAL_BUILD_DIR or build/)")
    ap.add_argument("--json", type=Path, default=None, help="write the rows here")
    ap.add_argument("--robosuite-home", action="store_true",
                    help="start robosuite's arm from PandaOmron's home instead of the node's home joints")
    args = ap.parse_args()
    from openral_client.process import use_loopback_dds

    use_loopback_dds()
    rows = compare(args.venv, args.build, None if args.robosuite_home else NODE_HOME)
    print(table(rows))
    checked = [r for r in rows if r["checked"]]
    bad = [r["segment"] for r in checked if not (r["sign_ok"] and r["magnitude_ok"])]
    print(f"\n{len(checked) - len(bad)}/{len(checked)} segments agree (sign, magnitude within ±{TOLERANCE:.0%})"
          + (f"; disagree: {', '.join(bad)}" if bad else ""))
    print(f"reproduce: .venv/bin/python bench/robosuite_motion.py --venv {args.venv}")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2))
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main())
