"""Bricks (after Winkenbach & Salesin 1994): outlines first, then hatching and mortar shading.

A running bond of ``ROWS`` × ``PER_ROW`` bricks that tiles the unit square.
Priority: brick outlines (bed lines before joints, each a slightly irregular
hand-drawn line), then hatching inside the bricks (one direction, bricks
starting at different times so their tones vary), then shading of the mortar
gaps, then a second hatching direction together with the rest of the first.
"""
from __future__ import annotations

import numpy as np

from hatchgen.strokes import Strokes, concat
from hatchgen.styles import lattice_rank, line_strokes, schedule

__all__ = ["strokes", "ROWS", "PER_ROW", "MORTAR"]

ROWS, PER_ROW = 8, 4  # brick 0.25 × 0.125 of the tile
MORTAR = 0.006  # half the mortar gap, tile units
OUTLINE_WIDTH = 0.0032
HATCH_WIDTH = 0.0024
HATCH_SPACING = 0.0042
# The wall is shifted so the tile border runs through bricks, not along mortar lines: the
# wrap then looks like any other place (seam statistics equal the interior's).
X_OFF, Y_OFF = 0.25 / PER_ROW, 0.5 / ROWS


def _bricks():
    """(n, 4) inner rectangles x0, y0, x1, y1 of all bricks, and their row index."""
    w, h = 1.0 / PER_ROW, 1.0 / ROWS
    r, c = np.meshgrid(np.arange(ROWS), np.arange(PER_ROW), indexing="ij")
    x0 = c * w + (r % 2) * (w / 2) + X_OFF
    y0 = r * h + Y_OFF
    rect = np.stack([x0 + MORTAR, y0 + MORTAR, x0 + w - MORTAR, y0 + h - MORTAR], axis=-1)
    return rect.reshape(-1, 4), r.ravel()


def _segments(rng, a, b, width, *, wobble=0.15):
    """Hand-drawn lines from points a to b (n, 2): overshoot, angle wobble, bow."""
    n = a.shape[0]
    d = b - a
    length = np.linalg.norm(d, axis=1)
    u = d / np.maximum(length, 1e-12)[:, None]
    start = rng.uniform(-0.3, 0.8, n) * MORTAR
    end = rng.uniform(-0.3, 0.8, n) * MORTAR
    a = a - u * start[:, None]
    b = b + u * end[:, None]
    ang = np.arctan2(u[:, 1], u[:, 0]) + np.deg2rad(rng.normal(0, wobble * 4, n))
    direc = np.stack([np.cos(ang), np.sin(ang)], axis=1)
    length = length + start + end
    return line_strokes(0.5 * (a + b), direc, length, width * rng.uniform(0.85, 1.15, n),
                        bow=length * rng.normal(0, 0.012, n), taper=0.3)


def outlines(rng) -> Strokes:
    """Brick outlines: all bed (horizontal) lines in random order, then the joints."""
    rect, _ = _bricks()
    x0, y0, x1, y1 = rect.T
    top = _segments(rng, np.stack([x0, y0], 1), np.stack([x1, y0], 1), OUTLINE_WIDTH)
    bottom = _segments(rng, np.stack([x1, y1], 1), np.stack([x0, y1], 1), OUTLINE_WIDTH)
    left = _segments(rng, np.stack([x0, y1], 1), np.stack([x0, y0], 1), OUTLINE_WIDTH)
    right = _segments(rng, np.stack([x1, y0], 1), np.stack([x1, y1], 1), OUTLINE_WIDTH)
    beds = concat([top, bottom])
    joints = concat([left, right])
    return concat([beds[rng.permutation(len(beds))], joints[rng.permutation(len(joints))]])


def hatching(rng, angle_deg: float, *, bias) -> Strokes:
    """Hatch lines clipped to each brick (inset), bit-reversal order per brick plus a per-brick delay."""
    rect, _ = _bricks()
    inset = 0.0025
    lo = rect[:, :2] + inset
    hi = rect[:, 2:] - inset
    n_b = rect.shape[0]
    ang = np.deg2rad(angle_deg + rng.normal(0, 5, n_b))
    d = np.stack([np.cos(ang), np.sin(ang)], axis=1)
    nrm = np.stack([-d[:, 1], d[:, 0]], axis=1)
    center = 0.5 * (lo + hi)
    half = 0.5 * (hi - lo)
    extent = np.abs(nrm[:, 0]) * half[:, 0] + np.abs(nrm[:, 1]) * half[:, 1]
    bits = int(np.ceil(np.log2(2 * extent.max() / HATCH_SPACING)))
    j = np.arange(1 << bits)
    u = (j[None, :] + 0.5) * HATCH_SPACING - extent[:, None] + rng.normal(0, 0.12, (n_b, j.size)) * HATCH_SPACING
    base = center[:, None, :] + u[..., None] * nrm[:, None, :]  # (n_b, J, 2)
    dd = d[:, None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = (lo[:, None, :] - base) / dd
        t2 = (hi[:, None, :] - base) / dd
    tmin = np.nanmax(np.where(np.isfinite(t1), np.minimum(t1, t2), -np.inf), axis=2)
    tmax = np.nanmin(np.where(np.isfinite(t1), np.maximum(t1, t2), np.inf), axis=2)
    length = tmax - tmin
    trim0 = rng.uniform(0, 0.12, length.shape) * length
    trim1 = rng.uniform(0, 0.12, length.shape) * length
    tmin, tmax = tmin + trim0, tmax - trim1
    ok = (tmax - tmin) > 0.01
    mid = base + (0.5 * (tmin + tmax))[..., None] * dd
    brick = np.broadcast_to(np.arange(n_b)[:, None], ok.shape)[ok]
    lines = np.broadcast_to(j[None], ok.shape)[ok]
    out = line_strokes(mid[ok], np.broadcast_to(dd, mid.shape)[ok], (tmax - tmin)[ok],
                       HATCH_WIDTH * rng.uniform(0.8, 1.2, ok.sum()), bow=(tmax - tmin)[ok] * rng.normal(0, 0.02, ok.sum()),
                       taper=0.45)
    key = (lattice_rank(lines, bits) + rng.uniform(0, 2, lines.size)) / (1 << bits) + bias[brick]
    return out[np.argsort(key, kind="stable")]


def mortar(rng) -> Strokes:
    """Shading of the mortar gaps: lines along the bed gaps and in the vertical joints."""
    w, h = 1.0 / PER_ROW, 1.0 / ROWS
    offsets = np.array([0.0, -0.55, 0.55]) * MORTAR
    seg = 0.07
    n_seg = int(round(1.0 / seg))
    rows = np.arange(ROWS)
    # Bed gaps: y = row * h, lines along x in segments.
    yy, oo, ss = np.meshgrid(rows * h + Y_OFF, offsets, np.arange(n_seg), indexing="ij")
    x = (ss + rng.uniform(0, 1, ss.shape)) * (1.0 / n_seg)
    y = yy + oo + rng.normal(0, 0.08, yy.shape) * MORTAR
    lens = (1.0 / n_seg) * rng.uniform(0.6, 1.0, ss.shape)
    a = np.stack([x.ravel() - lens.ravel() / 2, y.ravel()], 1)
    b = np.stack([x.ravel() + lens.ravel() / 2, y.ravel()], 1)
    beds = _segments(rng, a, b, HATCH_WIDTH)
    # Joints: x = brick left edge, from row top to row bottom.
    r, c, o = np.meshgrid(rows, np.arange(PER_ROW), offsets, indexing="ij")
    xj = c * w + (r % 2) * (w / 2) + o + X_OFF
    a = np.stack([xj.ravel(), (r * h + MORTAR + Y_OFF).ravel()], 1)
    b = np.stack([xj.ravel(), ((r + 1) * h - MORTAR + Y_OFF).ravel()], 1)
    joints = _segments(rng, a, b, HATCH_WIDTH)
    allm = concat([beds, joints])
    return allm[rng.permutation(len(allm))]


def strokes(rng: np.random.Generator) -> Strokes:
    """All brick strokes in priority order.

    Examples
    --------
    >>> import numpy as np
    >>> s = strokes(np.random.default_rng(0))
    >>> bool(len(s) > 1000)
    True
    """
    n_b = ROWS * PER_ROW
    bias = rng.uniform(0, 0.35, n_b)
    pools = [outlines(rng), hatching(rng, -45.0, bias=bias), mortar(rng), hatching(rng, 45.0, bias=bias)]
    inf = float("inf")
    return schedule(pools, [inf, 0.22, inf, 0.0])
