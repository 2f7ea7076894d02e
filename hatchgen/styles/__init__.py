"""Stroke styles: each yields one *prioritized* stroke list (Winkenbach & Salesin 1994).

A style is a function ``strokes(rng) -> Strokes`` that returns every stroke it
may ever need, in the order they are to be added: the tone atlas takes a prefix
of that list for each tone (Praun et al. 2001), so the order *is* the style's
tone progression (sparse single hatching first, further directions later, …).
Geometry is in tile units, independent of the atlas size.

This module holds the registry and the helpers the styles share.
"""
from __future__ import annotations

import importlib

import numpy as np

from hatchgen.names import STYLES
from hatchgen.strokes import LINE, Strokes

__all__ = ["STYLE_NAMES", "make_strokes", "line_strokes", "lattice_rank", "schedule", "POINTS_PER_STROKE"]

STYLE_NAMES = STYLES  # declared in hatchgen.names
POINTS_PER_STROKE = 7


def make_strokes(style: str, *, seed: int = 0) -> Strokes:
    """The ordered stroke list of a style, deterministic in ``seed``.

    Examples
    --------
    >>> s = make_strokes("bricks", seed=1)
    >>> len(s) > 1000, bool((s.nominal_area() > 0).all())
    (True, True)
    """
    if style not in STYLE_NAMES:
        raise ValueError(f"unknown style {style!r}")
    module = importlib.import_module(f"hatchgen.styles.{style}")
    return module.strokes(np.random.default_rng(seed))


def lattice_rank(index: np.ndarray, bits: int) -> np.ndarray:
    """Drawing order of lattice line ``index`` among ``2**bits`` evenly spaced lines.

    Lines drawn by increasing rank (bit-reversal order: line 0, the line half
    way, the quarter lines, …) keep every prefix evenly spaced: each new line
    goes into one of the largest gaps.

    Examples
    --------
    >>> import numpy as np
    >>> lattice_rank(np.arange(8), 3).tolist()
    [0, 4, 2, 6, 1, 5, 3, 7]
    """
    index = np.asarray(index, dtype=np.int64)
    rev = np.zeros_like(index)
    for b in range(bits):
        rev |= ((index >> b) & 1) << (bits - 1 - b)
    return rev


def line_strokes(centers, directions, lengths, widths, *, bow=None, taper=0.6, rng=None) -> Strokes:
    """Slightly curved, tapered pen lines.

    Parameters
    ----------
    centers : (n, 2) stroke midpoints; directions : (n, 2) unit vectors;
    lengths, widths : (n,) in tile units; bow : (n,) sideways bulge at the middle
    (tile units); taper : 0 = constant width, 1 = pointed ends.

    Examples
    --------
    >>> import numpy as np
    >>> s = line_strokes([[0.5, 0.5]], [[1.0, 0.0]], [0.2], [0.01])
    >>> s.points.shape, round(float(s.points[0, -1, 0] - s.points[0, 0, 0]), 3)
    ((1, 7, 2), 0.2)
    """
    centers = np.asarray(centers, dtype=np.float64)
    directions = np.asarray(directions, dtype=np.float64)
    lengths = np.asarray(lengths, dtype=np.float64)
    widths = np.asarray(widths, dtype=np.float64)
    n = centers.shape[0]
    bow = np.zeros(n) if bow is None else np.asarray(bow, dtype=np.float64)
    t = np.linspace(0.0, 1.0, POINTS_PER_STROKE)
    normal = np.stack([-directions[:, 1], directions[:, 0]], axis=1)
    along = (t - 0.5)[None, :, None] * lengths[:, None, None] * directions[:, None, :]
    side = (4 * t * (1 - t))[None, :, None] * bow[:, None, None] * normal[:, None, :]
    points = centers[:, None, :] + along + side
    # Pen pressure: a firm start, a thinner lifted end.
    profile = (1 - taper) + taper * np.sin(np.pi * np.clip(t, 0.04, 0.96)) ** 0.5
    profile = profile * (1.08 - 0.16 * t)
    return Strokes(points=points, widths=widths[:, None] * profile[None, :], kind=np.full(n, LINE, np.int8))


def schedule(pools, thresholds) -> Strokes:
    """Merge per-direction pools into one priority list.

    Pool ``i`` alone is drawn until its nominal coverage reaches
    ``thresholds[i]`` (one after the other), then the rest of all pools is
    interleaved so that their added coverage grows evenly.

    Examples
    --------
    >>> import numpy as np
    >>> a = line_strokes(np.zeros((10, 2)), np.tile([1.0, 0], (10, 1)), np.full(10, .1), np.full(10, .1))
    >>> b = line_strokes(np.zeros((10, 2)), np.tile([0, 1.0], (10, 1)), np.full(10, .1), np.full(10, .1))
    >>> s = schedule([a, b], [0.05, 0.05])
    >>> [round(float(x), 1) for x in s.points[:7, -1, 1]]
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.1, 0.1]
    """
    from hatchgen.strokes import concat

    head, rest, keys = [], [], []
    for pool, th in zip(pools, thresholds):
        cum = np.cumsum(pool.nominal_area())
        n = int(np.searchsorted(cum, th, side="right"))
        head.append(pool[:n])
        tail = pool[n:]
        rest.append(tail)
        keys.append(np.cumsum(tail.nominal_area()))
    tail = concat(rest)
    order = np.argsort(np.concatenate(keys), kind="stable") if len(tail) else np.zeros(0, np.int64)
    return concat(head + [tail[order]])
