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
        self._f8 = np.dtype("<f8")
        self._keys: dict[tuple, list] = {}
        self._h = hashlib.sha256()
        self.count = 0

    def update(self, obs: dict) -> None:
        np, h = self._np, self._h
        keys = self._keys.get(tuple(obs))
        if keys is None:  # an env's observations share their keys: sorted and encoded once
            keys = self._keys[tuple(obs)] = [(k, k.encode()) for k in sorted(obs) if not k.endswith("_image")]
        parts = []
        for key, name in keys:
            v = obs[key]
            parts.append(name)
            # The array's own buffer where it is little-endian float64 already (the env's are).
            parts.append(v if type(v) is np.ndarray and v.dtype == self._f8 and v.flags.c_contiguous
                         else np.ascontiguousarray(v, dtype="<f8").tobytes())
        h.update(b"".join(parts))  # one update of the concatenation is the same hash as one per part
        self.count += 1

    def hexdigest(self) -> str:
        return self._h.hexdigest()
