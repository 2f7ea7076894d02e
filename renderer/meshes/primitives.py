"""Analytic meshes: sphere, torus, a flat quad and a box, with exact normals and uv.

All fit the unit bounding sphere centred at the origin (Y up), faces are
counter-clockwise seen from outside, and normals are the analytic ones.
"""
from __future__ import annotations

import numpy as np

from hatchgen.errors import InputError
from renderer.meshes.mesh import Mesh, orient_faces

__all__ = ["sphere", "torus", "quad", "box", "grid_faces"]


def grid_faces(rows, cols):
    """Two triangles per cell of a ``(rows+1) x (cols+1)`` vertex grid (row-major).

    Examples
    --------
    >>> grid_faces(1, 1).tolist()
    [[0, 1, 2], [2, 1, 3]]
    """
    i, j = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    v00 = (i * (cols + 1) + j).reshape(-1)
    v01, v10 = v00 + 1, v00 + cols + 1
    v11 = v10 + 1
    return np.stack([np.stack([v00, v01, v10], 1), np.stack([v10, v01, v11], 1)], 1).reshape(-1, 3)


def _check_segments(segments, minimum, name="segments"):
    if isinstance(segments, bool) or not isinstance(segments, (int, np.integer)) or not minimum <= segments <= 4096:
        raise InputError(f"{name}: {segments!r} is not an integer in range (allowed: {minimum}..4096)")
    return int(segments)


def sphere(segments=64, *, uv_repeats=(4.0, 2.0)):
    """Unit UV sphere: ``segments`` around, ``segments // 2`` from pole to pole.

    Position = normal = (sinθ·cosφ, cosθ, sinθ·sinφ); u = repeats·φ/2π,
    v = repeats·(1 − θ/π). The poles get one vertex per longitude (at the
    middle of its cell, so the pole triangles have the right uv) and one
    triangle per cell: no zero-area faces, no zero normals.

    Examples
    --------
    >>> m = sphere(8)
    >>> m.positions.shape, m.faces.shape
    ((43, 3), (48, 3))
    >>> bool(np.allclose(np.linalg.norm(m.positions, axis=1), 1.0))
    True
    """
    around = _check_segments(segments, 3)
    rows = max(around // 2, 2)
    theta = np.linspace(0.0, np.pi, rows + 1)
    phi = np.linspace(0.0, 2.0 * np.pi, around + 1)
    t, f = np.meshgrid(theta, phi, indexing="ij")
    # pole vertices sit at the middle longitude of their cell (the last column is unused there)
    half = np.pi / around
    f = f.copy()
    f[0, :] -= half  # the top-row triangles use column j+1 for cell j
    f[-1, :] += half  # the bottom-row triangles use column j
    normals = np.stack([np.sin(t) * np.cos(f), np.cos(t), np.sin(t) * np.sin(f)], axis=-1).reshape(-1, 3)
    normals[: around + 1] = [0.0, 1.0, 0.0]
    normals[-(around + 1) :] = [0.0, -1.0, 0.0]
    uv = np.stack([uv_repeats[0] * f / (2 * np.pi), uv_repeats[1] * (1.0 - t / np.pi)], axis=-1).reshape(-1, 2)
    cells = grid_faces(rows, around).reshape(rows, around, 2, 3)
    # top row: keep the triangle that has one pole vertex; bottom row likewise
    faces = np.concatenate([cells[0, :, 1], cells[1:-1].reshape(-1, 3), cells[-1, :, 0]])
    faces, _ = orient_faces(normals, normals, faces)
    used = np.unique(faces)
    remap = np.full(len(normals), -1)
    remap[used] = np.arange(len(used))
    positions = normals[used].copy()
    return Mesh(positions, normals[used].copy(), uv[used], remap[faces], {"sphere": np.arange(len(faces))},
                [f"sphere: {around} segments, unit radius, analytic normals"])


def torus(major=1.0, minor=0.35, segments=64, *, uv_repeats=(6.0, 2.0)):
    """Torus around the Y axis, scaled to the unit bounding sphere.

    Position ((R + r·cosψ)·cosφ, r·sinψ, (R + r·cosψ)·sinφ) / (R + r),
    normal (cosψ·cosφ, sinψ, cosψ·sinφ); u along the ring, v around the tube.

    Examples
    --------
    >>> m = torus(segments=16)
    >>> round(float(np.linalg.norm(m.positions, axis=1).max()), 12)
    1.0
    """
    around = _check_segments(segments, 3)
    if not (np.isfinite(major) and np.isfinite(minor) and 0.0 < minor < major):
        raise InputError(f"torus: major={major!r}, minor={minor!r} (allowed: 0 < minor < major, finite)")
    tube = max(around // 2, 3)
    phi = np.linspace(0.0, 2.0 * np.pi, around + 1)
    psi = np.linspace(0.0, 2.0 * np.pi, tube + 1)
    f, s = np.meshgrid(phi, psi, indexing="ij")
    ring = major + minor * np.cos(s)
    positions = np.stack([ring * np.cos(f), minor * np.sin(s), ring * np.sin(f)], -1).reshape(-1, 3)
    normals = np.stack([np.cos(s) * np.cos(f), np.sin(s), np.cos(s) * np.sin(f)], -1).reshape(-1, 3)
    uv = np.stack([uv_repeats[0] * f / (2 * np.pi), uv_repeats[1] * s / (2 * np.pi)], -1).reshape(-1, 2)
    faces, _ = orient_faces(positions, normals, grid_faces(around, tube))
    return Mesh(positions / (major + minor), normals, uv, faces, {"torus": np.arange(len(faces))},
                [f"torus: R={major:g}, r={minor:g}, {around} segments, scaled to a unit bounding sphere"])


def quad(*, half_size=np.sqrt(0.5), repeats=1.0, axis="z"):
    """A flat square facing +Z (or +Y, +X), uv from 0 to ``repeats``.

    Examples
    --------
    >>> m = quad(half_size=1.0, repeats=2.0)
    >>> m.uv.max(), m.normals[0].tolist()
    (np.float64(2.0), [0.0, 0.0, 1.0])
    """
    s = float(half_size)
    xy = np.array([[-s, -s], [s, -s], [-s, s], [s, s]])
    uv = (xy / (2 * s) + 0.5) * repeats
    zeros = np.zeros((4, 1))
    layouts = {
        "z": (np.hstack([xy, zeros]), [0.0, 0.0, 1.0]),
        "y": (np.hstack([xy[:, :1], zeros, -xy[:, 1:]]), [0.0, 1.0, 0.0]),
        "x": (np.hstack([zeros, xy[:, 1:], -xy[:, :1]]), [1.0, 0.0, 0.0]),
    }
    if axis not in layouts:
        raise InputError(f"quad axis: {axis!r} (allowed: x, y, z)")
    positions, normal = layouts[axis]
    normals = np.tile(normal, (4, 1))
    faces, _ = orient_faces(positions, normals, grid_faces(1, 1))
    return Mesh(positions, normals, uv, faces, {"quad": np.arange(2)}, [f"quad facing +{axis.upper()}"])


def box():
    """A cube with flat faces (4 vertices and one normal each), uv 0..1 per face, fitting the unit sphere.

    Examples
    --------
    >>> m = box()
    >>> len(m.positions), len(m.faces), round(float(np.linalg.norm(m.positions, axis=1).max()), 6)
    (24, 12, 1.0)
    """
    s = 1.0 / np.sqrt(3.0)
    positions, normals, uv, faces = [], [], [], []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            normal = np.zeros(3)
            normal[axis] = sign
            u, v = np.eye(3)[(axis + 1) % 3], np.eye(3)[(axis + 2) % 3]
            corners = [sign * s * normal + s * (a * u + b * v) for a, b in ((-1, -1), (1, -1), (-1, 1), (1, 1))]
            positions.extend(corners)
            normals.extend([normal] * 4)
            uv.extend([(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)])
            faces.extend((grid_faces(1, 1) + 4 * (len(positions) // 4 - 1)).tolist())
    positions, normals = np.array(positions), np.array(normals)
    faces, _ = orient_faces(positions, normals, np.array(faces))
    return Mesh(positions, normals, np.array(uv), faces, {"box": np.arange(len(faces))}, ["box: a cube, flat faces"])
