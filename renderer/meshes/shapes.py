"""Test shapes for mapping and direction checks: a bumpy scan-like blob and a torus knot (no uv),
and uv variants of the sphere (scaled, stretched, a colour-texture-style atlas).

Plain numpy meshes through :func:`renderer.meshes.mesh.build_mesh` (so they get
the same cleanup, normals and box-projection fallback as a loaded file).
"""
from __future__ import annotations

import numpy as np

from renderer.meshes.mesh import Mesh, build_mesh

__all__ = ["icosphere", "blob", "torus_knot", "sphere_with_uv", "part_atlas_uv"]


def icosphere(subdivisions=4):
    """Unit icosphere: ``(positions, faces)``, 20·4^subdivisions faces, vertices shared.

    Examples
    --------
    >>> p, f = icosphere(1)
    >>> p.shape, f.shape
    ((42, 3), (80, 3))
    """
    t = (1.0 + 5 ** 0.5) / 2.0
    p = np.array([[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
                  [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]], np.float64)
    f = np.array([[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2],
                  [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5],
                  [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]], np.int64)
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    for _ in range(int(subdivisions)):
        edges = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
        unique, inverse = np.unique(edges, axis=0, return_inverse=True)
        mid = p[unique[:, 0]] + p[unique[:, 1]]
        mid /= np.linalg.norm(mid, axis=1, keepdims=True)
        m = inverse.reshape(3, -1).T + len(p)
        p = np.vstack([p, mid])
        f = np.concatenate([np.stack([f[:, 0], m[:, 0], m[:, 2]], 1), np.stack([f[:, 1], m[:, 1], m[:, 0]], 1),
                            np.stack([f[:, 2], m[:, 2], m[:, 1]], 1), m])
    return p, f


def blob(subdivisions=6, *, seed=0, bumps=24, amplitude=0.12):
    """A displaced "scan-like" blob without uv: an icosphere pushed along its normals by a sum of random bumps.

    ``subdivisions`` 6 gives 81,920 triangles. The bumps are Gaussian lobes of random
    centre, width and sign plus a fine ripple, like a scanned stone.

    Examples
    --------
    >>> m = blob(3)
    >>> m.n_faces, any("box projection" in n for n in m.notes)
    (1280, True)
    """
    p, f = icosphere(subdivisions)
    rng = np.random.default_rng(seed)
    centres = rng.normal(size=(bumps, 3))
    centres /= np.linalg.norm(centres, axis=1, keepdims=True)
    widths = rng.uniform(0.25, 0.7, bumps)
    heights = rng.uniform(-1.0, 1.0, bumps)
    d2 = ((p[:, None, :] - centres[None]) ** 2).sum(-1)
    r = 1.0 + amplitude * (np.exp(-d2 / widths[None] ** 2) * heights[None]).sum(1)
    r += 0.015 * np.sin(9 * p[:, 0] + 2) * np.sin(11 * p[:, 1] + 1) * np.sin(7 * p[:, 2])
    r *= 1.0 + 0.25 * p[:, 1] ** 2 - 0.1 * p[:, 0]        # not round: elongated, lopsided
    return build_mesh(p * r[:, None], f, name="blob")


def torus_knot(p_turns=2, q_turns=3, *, segments=512, sides=24, tube=0.18):
    """A (p, q) torus knot tube without uv (2, 3: the trefoil).

    Examples
    --------
    >>> m = torus_knot(segments=64, sides=8)
    >>> m.n_faces
    1024
    """
    s = np.linspace(0.0, 2 * np.pi, segments, endpoint=False)

    def curve(a):
        r = 2.0 + np.cos(q_turns * a)
        return np.stack([r * np.cos(p_turns * a), np.sin(q_turns * a), r * np.sin(p_turns * a)], -1)

    c = curve(s)
    tangent = curve(s + 1e-4) - curve(s - 1e-4)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    normal = np.cross(tangent, [0.0, 1.0, 0.0]) + np.cross(tangent, c)     # any normal, smooth along the curve
    normal -= (normal * tangent).sum(1, keepdims=True) * tangent
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    binormal = np.cross(tangent, normal)
    a = np.linspace(0.0, 2 * np.pi, sides, endpoint=False)
    ring = (np.cos(a)[None, :, None] * normal[:, None] + np.sin(a)[None, :, None] * binormal[:, None])
    positions = (c[:, None] + 3 * tube * ring).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(segments), np.arange(sides), indexing="ij")
    v00 = i * sides + j
    v10 = ((i + 1) % segments) * sides + j
    v01 = i * sides + (j + 1) % sides
    v11 = ((i + 1) % segments) * sides + (j + 1) % sides
    faces = np.concatenate([np.stack([v00, v10, v01], -1).reshape(-1, 3), np.stack([v01, v10, v11], -1).reshape(-1, 3)])
    from renderer.meshes.mesh import orient_faces, vertex_normals

    outward = ring.reshape(-1, 3)
    faces, _ = orient_faces(positions, outward, faces)
    return build_mesh(positions, faces, normals=vertex_normals(positions, faces), name="torus_knot")


def sphere_with_uv(kind, *, segments=96):
    """The built-in sphere with its uv replaced: ``"small"`` (× 0.05), ``"large"`` (× 20),
    ``"stretched"`` (u × 8 near the equator falling to × 0.5 at the poles, v squared), ``"atlas"``
    (:func:`part_atlas_uv`).

    Examples
    --------
    >>> float(sphere_with_uv("large", segments=16).uv.max())
    80.0
    """
    from renderer.meshes.primitives import sphere

    m = sphere(segments)
    uv = m.uv.copy()
    if kind == "small":
        uv *= 0.05
    elif kind == "large":
        uv *= 20.0
    elif kind == "stretched":
        v = uv[:, 1] / 2.0
        uv = np.stack([uv[:, 0] * (0.5 + 7.5 * np.sin(np.pi * v) ** 4), 2.0 * v ** 2], 1)
    elif kind == "atlas":
        return part_atlas_uv(m)
    else:
        raise ValueError(f"sphere_with_uv: kind {kind!r} (allowed: small, large, stretched, atlas)")
    return Mesh(m.positions, m.normals, uv, m.faces, m.groups, m.notes + [f"sphere uv: {kind}"])


def part_atlas_uv(mesh, *, parts=6):
    """A colour-texture-style atlas: faces cut into ``parts`` charts (by the dominant axis of their centre),
    each chart planar-projected and packed, shrunk, into its own cell of one [0, 1]² texture.

    One chart per part, a whole object in one tile: the uv a model unwrapped for a colour texture has.

    Examples
    --------
    >>> from renderer.meshes.primitives import sphere
    >>> m = part_atlas_uv(sphere(16))
    >>> bool(m.uv.min() >= 0.0 and m.uv.max() <= 1.0), len(m.groups)
    (True, 6)
    """
    centre = mesh.positions[mesh.faces].mean(axis=1)
    axis = np.argmax(np.abs(centre), axis=1)
    label = 2 * axis + (centre[np.arange(len(centre)), axis] < 0)
    corner = mesh.faces.reshape(-1)
    face_of = np.repeat(np.arange(mesh.n_faces), 3)
    p = mesh.positions[corner]
    lab = label[face_of]
    uv = np.empty((len(corner), 2))
    cols = 3
    for k in range(parts):
        sel = lab == k
        if not sel.any():
            continue
        a = k // 2
        keep = [i for i in range(3) if i != a]
        q = p[sel][:, keep]
        q = (q - q.min(0)) / max(np.ptp(q, 0).max(), 1e-12)
        cell = np.array([k % cols, k // cols], np.float64)
        uv[sel] = (cell + 0.05 + 0.9 * q) / np.array([cols, 2.0])
    groups = {f"part{k}": np.flatnonzero(label == k) for k in range(parts) if (label == k).any()}
    faces = np.arange(len(corner)).reshape(-1, 3)
    return Mesh(p, mesh.normals[corner], uv, faces, groups, list(mesh.notes) + ["uv: one chart per part in one tile"])
