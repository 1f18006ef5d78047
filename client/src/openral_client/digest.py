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


class ObservationDigest:
    """The same idea over an episode's observations as OpenRalEnv returns them (reset's, then
    each step's): SHA-256 over every non-image key in sorted order, as little-endian float64.
    Two runs of one seed agree on it exactly when the policy saw the same numbers throughout,
    however the episodes were spread over processes, batches or hosts."""

    def __init__(self) -> None:
        import numpy as np

        self._np = np
        self._h = hashlib.sha256()
        self.count = 0

    def update(self, obs: dict) -> None:
        np = self._np
        for key in sorted(obs):
            if key.endswith("_image"):
                continue
            self._h.update(key.encode())
            self._h.update(np.ascontiguousarray(obs[key], dtype="<f8").tobytes())
        self.count += 1

    def hexdigest(self) -> str:
        return self._h.hexdigest()
