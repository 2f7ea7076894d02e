"""Measurements of an imported tile: broken strokes at cuts and at the wrap, light falloff left over.

Stroke break rate across a boundary (the metric of the scan clean-up's "no broken strokes"):
the ink pixels (intensity < 0.5) on the line just before the boundary and on the line just after it
(``gap`` pixels apart, skipping a cut's cross-fade) are matched; an ink pixel whose line on the other
side has no ink within one pixel along the boundary is a stroke that stops there. The break rate is
the share of ink pixels, on both sides, that stop. A stroke that runs through the boundary does not
stop; one broken by a cut stops on one side. The reference is every interior line pair of the same
tile at the same gap, and a boundary passes when its break rate is no worse than that of the worst
interior line pair (``break_vs_worst_line <= 1``, as ``seam_vs_worst_line`` in :mod:`hatchgen.measure`).

Tile gradient: darkness of the left quarter minus the right quarter, and of the top quarter minus the
bottom quarter.

Tile orientation (:func:`tile_orientation`): the dominant stroke orientation of tileable tiles read from
their power spectrum. A stroke family, drawn or dotted, puts its energy on the spectral line across
it; the line through the spectrum's strongest (smoothed, ``r²``-weighted) direction modulo 90° is found,
and the energy within ±``wedge``° of it is averaged (on the angle). Peak positions do not move under a
pixelwise tone curve (only their weights), and energy far from the dominant axes (the diagonal lattice
of staggered dashes, whose weight every curve changes) is left out: the structure tensor, which
averages all of it, read the shipped comic tiles 0.50° apart before and after one calibration curve,
this estimate 0.02° (README).
"""
from __future__ import annotations

import numpy as np

__all__ = ["tile_gradient", "tile_orientation", "line_break_rates", "path_break_rate", "stroke_continuity"]


def _float(tile) -> np.ndarray:
    t = np.asarray(tile)
    return t.astype(np.float64) / 255.0 if t.dtype == np.uint8 else t.astype(np.float64)


def tile_gradient(tile) -> tuple[float, float]:
    """(left − right, top − bottom) darkness of a tile's outer quarters.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.ones((8, 8)); t[:, :2] = 0.0
    >>> tile_gradient(t)
    (1.0, 0.0)
    """
    f = _float(tile)
    q = max(1, f.shape[0] // 4)
    d = lambda a: 1.0 - float(a.mean())          # noqa: E731
    return round(d(f[:, :q]) - d(f[:, -q:]), 6), round(d(f[:q]) - d(f[-q:]), 6)


def tile_orientation(tiles, *, wedge: float = 10.0, rmin: float = 3.0) -> float:
    """Dominant stroke orientation (degrees counter-clockwise, modulo 90° in [−45, 45)) of tileable tiles.

    The power spectra of the tiles are summed; each frequency ``(kx, ky)`` with ``rmin ≤ r ≤ n/2``
    votes for the stroke orientation across it, weighted by power × r² (gradient energy, as in a
    structure tensor). The strongest direction of the vote histogram (0.25° bins, smoothed by 1°)
    is refined by the weighted mean of the votes within ``wedge``° of it.

    Examples
    --------
    >>> import numpy as np
    >>> y, x = np.mgrid[0:128, 0:128]
    >>> t = 1 - (0.5 + 0.5 * np.cos(2 * np.pi * (y + x / 16) / 8)) ** 2   # strokes rising 8 px over the tile
    >>> round(tile_orientation([t]), 2), round(float(np.degrees(np.arctan(8 / 128))), 2)
    (3.58, 3.58)
    >>> tile_orientation([np.ones((64, 64))])
    0.0
    """
    from scipy.ndimage import gaussian_filter1d

    power = None
    for t in tiles:
        f = _float(t)
        p = np.abs(np.fft.fft2(f - f.mean())) ** 2
        power = p if power is None else power + p
    h, w = power.shape
    ky, kx = np.meshgrid(np.fft.fftfreq(h) * h, np.fft.fftfreq(w) * w, indexing="ij")
    r = np.hypot(kx, ky)
    keep = (r >= rmin) & (r <= min(h, w) / 2)
    # the gradient direction (y grows downwards: -ky); strokes lie across it, the same modulo 90°
    vote = (np.degrees(np.arctan2(-ky[keep], kx[keep])) + 45.0) % 90.0 - 45.0
    weight = power[keep] * r[keep] ** 2
    if weight.sum() <= 0:
        return 0.0
    hist = np.bincount(((vote + 45.0) * 4).astype(np.int64) % 360, weights=weight, minlength=360)
    mode = float(np.argmax(gaussian_filter1d(hist, 4.0, mode="wrap"))) / 4.0 - 45.0
    off = (vote - mode + 45.0) % 90.0 - 45.0
    near = np.abs(off) <= wedge
    angle = mode + float(np.sum(weight[near] * off[near]) / np.sum(weight[near]))
    return round((angle + 45.0) % 90.0 - 45.0, 4)


def _break(left: np.ndarray, right: np.ndarray) -> float:
    total = int(left.sum() + right.sum())
    if total == 0:
        return 0.0
    near_r = right | np.roll(right, 1) | np.roll(right, -1)
    near_l = left | np.roll(left, 1) | np.roll(left, -1)
    return float(((left & ~near_r).sum() + (right & ~near_l).sum()) / total)


def line_break_rates(tile, *, axis: str = "x", gap: int = 1) -> np.ndarray:
    """Break rate across every boundary ``k`` (before column ``k``; ``axis="y"``: before row ``k``), cyclic.

    The lines compared are ``k − 1 − h`` and ``k + h`` with ``gap = 2h + 1``; ``k = 0`` is the wrap.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.ones((8, 8)); t[2, :] = 0.0; t[5, :4] = 0.0       # one stroke through, one stopping at x=4
    >>> line_break_rates(t).round(2).tolist()
    [0.33, 0.0, 0.0, 0.0, 0.33, 0.0, 0.0, 0.0]
    """
    ink = _float(tile) < 0.5
    ink = ink if axis == "x" else ink.T
    h = (gap - 1) // 2
    left, right = np.roll(ink, 1 + h, axis=1), np.roll(ink, -h, axis=1)    # column k-1-h and k+h at k
    near_r = right | np.roll(right, 1, axis=0) | np.roll(right, -1, axis=0)
    near_l = left | np.roll(left, 1, axis=0) | np.roll(left, -1, axis=0)
    total = left.sum(axis=0) + right.sum(axis=0)
    stops = (left & ~near_r).sum(axis=0) + (right & ~near_l).sum(axis=0)
    return np.where(total > 0, stops / np.maximum(total, 1), 0.0)


def path_break_rate(tile, at, *, axis: str = "x", gap: int = 1) -> float:
    """Break rate across a cut: ``at[r]`` is the first column after it in row ``r`` (``"y"``: rows).

    Examples
    --------
    >>> import numpy as np
    >>> t = np.ones((8, 8)); t[2, :] = 0.0; t[5, :4] = 0.0
    >>> path_break_rate(t, np.full(8, 4))
    0.3333333333333333
    """
    ink = _float(tile) < 0.5
    ink = ink if axis == "x" else ink.T
    n, h = ink.shape[1], (gap - 1) // 2
    at = np.asarray(at, dtype=np.int64)
    rows = np.arange(ink.shape[0])
    return _break(ink[rows, (at - 1 - h) % n], ink[rows, (at + h) % n])


def _reference(tile, axis, gap, cuts):
    """Interior line pairs at ``gap`` that cross neither the wrap nor a cut's columns."""
    rates = line_break_rates(tile, axis=axis, gap=gap)
    n, h = rates.size, (gap - 1) // 2
    keep = np.ones(n, bool)
    keep[np.arange(-h - 1, h + 2) % n] = False
    for cut in cuts:
        if cut["axis"] == axis:
            lo, hi = int(np.min(cut["at"])) - 2 * h - 2, int(np.max(cut["at"])) + 2 * h + 2
            keep[np.arange(lo, hi + 1) % n] = False
    return rates[keep] if keep.any() else rates


def stroke_continuity(tile, cuts=()) -> dict:
    """Break rates at the wrap and at every cut against the tile's interior line pairs.

    Returns ``{"boundaries": [...], "worst": ratio}``; each boundary has its ``break`` rate, the worst
    and the median interior rate at its gap, and ``break_vs_worst_line`` (≤ 1: no worse than some
    interior line pair; 0/0 counts as 0).

    Examples
    --------
    >>> import numpy as np
    >>> t = np.ones((16, 16)); t[::4, :] = 0.0                   # horizontal strokes through the wrap
    >>> stroke_continuity(t)["worst"] <= 1.0
    True
    >>> t = np.ones((16, 16))                                    # slanted strokes: they miss at the wrap
    >>> for c in (0, 8):
    ...     t[(c + np.arange(16) // 4) % 16, np.arange(16)] = 0.0
    >>> stroke_continuity(t)["worst"] > 1.0
    True
    """
    tile = _float(tile)
    rows = []
    items = [("wrap", ax, np.zeros(tile.shape[0], np.int64), 1) for ax in ("x", "y")]
    for c in cuts:
        items.append(("cut", c["axis"], c["at"], 2 * int(np.ceil(c.get("feather", 0) / 2)) + 1))
    for kind, ax, at, gap in items:
        value = path_break_rate(tile, at, axis=ax, gap=gap)
        ref = _reference(tile, ax, gap, cuts)
        top, med = float(ref.max()), float(np.median(ref))
        ratio = value / top if top > 0 else (0.0 if value == 0 else float("inf"))
        rows.append({"kind": kind, "axis": ax, "gap": gap, "break": round(value, 4),
                     "interior_worst": round(top, 4), "interior_median": round(med, 4),
                     "break_vs_worst_line": round(ratio, 4)})
    return {"boundaries": rows, "worst": max(r["break_vs_worst_line"] for r in rows)}
