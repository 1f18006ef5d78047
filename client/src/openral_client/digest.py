"""One number for a whole joint_states trajectory, to compare two runs by eye.

SHA-256 over every tick in stamp order (each stamp once): the stamp as int64 ns, then the
positions and the velocities as little-endian float64 — the exact bits the node published.
Per episode (since_ns = HalStatus.episode_start_ns): only that episode's ticks, each stamp taken
relative to the episode's start, so two episodes that ran at different sim times compare.
"""

from __future__ import annotations

import hashlib
import struct


def stamp_ns(msg) -> int:
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


def trajectory_digest(joint_states, until_ns: int | None = None,
                      since_ns: int | None = None) -> tuple[str, int]:
    """@return (hex digest, number of ticks) over the joint_states stamped <= until_ns and, given
    since_ns, >= since_ns, with their stamps hashed as stamp - since_ns."""
    by_stamp = {}
    for m in joint_states:
        s = stamp_ns(m)
        if (until_ns is None or s <= until_ns) and (since_ns is None or s >= since_ns):
            by_stamp.setdefault(s, m)
    h = hashlib.sha256()
    for s in sorted(by_stamp):
        m = by_stamp[s]
        h.update(struct.pack("<q", s - (since_ns or 0)))
        h.update(struct.pack(f"<{len(m.position)}d", *m.position))
        h.update(struct.pack(f"<{len(m.velocity)}d", *m.velocity))
    return h.hexdigest(), len(by_stamp)
