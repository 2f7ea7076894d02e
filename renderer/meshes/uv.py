"""Fallback uv for meshes that have none: a box projection by the dominant normal axis.

Each face is projected onto the side of a cube that its geometric normal
faces most (+X, -X, +Y, -Y, +Z, -Z). Vertices shared by faces of different
sides are split, so no triangle straddles two projections (no smeared
strokes across a triangle). Side faces keep v along +Y (up), so hatching
drawn "upright" in the atlas stays upright on the model.

Scale: ``BOX_UV_REPEATS_PER_UNIT`` texture repeats per unit length. For a
mesh normalized to the unit bounding sphere that is 4 repeats across the
diameter, about the density the teapot's patch uv gives (its body patches
span ~0.7 units each).
"""
from __future__ import annotations

import numpy as np

__all__ = ["box_uv", "BOX_UV_REPEATS_PER_UNIT"]

BOX_UV_REPEATS_PER_UNIT = 2.0

# side index = 2*axis + (normal component < 0); for each side: (u axis, u sign, v axis, v sign),
# chosen so each side is seen un-mirrored from outside.
_SIDES = np.array(
    [
        [2, -1.0, 1, 1.0],  # +X: u = -z, v = y
        [2, 1.0, 1, 1.0],  # -X: u = z, v = y
        [0, 1.0, 2, -1.0],  # +Y: u = x, v = -z
        [0, 1.0, 2, 1.0],  # -Y: u = x, v = z
        [0, 1.0, 1, 1.0],  # +Z: u = x, v = y
        [0, -1.0, 1, 1.0],  # -Z: u = -x, v = y
    ]
)


def box_uv(positions, normals, faces, *, repeats_per_unit=BOX_UV_REPEATS_PER_UNIT):
    """Box-project uv per face; return ``(positions, normals, uv, faces)`` with split vertices.

    Parameters
    ----------
    positions, normals : ndarray (N, 3) float64
    faces : ndarray (M, 3) int
    repeats_per_unit : float
        Texture repeats per unit of length.

    Returns
    -------
    positions, normals : ndarray (K, 3), K >= N (vertices on several sides are duplicated)
    uv : ndarray (K, 2) float64
    faces : ndarray (M, 3) int64, same face order (face groups stay valid)

    Examples
    --------
    >>> p = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> n = np.tile([0.0, 0, 1], (3, 1))
    >>> _, _, uv, f = box_uv(p, n, np.array([[0, 1, 2]]), repeats_per_unit=1.0)
    >>> uv.tolist()
    [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]
    """
    positions = np.asarray(positions, dtype=np.float64)
    normals = np.asarray(normals, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    a, b, c = (positions[faces[:, k]] for k in range(3))
    face_normal = np.cross(b - a, c - a)
    # faces with a vanishing geometric normal fall back to their vertex normals' sum
    weak = np.einsum("ij,ij->i", face_normal, face_normal) <= 1e-30
    if weak.any():
        face_normal[weak] = normals[faces[weak]].sum(axis=1)
    axis = np.argmax(np.abs(face_normal), axis=1)
    negative = face_normal[np.arange(len(faces)), axis] < 0
    side = 2 * axis + negative

    key = faces * 6 + side[:, None]  # (vertex, side) pairs
    unique_key, inverse = np.unique(key.reshape(-1), return_inverse=True)
    vertex = unique_key // 6
    vertex_side = (unique_key % 6).astype(np.int64)
    rule = _SIDES[vertex_side]
    p = positions[vertex]
    rows = np.arange(len(vertex))
    uv = np.stack(
        [p[rows, rule[:, 0].astype(int)] * rule[:, 1], p[rows, rule[:, 2].astype(int)] * rule[:, 3]], axis=1
    )
    return p, normals[vertex], uv * repeats_per_unit, inverse.reshape(faces.shape).astype(np.int64)
