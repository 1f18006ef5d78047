"""Triangle meshes read from OBJ or binary STL bytes, simplified with fast-simplification
(quadric edge collapse) and written as OBJ: robosuite's visual meshes hold about 250 000
triangles in all, more than software GL draws at a camera's rate, and at 128 px a tenth of
them looks the same.
"""

from __future__ import annotations

import struct

import numpy as np


def read_mesh(data: bytes, suffix: str) -> tuple[np.ndarray, np.ndarray]:
    """(vertices (n, 3) float64, triangles (m, 3) int) of an .obj (polygons fanned) or a binary
    .stl (its repeated corners merged)."""
    if suffix == ".stl":
        count = struct.unpack_from("<I", data, 80)[0]
        tri = np.frombuffer(data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]),
                            count=count, offset=84)
        corners = tri["v"].reshape(-1, 3).astype(np.float64)
        return merged(corners, np.arange(len(corners)).reshape(-1, 3))
    vertices, faces = [], []
    for line in data.decode("utf-8", "replace").splitlines():
        if line.startswith("v "):
            vertices.append([float(x) for x in line.split()[1:4]])
        elif line.startswith("f "):
            ids = [int(p.split("/")[0]) for p in line.split()[1:]]
            ids = [i - 1 if i > 0 else len(vertices) + i for i in ids]
            faces += [[ids[0], ids[k], ids[k + 1]] for k in range(1, len(ids) - 1)]
    return merged(np.asarray(vertices, dtype=np.float64), np.asarray(faces, dtype=np.int64).reshape(-1, 3))


def merged(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One vertex per position: exporters repeat a corner once per normal or texture
    coordinate, and an edge collapse cannot join what is not connected."""
    unique, index = np.unique(vertices, axis=0, return_inverse=True)
    return unique, index.reshape(-1)[faces]


def simplify(vertices: np.ndarray, faces: np.ndarray, max_faces: int) -> tuple[np.ndarray, np.ndarray]:
    """At most about `max_faces` triangles (the mesh itself when it has no more)."""
    if len(faces) <= max_faces:
        return vertices, faces
    import fast_simplification

    reduction = 1.0 - max_faces / len(faces)
    v, f = fast_simplification.simplify(vertices.astype(np.float32), faces.astype(np.int32), reduction)
    return np.asarray(v, dtype=np.float64), np.asarray(f, dtype=np.int64)


def concatenate(parts: list[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray]:
    """One mesh of several in the same frame."""
    offsets = np.cumsum([0] + [len(v) for v, _ in parts[:-1]])
    return (np.concatenate([v for v, _ in parts]),
            np.concatenate([f + o for (_, f), o in zip(parts, offsets)]))


def obj_bytes(vertices: np.ndarray, faces: np.ndarray) -> bytes:
    lines = [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in vertices]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces]
    return ("\n".join(lines) + "\n").encode()
