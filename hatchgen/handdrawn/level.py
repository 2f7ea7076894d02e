"""Levelling: even out a tile's low-frequency darkness so it tiles without bands.

A drawn tone is rarely drawn evenly: one side gets denser strokes than the other, and whatever the
flat-field leaves of a scanner's falloff adds to it. Tiled, such a tile shows a darker band at every
tile edge (the artifact a tone texture exists to avoid). Levelling measures the *local ink coverage*
(the darkness blurred by a periodic Gaussian of ``LEVEL_SIGMA`` × the tile side, so the estimate wraps
like the tile) and moves each pixel's tone curve so the local coverage equals the tile's target
everywhere. The curve is the calibration's own "levels" curve (:func:`.curve.levels_curve`) with
a smoothly varying parameter: strokes get a little thinner where the drawing is dense and a little
thicker where it is sparse; their shapes and their sharpness stay (a gain on darkness was tried and
dropped: it greys solid ink where the drawing is dense and cannot darken solid ink where it is
sparse, measured in the README).

The field is found by a few damped Newton steps on the smoothed coverage, then one global offset
(bisection) puts the mean exactly on the target. Binary or solid ink has no greys for a curve to
move: where the curve alone leaves a quarter gradient above ``LEVEL_GRADIENT``, the calibration blurs
the tile by a fraction of a pixel first, as it does to reach a target (:func:`.calibrate.calibrate_tone`),
if that halves the gradient. With a ``ceiling`` (the lighter, already calibrated
tone) the levelled tile is the composite ``min(curve(tile), ceiling)``, so nesting is kept.
"""
from __future__ import annotations

import numpy as np

from hatchgen.pixels import block_mean

from .curve import levels_curve

__all__ = ["local_darkness", "level_tone", "LEVEL_SIGMA", "LEVEL_GRADIENT"]

LEVEL_SIGMA = 1.0 / 24.0   #: Gaussian sigma of the local coverage, as a share of the tile side (about 11 px at 256²)
LEVEL_GRADIENT = 0.01     #: a levelled tile's quarter gradient above this tries a sub-pixel pre-blur (half 0.02)
_WORK_SIDE = 256          #: the coverage is estimated on a box-reduced copy at most this big


def local_darkness(tile: np.ndarray, *, sigma: float = LEVEL_SIGMA) -> np.ndarray:
    """Local ink coverage: darkness (1 − tile) blurred by a periodic Gaussian of ``sigma`` × side.

    Computed in the Fourier domain (the tile wraps) on a box-reduced copy of at most 256² (exact
    means), then brought back to full size by periodic bilinear interpolation; the field is smooth.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.ones((64, 64)); t[:, :32] = 0.5                # left half 0.5 dark, right half paper
    >>> cov = local_darkness(t)
    >>> round(float(cov.mean()), 4), bool(cov[:, 16].mean() > 0.4 > 0.1 > cov[:, 48].mean())
    (0.25, True)
    """
    small, k = _coverage_reduced(tile, sigma)
    return _upsample(small, k)


def _coverage_reduced(tile: np.ndarray, sigma: float) -> tuple[np.ndarray, int]:
    """(:func:`local_darkness` on the box-reduced copy, the reduction factor ``k``); ``k`` = 1: full size."""
    d = 1.0 - np.asarray(tile, dtype=np.float64)
    h, w = d.shape
    k = max(1, min(h, w) // _WORK_SIDE)
    while h % k or w % k:
        k -= 1
    small = block_mean(d, k) if k > 1 else d
    ky = np.fft.fftfreq(small.shape[0])[:, None]
    kx = np.fft.rfftfreq(small.shape[1])[None, :]
    s = sigma * min(small.shape)
    gauss = np.exp(-2.0 * np.pi ** 2 * s ** 2 * (kx ** 2 + ky ** 2))
    return np.fft.irfft2(np.fft.rfft2(small) * gauss, s=small.shape), k


def _upsample(small: np.ndarray, k: int) -> np.ndarray:
    """Periodic bilinear interpolation of a box-reduced field back to ``k`` × its size (identity at 1)."""
    from scipy.ndimage import zoom

    return small if k == 1 else zoom(small, k, order=1, mode="grid-wrap", grid_mode=True)


def _offset(composite, field: np.ndarray, target: float) -> np.ndarray:
    """``field + c`` with the constant ``c`` (bisection) that puts the mean darkness on ``target``."""
    lo, hi = -2.0, 2.0
    for _ in range(26):                  # 4 / 2**26: far below one code value of darkness
        mid = 0.5 * (lo + hi)
        if 1.0 - composite(field + mid).mean() < target:
            lo = mid
        else:
            hi = mid
    dl = abs(1.0 - composite(field + lo).mean() - target)
    dh = abs(1.0 - composite(field + hi).mean() - target)
    return field + (lo if dl <= dh else hi)


def level_tone(src: np.ndarray, target: float, *, s: float = 0.0, ceiling: np.ndarray | None = None,
               sigma: float = LEVEL_SIGMA, steps: int = 6) -> tuple[np.ndarray, dict]:
    """Calibrate ``src`` onto ``target`` with a smoothly varying curve so its local coverage is even.

    Parameters
    ----------
    src : ndarray
        Float tile in [0, 1] (1 = paper), tileable; what the global curve would be applied to.
    target : float
        Wanted darkness, everywhere on the scale of ``sigma``.
    s : float
        The global curve parameter that already hits ``target`` (the start of the field).
    ceiling : ndarray, optional
        The lighter calibrated tone: the result is ``min(curve(src), ceiling)`` (nesting).
    sigma : float
        Sigma of the local coverage as a share of the side (:func:`local_darkness`).
    steps : int
        Newton steps on the field.

    Returns
    -------
    tile, info
        ``info``: ``{"field": [min, max] of the curve parameter, "gradient_before", "gradient_after",
        "spread_before", "spread_after"}``: gradient = the larger |quarter difference| of
        :func:`.continuity.tile_gradient`, spread = max − min of the local coverage; "before" is the
        one global curve.

    Examples
    --------
    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> x = np.clip(rng.random((64, 64)) + np.linspace(-0.2, 0.2, 64)[None, :], 0, 1)  # denser at left
    >>> out, info = level_tone(x, 0.4)
    >>> round(1 - float(out.mean()), 3), info["spread_after"] < info["spread_before"] / 4
    (0.4, True)
    """
    f = np.asarray(src, dtype=np.float64)

    def composite(field):
        out = levels_curve(f, field)
        return out if ceiling is None else np.minimum(out, ceiling)

    from .continuity import tile_gradient

    field = np.full(f.shape, float(s))
    eps = 0.02
    plain = composite(field)
    # the Newton steps are computed on the box-reduced coverage (smooth) and only they are brought back to
    # full size: one interpolation per step instead of two, none for the reported spreads
    before, k = _coverage_reduced(plain, sigma)
    cover = before
    for _ in range(steps):
        slope = (_coverage_reduced(composite(field + eps), sigma)[0] - cover) / eps
        step = np.clip((target - cover) / np.maximum(slope, 0.05), -0.25, 0.25)
        field = np.clip(field + _upsample(step, k), -0.999, 0.999)
        cover = _coverage_reduced(composite(field), sigma)[0]
    field = _offset(composite, field, target)
    out = composite(field)
    after = _coverage_reduced(out, sigma)[0]
    return out, {"field": [round(float(field.min()), 4), round(float(field.max()), 4)],
                 "gradient_before": round(float(np.abs(tile_gradient(plain)).max()), 4),
                 "gradient_after": round(float(np.abs(tile_gradient(out)).max()), 4),
                 "spread_before": round(float(np.ptp(before)), 4), "spread_after": round(float(np.ptp(after)), 4)}
