"""Seed corpora for the fuzz targets (scripts/fuzz.sh): valid samples of every command type,
serialized XCDR1 by the cyclonedds Python binding (both byte orders), and the shipped YAML files.

    python tests/fuzz/make_seeds.py OUT_DIR      # writes OUT_DIR/<target>/seed_*
"""

from __future__ import annotations

import sys
from pathlib import Path

from builtin_interfaces.msg.dds_ import Time_
from cyclonedds.idl._support import Endianness
from openral_msgs.msg import dds_ as m

REPO = Path(__file__).resolve().parents[2]


def header(trace: int, count: int = 1, frame: str = "base_link", ee: str = "panda_hand") -> m.ChunkHeader_:
    return m.ChunkHeader_(trace_id=trace, seq=trace, chunk_count=count, stamp=Time_(sec=1, nanosec=5), frame_id=frame,
                        ee_name=ee)


ARM = [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8]  # inside every panda joint's limits
BASE = [0.5, -0.2, 0.3]


def samples() -> dict[str, list]:
    h = header(7, 2)
    return {
        "fuzz_cdr_CartesianDeltaChunk": [
            m.CartesianDeltaChunk_(header=h, rows=[m.CartesianDeltaRow_(delta=[0.1, 0, 0, 0, 0, 0.2])] * k) for k in (1, 3, 64)],
        "fuzz_cdr_BodyTwistChunk": [
            m.BodyTwistChunk_(header=h, rows=[m.BodyTwistRow_(twist=[0.2, 0.1, 0, 0, 0, 0.3])] * k) for k in (1, 4)],
        "fuzz_cdr_GripperPositionChunk": [
            m.GripperPositionChunk_(header=h, opening=[0.04] * k) for k in (1, 8)],
        "fuzz_cdr_JointPositionChunk": [
            m.JointPositionChunk_(header=h, rows7=[m.JointRow7_(q=ARM)] * 2, rows10=[], rows11=[]),
            m.JointPositionChunk_(header=h, rows7=[], rows10=[m.JointRow10_(q=BASE + ARM)], rows11=[]),
            m.JointPositionChunk_(header=h, rows7=[], rows10=[], rows11=[m.JointRow11_(q=BASE + ARM + [0.04])] * 3)],
        "fuzz_cdr_ActionChunk": [
            m.ActionChunk_(header=h, control_mode=2, n_dof=6, data=[0.01] * 12),
            m.ActionChunk_(header=h, control_mode=3, n_dof=1, data=[0.04] * 4),
            m.ActionChunk_(header=h, control_mode=4, n_dof=6, data=[0.1, 0, 0, 0, 0, 0.1]),
            m.ActionChunk_(header=h, control_mode=1, n_dof=7, data=ARM * 2),
            m.ActionChunk_(header=h, control_mode=1, n_dof=11, data=BASE + ARM + [0.04])],
    }


def main() -> int:
    out = Path(sys.argv[1])
    for target, items in samples().items():
        d = out / target
        d.mkdir(parents=True, exist_ok=True)
        for i, s in enumerate(items):
            for order in (Endianness.Little, Endianness.Big):
                (d / f"seed_{i}_{order.name}").write_bytes(s.serialize(endianness=order, use_version_2=False))
    for target, pattern in (("fuzz_robot_description", "config/*/robot*.yaml"), ("fuzz_node_config", "config/*/node*.yaml")):
        d = out / target
        d.mkdir(parents=True, exist_ok=True)
        for i, f in enumerate(sorted(REPO.glob(pattern))):
            (d / f"seed_{i}.yaml").write_bytes(f.read_bytes())
    return 0


if __name__ == "__main__":
    sys.exit(main())
