"""openral_client.digest.ObservationDigest: equal observation sequences agree, a change of one
float's last bit or of the order does not, and images are left out."""

from __future__ import annotations

import numpy as np
from openral_client.digest import ObservationDigest


def _digest(seq) -> str:
    d = ObservationDigest()
    for obs in seq:
        d.update(obs)
    return d.hexdigest()


def test_the_digest_sees_every_bit_and_the_order_but_no_image():
    a = {"robot0_joint_pos": np.linspace(0, 1, 7), "obj_pos": np.array([0.1, 0.2, 0.3])}
    b = {"robot0_joint_pos": np.linspace(1, 2, 7), "obj_pos": np.array([0.4, 0.5, 0.6])}
    base = _digest([a, b])
    assert _digest([dict(a), dict(b)]) == base
    assert _digest([a | {"agentview_image": np.zeros((4, 4, 3), np.uint8)}, b]) == base
    nudged = a["obj_pos"].copy()
    nudged[0] = np.nextafter(nudged[0], 1.0)
    assert _digest([a | {"obj_pos": nudged}, b]) != base
    assert _digest([b, a]) != base


def test_the_digest_is_sha256_over_sorted_keys_and_little_endian_float64_whatever_the_input():
    import hashlib

    seq = [{"b": np.arange(6.0)[::2], "a": np.array([1, 2], dtype=np.float32), "c": [0.5, 1.5],
            "d": np.array([3.0], dtype=">f8"), "e_image": np.ones((2, 2))},
           {"a": np.array([3.0, 4.0]), "b": np.zeros(3), "c": np.array([7, 8]), "d": np.array([2.0])}]
    h = hashlib.sha256()
    for obs in seq:
        for key in sorted(k for k in obs if not k.endswith("_image")):
            h.update(key.encode())
            h.update(np.ascontiguousarray(obs[key], dtype="<f8").tobytes())
    assert _digest(seq) == h.hexdigest()
