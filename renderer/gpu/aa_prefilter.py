"""The edge AA pass's CPU prefilter: which feature-edge rows can be silhouettes this frame.

The geometry stage ``shaders/aa_edge.geom`` takes every mesh edge (GL_LINES_ADJACENCY
rows ``apex1, a, b, apex2``, :func:`renderer.gpu.aa_edge.feature_edges`) and keeps the
static feature edges and the silhouettes: the edges whose two apexes lie on the same side
of the edge on screen. With every vertex in front of the eye, that screen test has the
sign of a test in object space: apex ``o`` lies on the side of the plane through the
eye, ``a`` and ``b`` that the sign of ``((b - a) x (o - a)) . (eye - a)`` says, so the
two apexes are on one side exactly when the two faces' planes face the eye with opposite
signs (:func:`edge_planes` once per mesh, :func:`silhouette_rows` per frame: two dot
products per edge). The prefilter is a conservative superset of what the geometry stage
emits: it also keeps every edge with a face so near grazing that float32 rounding on the
GPU could flip the screen-space sign (apex within ``margin_px`` of the edge line on
screen, by a bound that only overestimates the apex's screen distance), so the geometry
stage still decides and the images are the same bit for bit as drawing every edge.

Examples
--------
>>> import numpy as np
>>> p = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0.5]])
>>> rows = np.array([[2, 0, 1, 3]], np.uint32)                   # faces 0-1-2 and 0-1-3 fold along edge 0-1
>>> planes = edge_planes(p, rows)
>>> silhouette_rows(planes, np.array([0.5, 0.0, 5.0]), pixels_per_unit=500.0).tolist()   # both faces seen
[False]
>>> silhouette_rows(planes, np.array([0.5, 5.0, -1.0]), pixels_per_unit=500.0).tolist()   # one front, one back
[True]
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["edge_planes", "silhouette_rows"]


def edge_planes(positions, index) -> dict:
    """Per row of ``index`` (``(E, 4)`` ``apex1, a, b, apex2``): the two apex planes of the facing test.

    Positions are taken as the GPU sees them (rounded to float32). For apex ``k`` of a row,
    ``normal[k]`` (``(3, E)``, one row per axis) is ``(b - a) x (apex - a) / |b - a|`` (the
    unit normal of the triangle ``a, b, apex`` times the apex's distance from the line ``a b``)
    and ``offset[k]`` (``E``) its dot with ``a``, so ``normal[k] . eye - offset[k]`` is that
    height times the eye's signed distance from the triangle's plane. Rows the geometry stage
    always keeps (both apexes at one position: the static features) get zeros, which the
    per-frame test keeps as grazing. ``radius``: the largest distance of a vertex from the origin.

    Examples
    --------
    >>> p = np.array([[0.0, 0, 0], [2, 0, 0], [0, 3, 0], [0, -1, 1]])
    >>> planes = edge_planes(p, np.array([[2, 0, 1, 3], [2, 0, 1, 2]]))
    >>> planes["normal"][:, :, 0].tolist(), planes["offset"][:, 0].tolist()   # heights 3 and sqrt(2)
    ([[0.0, 0.0, 3.0], [0.0, -1.0, -1.0]], [0.0, 0.0])
    >>> planes["normal"][:, :, 1].tolist()                                         # a static row
    [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
    """
    p = np.asarray(positions, np.float32).astype(np.float64)
    rows = np.asarray(index, np.int64).reshape(-1, 4)
    a, b = p[rows[:, 1]], p[rows[:, 2]]
    apex = p[rows[:, [0, 3]]].transpose(1, 0, 2)                         # (2, E, 3)
    ab = b - a
    length = np.linalg.norm(ab, axis=-1)
    normal = np.cross(ab[None], apex - a[None])                          # (2, E, 3), |.| = |ab| x height
    normal = np.divide(normal, length[None, :, None], out=np.zeros_like(normal), where=length[None, :, None] > 0)
    marked = (rows[:, 0] == rows[:, 3]) | (apex[0] == apex[1]).all(axis=-1)
    normal[:, marked] = 0.0
    offset = np.einsum("kei,ei->ke", normal, a)
    return {"normal": np.ascontiguousarray(normal.transpose(0, 2, 1)), "offset": np.ascontiguousarray(offset),
            "radius": float(np.linalg.norm(p, axis=-1).max()) if len(p) else 0.0}


def silhouette_rows(planes: dict, eye, *, pixels_per_unit: float, margin_px: float = 0.05) -> np.ndarray:
    """``(E,)`` bool: the rows the geometry stage may keep for a camera at ``eye`` (a superset).

    Parameters
    ----------
    planes : dict
        :func:`edge_planes` of the rows.
    eye : (3,) array
        The eye in the positions' space.
    pixels_per_unit : float
        The projection's scale: pixels per unit of length at unit distance along the view axis
        (``projection[1, 1] * height / 2``).
    margin_px : float
        Also keep an edge whose apex may lie within this many pixels of the edge line on screen
        (where the GPU's float32 sign may differ from the exact one).

    Returns
    -------
    (E,) bool array: static features, edges whose faces face the eye with opposite signs, and
    edges with a face near grazing.

    Examples
    --------
    >>> p = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0]])   # a flat pair: grazing only edge-on
    >>> planes = edge_planes(p, np.array([[2, 0, 1, 3]]))
    >>> [silhouette_rows(planes, np.array(e), pixels_per_unit=500.0).item() for e in ([0, 0, 5.0], [0, 5.0, 0])]
    [False, True]
    """
    ex, ey, ez = np.asarray(eye, np.float64).reshape(3)
    n, c = planes["normal"], planes["offset"]
    side = n[:, 0] * ex                                                  # (2, E): height x signed eye distance
    side += n[:, 1] * ey
    side += n[:, 2] * ez
    side -= c
    # an apex's distance from the edge line on screen is at least pixels_per_unit x |side| / distance^2
    # (every vertex in front of the eye), with the distance from the eye to a vertex at most |eye| + radius
    far = math.sqrt(ex * ex + ey * ey + ez * ez) + planes["radius"]
    limit = margin_px * far * far / max(float(pixels_per_unit), 1e-300)
    lo, hi = np.minimum(side[0], side[1]), np.maximum(side[0], side[1])
    # dropped: the apexes strictly on both sides of the eye-edge plane, each beyond the limit
    return (lo >= -limit) | (hi <= limit)
