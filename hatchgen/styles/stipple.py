"""Stippling: dots placed by progressive Poisson-disk dart throwing, darker tones add dots.

Dots are thrown in stages of decreasing minimum distance ``r0, r0/√2, …``;
every stage keeps the dots of the earlier ones and adds darts that keep at
least the stage's distance to all dots (toroidal distance, so the tile wraps).
Each prefix of the list is therefore a blue-noise set whose spacing shrinks as
tone darkens. Dart throwing is vectorized: each round throws a batch of
candidates, rejects those too close to accepted dots (grid lookup) and keeps,
of the rest, those with no closer earlier candidate of the same batch.
Dot diameters vary by ±30 %.
"""
from __future__ import annotations

import numpy as np

from hatchgen.strokes import DOT, Strokes
from hatchgen.styles import POINTS_PER_STROKE

__all__ = ["strokes", "poisson_progressive", "DIAMETER"]

DIAMETER = 0.0095  # mean dot diameter, tile units: ~4.9 px at 512
R_FIRST = 0.08
R_LAST = 0.0072
ROUNDS = 6


def _close_to(cand, cell, grid, pts, r, mask=None):
    """Boolean (n,): candidate within ``r`` of a point referenced by its 5×5 grid neighbourhood.

    ``mask(idx, rows)`` (optional) filters which neighbours count.
    """
    g = grid.shape[0]
    close = np.zeros(cand.shape[0], bool)
    if cand.shape[0] == 0 or pts.shape[0] == 0:
        return close
    r2 = r * r
    for oy in range(-2, 3):
        for ox in range(-2, 3):
            idx = grid[(cell[:, 1] + oy) % g, (cell[:, 0] + ox) % g]
            rows = np.flatnonzero((idx >= 0) & ~close)
            if mask is not None:
                rows = rows[mask(idx[rows], rows)]
            if rows.size == 0:
                continue
            d = np.abs(pts[idx[rows]] - cand[rows])
            d = np.minimum(d, 1.0 - d)
            close[rows[(d * d).sum(axis=1) < r2]] = True
    return close


def poisson_progressive(rng: np.random.Generator, radii, *, rounds: int = ROUNDS) -> np.ndarray:
    """Points on the unit torus, in order, each stage a Poisson-disk set of its radius.

    Examples
    --------
    >>> import numpy as np
    >>> p = poisson_progressive(np.random.default_rng(0), [0.2, 0.1])
    >>> d = np.abs(p[:, None] - p[None]); d = np.minimum(d, 1 - d); d = np.sqrt((d ** 2).sum(-1))
    >>> bool(d[np.triu_indices(len(p), 1)].min() >= 0.1), len(p) > 20
    (True, True)
    """
    pts = np.zeros((0, 2))
    for r in radii:
        # Cell side <= r/√2: a cell holds one point at most, and r spans <= 2 cells.
        g = max(1, int(np.ceil(np.sqrt(2.0) / r)))
        grid = np.full((g, g), -1, np.int64)
        cells = np.floor(pts * g).astype(np.int64) % g
        grid[cells[:, 1], cells[:, 0]] = np.arange(pts.shape[0])
        for _ in range(rounds):
            # One dart in every empty cell.
            empty = np.flatnonzero(grid.ravel() < 0)
            if empty.size == 0:
                break
            cell = np.stack([empty % g, empty // g], axis=1)
            cand = (cell + rng.random(cell.shape)) / g
            keep = ~_close_to(cand, cell, grid, pts, r)
            cand, cell = cand[keep], cell[keep]
            # Conflicts inside the batch: a dart survives if no dart of higher priority is within r.
            prio = rng.permutation(cand.shape[0])
            tmp = np.full((g, g), -1, np.int64)
            tmp[cell[:, 1], cell[:, 0]] = np.arange(cand.shape[0])
            own = prio.copy()
            conflict = _close_to(cand, cell, tmp, cand, r, mask=lambda idx, rows: prio[idx] < own[rows])
            new = cand[~conflict][np.argsort(prio[~conflict], kind="stable")]
            if new.shape[0] == 0:
                break
            cells = np.floor(new * g).astype(np.int64) % g
            grid[cells[:, 1], cells[:, 0]] = np.arange(pts.shape[0], pts.shape[0] + new.shape[0])
            pts = np.concatenate([pts, new])
            if new.shape[0] < 0.005 * g * g:
                break
    return pts


def strokes(rng: np.random.Generator) -> Strokes:
    """All stipple dots in priority order.

    Examples
    --------
    >>> import numpy as np
    >>> s = strokes(np.random.default_rng(0))
    >>> bool(len(s) > 10000), bool((s.kind == 1).all())
    (True, True)
    """
    n_stages = int(np.ceil(2 * np.log2(R_FIRST / R_LAST))) + 1
    radii = R_FIRST * 2.0 ** (-0.5 * np.arange(n_stages))
    radii = np.maximum(radii, R_LAST)
    centers = poisson_progressive(rng, radii)
    n = centers.shape[0]
    diam = DIAMETER * rng.uniform(0.7, 1.3, n)
    points = np.repeat(centers[:, None, :], POINTS_PER_STROKE, axis=1)
    return Strokes(points=points, widths=np.repeat(diam[:, None], POINTS_PER_STROKE, axis=1),
                   kind=np.full(n, DOT, np.int8))
