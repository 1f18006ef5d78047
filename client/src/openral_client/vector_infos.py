"""Gymnasium's vector infos of K envs' infos at once.

gymnasium.vector.VectorEnv._add_info merges one env's info at a time, making every key's array
and mask on the first env and filling it env by env: most of a vector step's own time once the
observations are batched in one call. merged() gives the same dict (keys, values, dtypes and
`_key` masks) in a few arrays (one per value type) where every env has the same keys of plain scalars or dicts
of them, and falls back to _add_info, env by env, for anything else.
"""

from __future__ import annotations

import numpy as np

_SCALARS = (int, float, bool)


def merged(env_infos: list[dict], add_info) -> dict:
    """What `infos = add_info(infos, env_infos[i], i)` for i = 0 .. K-1, from {}, returns.
    `add_info`: the vector env's bound _add_info (it knows num_envs, which must be K)."""
    fast = _merged(env_infos)
    if fast is not None:
        return fast
    infos: dict = {}
    for i, info in enumerate(env_infos):
        infos = add_info(infos, info, i)
    return infos


def _merged(env_infos: list[dict]) -> dict | None:
    first = env_infos[0]
    keys = list(first)
    types = tuple(map(type, first.values()))
    if "final_obs" in first or any(
            list(info) != keys or tuple(map(type, info.values())) != types for info in env_infos[1:]):
        return None
    columns = list(zip(*(info.values() for info in env_infos)))  # per key, its K values
    values: list = [None] * len(keys)
    by_type: dict[type, list[int]] = {}  # the scalar keys, one (keys, K) array per type
    for j, (t, column) in enumerate(zip(types, columns)):
        if t is dict:
            values[j] = _merged(list(column)) if any(column) else {}
            if values[j] is None:
                return None
        elif t in _SCALARS or issubclass(t, np.number):
            by_type.setdefault(t, []).append(j)
        else:
            return None
    for t, group in by_type.items():
        for j, row in zip(group, np.array([columns[j] for j in group], dtype=t)):
            values[j] = row
    out: dict = {}
    for key, value, mask in zip(keys, values, np.ones((len(keys), len(env_infos)), dtype=np.bool_)):
        out[key] = value
        out[f"_{key}"] = mask
    return out
