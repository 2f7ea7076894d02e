"""Meshes made in the tests of issue 18: shared vertices, no normals (as CAD exporters and scanners write them)."""
from __future__ import annotations

import numpy as np

__all__ = ["cube", "extrusion", "cylinder", "icosphere", "blob", "quad", "flat_figure", "faceted"]


def cube():
    """Unit cube, 8 shared vertices, 12 outward triangles."""
    v = np.array([(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    f = np.array([(1, 3, 2), (1, 2, 0), (5, 6, 7), (5, 4, 6), (1, 4, 5), (1, 0, 4), (3, 7, 6), (3, 6, 2), (1, 5, 7),
                  (1, 7, 3), (0, 2, 6), (0, 6, 4)])
    return v, f


def extrusion(depth=1.5):
    """A three-step staircase profile extruded along -z: 16 shared vertices, convex and concave 90° creases."""
    prof = np.array([(0, 0), (3, 0), (3, 1), (2, 1), (2, 2), (1, 2), (1, 3), (0, 3)], float)
    n = len(prof)
    v = np.vstack([np.c_[prof, np.zeros(n)], np.c_[prof, np.full(n, -depth)]])
    front = [(0, i, i + 1) for i in range(1, n - 1)]          # the profile is star-shaped from (0, 0)
    back = [(n, n + i + 1, n + i) for i in range(1, n - 1)]
    side = []
    for i in range(n):
        j = (i + 1) % n
        side += [(i, n + i, n + j), (i, n + j, j)]
    return v, _outward(v, np.array(front + back + side), centre=None)


def cylinder(segments=32, height=2.0):
    """Closed cylinder; the cap rims are the same vertices as the side's top and bottom rings."""
    a = 2 * np.pi * np.arange(segments) / segments
    ring = np.c_[np.cos(a), np.sin(a)]
    top = np.c_[ring[:, 0], np.full(segments, height / 2), ring[:, 1]]
    bottom = np.c_[ring[:, 0], np.full(segments, -height / 2), ring[:, 1]]
    v = np.vstack([top, bottom, [[0, height / 2, 0], [0, -height / 2, 0]]])
    i = np.arange(segments)
    j = (i + 1) % segments
    ct, cb = 2 * segments, 2 * segments + 1
    f = np.vstack([np.c_[i, j, segments + j], np.c_[i, segments + j, segments + i],
                   np.c_[np.full(segments, ct), j, i], np.c_[np.full(segments, cb), segments + i, segments + j]])
    return v, _outward(v, f, centre=np.zeros(3))


def _outward(v, f, centre):
    """Wind every face so its normal points away from ``centre`` (default: flip none but the steps' sides)."""
    p = v[f]
    normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    if centre is None:   # extrusion: front at z=0 faces +z, back faces -z; sides are wound outward already
        return f
    bad = np.einsum("ij,ij->i", normal, p.mean(axis=1) - centre) < 0
    f = f.copy()
    f[bad] = f[bad][:, [0, 2, 1]]
    return f


def icosphere(subdivisions=2):
    import trimesh

    m = trimesh.creation.icosphere(subdivisions=subdivisions)
    return np.asarray(m.vertices, float), np.asarray(m.faces)


def blob(subdivisions=4, noise=0.02, seed=0):
    """A smooth displaced sphere with per-vertex radial noise: a few hundred isolated edges sharper than 60°."""
    v, f = icosphere(subdivisions)
    rng = np.random.default_rng(seed)
    r = 1 + 0.25 * np.sin(3 * v[:, 0]) * np.cos(2 * v[:, 1]) + 0.15 * np.sin(4 * v[:, 2] + 1)
    r = r + noise * rng.standard_normal(len(v))
    return v * r[:, None], f


def quad(plane):
    """Two triangles spanning [-1, 1]² in the ``"xy"``, ``"yz"`` or ``"xz"`` plane (normal +z, +x, +y)."""
    axes = {"xy": (0, 1, 2), "yz": (1, 2, 0), "xz": (2, 0, 1)}[plane]
    square = np.array([(-1, -1), (1, -1), (1, 1), (-1, 1)], float)
    v = np.zeros((4, 3))
    v[:, axes[0]], v[:, axes[1]] = square[:, 0], square[:, 1]
    return v, np.array([(0, 1, 2), (0, 2, 3)])


def flat_figure():
    """A flat five-pointed star in the z = 0 plane (a fan of 10 triangles around its centre)."""
    k = np.arange(10)
    radius = np.where(k % 2 == 0, 1.0, 0.4)
    angle = np.pi / 2 + k * np.pi / 5
    v = np.vstack([[0.0, 0.0, 0.0], np.c_[radius * np.cos(angle), radius * np.sin(angle), np.zeros(10)]])
    return v, np.c_[np.zeros(10, int), 1 + k, 1 + (k + 1) % 10]


def faceted(v, f):
    """The same surface with every face on its own vertices and its face normal (a file with split normals)."""
    p = v[f].reshape(-1, 3)
    tri = p.reshape(-1, 3, 3)
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n = np.repeat(n / np.linalg.norm(n, axis=1, keepdims=True), 3, axis=0)
    return p, np.arange(len(p)).reshape(-1, 3), n
