"""Crease-aware vertex normals for meshes whose file brings none (the auto-smooth of Blender and trimesh).

A vertex normal is the corner-angle-weighted mean of the face normals of one
*smooth group* of the vertex's fan: two faces sharing an edge are in the same
group when the angle between their normals is at most ``crease_angle``.
A vertex is split only where sharp edges actually cut its fan into several
groups, so an isolated sharp edge (noise on a scan: its end vertices' fans
stay connected around the other side) changes nothing, while every vertex on
a crease path (a cube edge, the rim of a cylinder cap) gets one normal per side.

Topology is read on positions welded within ``WELD`` (the mesh fits the unit
sphere), so triangle soup (STL) and vertices duplicated at uv seams or part
boundaries are smoothed across when the surface is smooth there; the output
never merges two input vertices (uv seams and parts stay as they are), it only
splits. Faces wound against their neighbours are compared with the neighbour
flipped, and each output normal is given in its own face's winding. Edges with
more than two faces (non-manifold) join the faces whose normals agree.

Everything is vectorized (sorts, bincounts and one or two sparse connected
component labellings); no Python loop over faces or vertices.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["CREASE_ANGLE", "WELD", "crease_normals", "weld_ids", "corner_angles"]

#: default [mesh].crease_angle in degrees: edges whose faces' normals differ by more are creases.
#: Chosen by measurement (README "Normals"): at 60 degrees the noisy displaced blob of the tests has as
#: many strong-edge pixels as with smooth normals while 90-degree CAD creases split.
CREASE_ANGLE = 60.0
#: vertices closer than this (the mesh fits the unit sphere) are one vertex for the topology;
#: the same tolerance as the crease lines of :func:`renderer.gpu.edges.crease_edges`
WELD = 1e-5


def weld_ids(positions, *, weld=WELD):
    """One id per position cell of size ``weld``: vertices that round to the same cell share an id.

    Examples
    --------
    >>> weld_ids(np.array([[0.0, 0, 0], [1, 0, 0], [0, 0, 1e-7]])).tolist()
    [0, 1, 0]
    """
    cell = np.round(np.asarray(positions, np.float64) / weld)
    low = cell.min(axis=0)
    span = cell.max(axis=0) - low
    if (span < 2**20).all():       # three 21-bit cell indices packed into one int64: a 1-D unique (fast)
        packed = (cell - low).astype(np.int64)
        _, ids = np.unique((packed[:, 0] << 42) | (packed[:, 1] << 21) | packed[:, 2], return_inverse=True)
    else:
        _, ids = np.unique(cell.astype(np.int64), axis=0, return_inverse=True)
    return ids.reshape(-1).astype(np.int64)


def corner_angles(positions, faces, *, twice_area=None):
    """Interior angle (radians) at each corner, ``(M, 3)``; ``twice_area`` (|face normal|) if known.

    Examples
    --------
    >>> p = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> (corner_angles(p, np.array([[0, 1, 2]])) * 4 / np.pi).round(6).tolist()
    [[2.0, 1.0, 1.0]]
    """
    p = np.asarray(positions, np.float64)
    a, b, c = (p[faces[:, k]] for k in range(3))
    ab, bc, ca = b - a, c - b, a - c
    if twice_area is None:                                         # |sin| x |e1| |e2|, the same at every corner
        twice_area = np.linalg.norm(np.cross(ab, -ca), axis=1)
    dots = -np.stack([np.einsum("ij,ij->i", ab, ca), np.einsum("ij,ij->i", bc, ab), np.einsum("ij,ij->i", ca, bc)], 1)
    return np.arctan2(twice_area[:, None], dots)


def _edge_incidences(welded):
    """Directed face edges sorted by undirected key: ``(key, face, forward, corner_lo, corner_hi)``.

    Edge k of a face runs from its corner k to corner k+1; incidence ``i`` of the sorted list is corner
    ``order[i]``. Edges whose two ends weld into one vertex are left out.
    """
    start = welded.reshape(-1)
    end = welded[:, [1, 2, 0]].reshape(-1)
    key = np.minimum(start, end) * (int(welded.max()) + 1) + np.maximum(start, end)
    collapsed = start == end
    key[collapsed] = -1                                 # sorted first, then dropped
    order = np.argsort(key, kind="stable")[int(np.count_nonzero(collapsed)):]
    forward = start[order] < end[order]
    corner_next = order + 1 - 3 * (order % 3 == 2)
    corner_lo = np.where(forward, order, corner_next)
    return key[order], order // 3, forward, corner_lo, order + corner_next - corner_lo


def _face_pairs(key):
    """Index pairs ``(a, b)`` into the sorted incidences to compare: each with the first and the previous
    incidence of its edge (two faces: the one pair; more: a star plus a chain)."""
    index = np.arange(len(key))
    new_edge = np.r_[True, key[1:] != key[:-1]]
    first = np.maximum.accumulate(np.where(new_edge, index, 0))
    later = index[~new_edge]
    previous = later - 1
    star = first[later]
    chain = previous != star
    return np.r_[star, previous[chain]], np.r_[later, later[chain]]


def _unit_rows(v, fallback):
    """Rows of ``v`` scaled to unit length; rows with squared length <= 1e-24 (or non-finite) -> ``fallback``."""
    length2 = np.einsum("ij,ij->i", v, v)
    ok = np.isfinite(length2) & (length2 > 1e-24)
    out = np.broadcast_to(fallback, v.shape).copy()
    out[ok] = v[ok] / np.sqrt(length2[ok])[:, None]
    return out


def _first_and_inverse(key):
    """``np.unique(key, return_index=True, return_inverse=True)[1:]`` with an unstable sort: ``first`` is
    *a* position of each distinct key (ascending), not necessarily the first one."""
    perm = np.argsort(key)
    ordered = key[perm]
    new = np.empty(len(key), bool)
    new[:1] = True
    np.not_equal(ordered[1:], ordered[:-1], out=new[1:])
    inverse = np.empty(len(key), np.int64)
    inverse[perm] = np.cumsum(new) - 1
    return perm[new], inverse


def _components(n, a, b):
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    graph = coo_matrix((np.ones(len(a), np.int8), (a, b)), shape=(n, n))
    return connected_components(graph, directed=False)[1].astype(np.int64)


def _orientation(n_faces, face_a, face_b, consistent):
    """+1/-1 per face so that faces joined across an edge agree in winding (orientable parts)."""
    if consistent.all():
        return np.ones(n_faces)
    a = np.r_[face_a, face_a + n_faces]
    b = np.r_[np.where(consistent, face_b, face_b + n_faces), np.where(consistent, face_b + n_faces, face_b)]
    labels = _components(2 * n_faces, a, b)
    return np.where(labels[:n_faces] <= labels[n_faces:], 1.0, -1.0)


def crease_normals(positions, faces, *, crease_angle=CREASE_ANGLE, keep=None, weld=WELD):
    """Split vertices along creases; return ``(source, normals, faces, n_crease_edges)``.

    Parameters
    ----------
    positions : ndarray (N, 3) float64
    faces : ndarray (M, 3) int, no degenerate faces (see :func:`renderer.meshes.mesh.build_mesh`)
    crease_angle : float
        Degrees in [0, 180]: faces whose normals differ by more are not smoothed together
        (0: flat shading, 180: smooth everywhere).
    keep : ndarray (N,) bool, optional
        Vertices that already have a normal: never split (their normal is the caller's).
    weld : float
        Position tolerance of the topology.

    Returns
    -------
    source : ndarray (K,) int64, the input vertex of each output vertex (K >= N, in input order)
    normals : ndarray (K, 3) float64, unit (rows of ``keep`` vertices are zero: fill them)
    faces : ndarray (M, 3) int64, same face order
    n_crease_edges : int, edges (between two faces) sharper than ``crease_angle``

    Examples
    --------
    Two squares folded by 90 degrees along a shared edge: the two vertices on the fold split.

    >>> p = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [1, 0, -1], [1, 1, -1]])
    >>> f = np.array([[0, 1, 2], [0, 2, 3], [1, 4, 5], [1, 5, 2]])
    >>> source, n, f2, creases = crease_normals(p, f)
    >>> source.tolist(), creases
    ([0, 1, 1, 2, 2, 3, 4, 5], 1)
    >>> n.round(6).tolist()[:3]
    [[0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]
    >>> len(crease_normals(p, f, crease_angle=120.0)[0])
    6
    """
    positions = np.asarray(positions, np.float64)
    faces = np.asarray(faces, np.int64)
    n_faces = len(faces)
    a, b, c = (positions[faces[:, k]] for k in range(3))
    cross = np.cross(b - a, c - a)
    del a, b, c
    twice_area = np.sqrt(np.einsum("ij,ij->i", cross, cross))
    unit = _unit_rows(cross, np.zeros(3))
    key, face, forward, corner_lo, corner_hi = _edge_incidences(weld_ids(positions, weld=weld)[faces])
    a, b = _face_pairs(key)
    consistent = forward[a] != forward[b]
    cos = np.einsum("ij,ij->i", unit[face[a]], unit[face[b]]) * np.where(consistent, 1.0, -1.0)
    smooth = cos >= math.cos(math.radians(crease_angle)) - 1e-12 * (crease_angle >= 180.0)
    n_crease_edges = len(np.unique(key[b[~smooth]]))
    a, b, consistent = a[smooth], b[smooth], consistent[smooth]
    labels = _components(3 * n_faces, np.r_[corner_lo[a], corner_hi[a]], np.r_[corner_lo[b], corner_hi[b]])
    sign = _orientation(n_faces, face[a], face[b], consistent)
    corner_sign = np.repeat(sign, 3)
    weights = corner_angles(positions, faces, twice_area=twice_area) * sign[:, None]            # (M, 3), in each face's winding
    n_groups = int(labels.max()) + 1
    group_sum = np.stack([np.bincount(labels, weights=(weights * unit[:, k, None]).reshape(-1), minlength=n_groups)
                          for k in range(3)], axis=1)
    group_unit = _unit_rows(group_sum, np.full(3, np.nan))
    cancelled = np.isnan(group_unit[:, 0])
    if cancelled.any():                                  # a group whose sum cancels: the normal of one of its faces
        one_corner = np.zeros(n_groups, np.int64)
        one_corner[labels] = np.arange(len(labels))
        pick = one_corner[cancelled]
        group_unit[cancelled] = _unit_rows(corner_sign[pick, None] * unit[pick // 3], np.array([0.0, 1.0, 0.0]))
    vertex = faces.reshape(-1)
    group = labels * 2 + (corner_sign < 0)
    if keep is not None:
        group = np.where(np.asarray(keep, bool)[vertex], -1, group)
    first, inverse = _first_and_inverse(vertex * (2 * n_groups + 1) + group + 1)
    normals = corner_sign[first, None] * group_unit[labels[first]]
    if keep is not None:
        normals[np.asarray(keep, bool)[vertex[first]]] = 0.0
    return vertex[first], normals, inverse.reshape(-1, 3), n_crease_edges
