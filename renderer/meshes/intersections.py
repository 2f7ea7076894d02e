"""Where the parts of a mesh pierce each other: the segments of the curve along which two face groups cross.

A mesh made of parts that interpenetrate (the teapot's spout and handle go into its body) shows a
geometric edge along the curve where they meet, though no mesh edge lies there. :func:`part_crossings`
finds that curve as line segments, one per pair of crossing triangles of different groups (exact
triangle-triangle intersection, vectorized; candidate pairs from a k-d tree of bounding spheres),
so that edge anti-aliasing can smooth it like any other feature edge.

Examples
--------
>>> import numpy as np
>>> p = np.array([[-1.0, 0, -1], [1, 0, -1], [0, 0, 1],       # a triangle in the plane y = 0 ...
...               [0.0, -1, 0], [0, 1, 0], [0, 0, -5]])      # ... pierced by one in the plane x = 0
>>> s = part_crossings(p, np.array([[0, 1, 2], [3, 4, 5]]), [0, 1])
>>> s.shape, np.round(np.sort(s[0, :, 2]), 3).tolist()
((1, 2, 3), [-1.0, 0.0])
"""
from __future__ import annotations

import numpy as np

__all__ = ["part_crossings", "triangle_crossings"]


def _plane_crossing(tri, normal, origin):
    """The two points where the edges of each triangle cross a plane, and whether the triangle straddles it."""
    d = np.einsum("kij,kj->ki", tri - origin[:, None, :], normal)
    d = np.where(d == 0.0, 1e-300, d)                 # a vertex on the plane counts on its positive side
    pos = d > 0.0
    n_pos = pos.sum(axis=1)
    straddles = (n_pos == 1) | (n_pos == 2)
    lone = np.where(n_pos == 1, np.argmax(pos, axis=1), np.argmin(pos, axis=1))   # the vertex alone on its side
    k = np.arange(len(tri))
    ends = []
    for step in (1, 2):
        other = (lone + step) % 3
        di, dj = d[k, lone], d[k, other]
        t = np.where(straddles, di / np.where(straddles, di - dj, 1.0), 0.0)
        ends.append(tri[k, lone] + (tri[k, other] - tri[k, lone]) * t[:, None])
    return np.stack(ends, axis=1), straddles


def triangle_crossings(a, b) -> tuple:
    """``(segments, hit)``: the segment along which triangle ``a[k]`` crosses triangle ``b[k]``, per pair.

    Parameters
    ----------
    a, b : (K, 3, 3) arrays
        Pairs of triangles (three corners each).

    Returns
    -------
    segments : (K, 2, 3) float64 array
        Both ends of each pair's crossing segment (meaningless where ``hit`` is False).
    hit : (K,) bool array
        Whether the pair crosses along a segment of positive length (coplanar pairs do not count).

    Examples
    --------
    >>> a = np.array([[[-1.0, 0, -1], [1, 0, -1], [0, 0, 1]]])
    >>> seg, hit = triangle_crossings(a, a[:, :, [1, 0, 2]])     # the same triangle turned to the plane x = 0
    >>> hit.tolist(), np.round(seg[0, :, 2], 3).tolist()
    ([True], [-1.0, 1.0])
    """
    a, b = np.asarray(a, np.float64), np.asarray(b, np.float64)
    na = np.cross(a[:, 1] - a[:, 0], a[:, 2] - a[:, 0])
    nb = np.cross(b[:, 1] - b[:, 0], b[:, 2] - b[:, 0])
    ends_a, cross_a = _plane_crossing(a, nb, b[:, 0])
    ends_b, cross_b = _plane_crossing(b, na, a[:, 0])
    line = np.cross(na, nb)
    hit = cross_a & cross_b & (np.einsum("ij,ij->i", line, line) > 1e-30)
    ends = np.concatenate([ends_a, ends_b], axis=1)                      # (K, 4, 3): a's two, then b's two
    t = np.einsum("kij,kj->ki", ends, line)
    lo_a, lo_b = np.argmin(t[:, :2], axis=1), 2 + np.argmin(t[:, 2:], axis=1)
    hi_a, hi_b = np.argmax(t[:, :2], axis=1), 2 + np.argmax(t[:, 2:], axis=1)
    k = np.arange(len(a))
    lo = np.where(t[k, lo_a] >= t[k, lo_b], lo_a, lo_b)                  # the overlap of the two intervals
    hi = np.where(t[k, hi_a] <= t[k, hi_b], hi_a, hi_b)
    hit &= t[k, hi] > t[k, lo]
    return np.stack([ends[k, lo], ends[k, hi]], axis=1), hit


def _candidate_pairs(centre, radius, first, second):
    """Pairs (i in ``first``, j in ``second``) of faces whose bounding spheres overlap."""
    from scipy.spatial import cKDTree

    reach = float(radius[first].max() + radius[second].max())
    near = cKDTree(centre[first]).query_ball_tree(cKDTree(centre[second]), r=reach)
    counts = np.fromiter((len(v) for v in near), np.int64, len(near))
    i = np.repeat(first, counts)
    j = second[np.fromiter((x for v in near for x in v), np.int64, int(counts.sum()))]
    keep = np.linalg.norm(centre[i] - centre[j], axis=1) <= radius[i] + radius[j]
    return i[keep], j[keep]


def part_crossings(positions, faces, face_group, *, chunk: int = 200_000) -> np.ndarray:
    """``(S, 2, 3)`` float64: the segments along which faces of different groups cross each other.

    ``face_group`` labels each face; faces of one group are never tested against each other, so a
    mesh of one group costs nothing. Pairs sharing a vertex index are skipped (they touch, not cross).
    """
    positions = np.asarray(positions, np.float64)
    faces = np.asarray(faces, np.int64).reshape(-1, 3)
    group = np.asarray(face_group)
    labels = np.unique(group)
    if len(labels) < 2 or len(faces) == 0:
        return np.zeros((0, 2, 3))
    tri = positions[faces]
    lo, hi = tri.min(axis=1), tri.max(axis=1)
    centre, radius = (lo + hi) / 2.0, np.linalg.norm(hi - lo, axis=1) / 2.0
    out = []
    for x, gx in enumerate(labels):
        for gy in labels[x + 1:]:
            first, second = np.flatnonzero(group == gx), np.flatnonzero(group == gy)
            box = lambda f: (lo[f].min(axis=0), hi[f].max(axis=0))  # noqa: E731
            (lx, hx), (ly, hy) = box(first), box(second)
            if (np.maximum(lx, ly) > np.minimum(hx, hy)).any():
                continue                                              # the two parts' boxes do not meet
            i, j = _candidate_pairs(centre, radius, first, second)
            shared = (faces[i][:, :, None] == faces[j][:, None, :]).any(axis=(1, 2))
            i, j = i[~shared], j[~shared]
            for s in range(0, len(i), chunk):
                seg, hit = triangle_crossings(tri[i[s:s + chunk]], tri[j[s:s + chunk]])
                out.append(seg[hit])
    return np.concatenate(out) if out else np.zeros((0, 2, 3))
