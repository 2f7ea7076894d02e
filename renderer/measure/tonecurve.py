"""Rendered tone curves: how the brightness of a frame follows the lighting that drove it.

Pure numpy (plus :func:`scipy.stats.spearmanr`); no GL. Inputs are a G-buffer's
``lighting`` (H, W) in [0, 1], the object ``mask`` (H, W) bool and the rendered
``brightness`` (H, W) in [0, 1] (:func:`hatchgen.pixels.brightness` of an RGB frame: Rec. 601 luma).

Definitions
-----------
window average
    Hatching is a pattern, not a gray: one pixel is ink or paper. The
    brightness is averaged over a ``window`` × ``window`` box (about one stroke
    period, see :func:`stroke_window`) counting object pixels only; a pixel
    is used only when its whole window lies on the object (``min_coverage``
    = 1), so the background never leaks into the curve. The lighting of a
    pixel is its own G-buffer value (it varies smoothly at this scale).
curve
    ``bins`` equal-width lighting bins over [0, 1] (lighting 1 falls in the
    last); a bin's value is the mean window-averaged brightness of its pixels;
    bins with fewer than ``min_count`` pixels are left out (``None`` in JSON).
spearman
    Spearman rank correlation between the kept bins' centres and values
    (``nan`` when fewer than 3 bins are kept or the curve is flat).
reversal
    The largest drop of the curve as lighting increases: ``max over i < j of
    curve[i] - curve[j]`` (0 for a non-decreasing curve), in brightness units
    0..1, with the lighting of both ends.
tonal_range
    ``max(curve) - min(curve)``.
monotone
    ``spearman >= 0.95`` and ``reversal <= 0.03`` (:data:`MIN_SPEARMAN`,
    :data:`MAX_REVERSAL`); ``hatchrender tone-curve`` exits 3 otherwise.

Examples
--------
>>> lighting = np.tile(np.linspace(0, 1, 64), (64, 1))
>>> stats = tone_curve(lighting, 0.2 + 0.7 * lighting, np.ones((64, 64), bool), window=5, bins=16)
>>> round(stats["spearman"], 6), round(stats["reversal"], 6), round(stats["tonal_range"], 2), stats["monotone"]
(1.0, 0.0, 0.64, True)
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["MIN_SPEARMAN", "MAX_REVERSAL", "box_average", "largest_reversal", "tone_curve",
           "stroke_period", "texels_per_pixel", "stroke_window", "is_monotone", "curve_json"]

MIN_SPEARMAN = 0.95
MAX_REVERSAL = 0.03


def _box_sum(values: np.ndarray, window: int) -> np.ndarray:
    """Sum over the window × window box centred on each pixel (zero outside), by an integral image."""
    h, w = values.shape
    r = window // 2
    padded = np.zeros((h + window, w + window), np.float64)
    padded[r + 1:r + 1 + h, r + 1:r + 1 + w] = values
    c = padded.cumsum(0).cumsum(1)
    return c[window:window + h, window:window + w] - c[:h, window:window + w] - c[window:window + h, :w] + c[:h, :w]


def box_average(values: np.ndarray, mask: np.ndarray, *, window: int) -> tuple:
    """Mean of ``values`` over the masked pixels of a window × window box, and the box's mask coverage.

    Parameters
    ----------
    values : (H, W) array
    mask : (H, W) bool
        Pixels that count (the object).
    window : int
        Odd box side in pixels (1 = no averaging).

    Returns
    -------
    average, coverage : (H, W) float64
        ``average`` is 0 where the box holds no masked pixel; ``coverage`` is the
        masked share of the box (1 = the whole box on the object).

    Examples
    --------
    >>> v = np.array([[0.0, 1.0, 0.0, 1.0]]); m = np.array([[True, True, True, False]])
    >>> avg, cov = box_average(v, m, window=3)
    >>> avg.round(3).tolist(), cov.round(3).tolist()
    ([[0.5, 0.333, 0.5, 0.0]], [[0.222, 0.333, 0.222, 0.111]])
    """
    window = int(window)
    if window < 1 or window % 2 == 0:
        raise ValueError(f"window must be a positive odd number of pixels, got {window}")
    m = np.asarray(mask, bool).astype(np.float64)
    total = _box_sum(np.asarray(values, np.float64) * m, window)
    count = _box_sum(m, window)
    count = np.rint(count * 1e9) / 1e9  # integral-image round-off: counts are integers
    average = np.divide(total, count, out=np.zeros_like(total), where=count > 0)
    return average, count / float(window * window)


def largest_reversal(curve) -> tuple:
    """The largest drop ``curve[i] - curve[j]`` over ``i < j`` and its ends ``(drop, i, j)``.

    NaN entries (empty bins) are skipped; a non-decreasing curve gives ``(0.0, None, None)``.

    Examples
    --------
    >>> largest_reversal([0.1, 0.5, 0.4, 0.45, 0.3, 0.9])
    (0.2, 1, 4)
    >>> largest_reversal([0.1, 0.2, float("nan"), 0.3])
    (0.0, None, None)
    """
    best, ends = 0.0, (None, None)
    peak, peak_at = -math.inf, None
    for j, value in enumerate(np.asarray(curve, np.float64).tolist()):
        if math.isnan(value):
            continue
        if value > peak:
            peak, peak_at = value, j
        elif peak - value > best:
            best, ends = peak - value, (peak_at, j)
    return round(best, 12), ends[0], ends[1]


def is_monotone(stats: dict, *, min_spearman: float = MIN_SPEARMAN, max_reversal: float = MAX_REVERSAL) -> bool:
    """``spearman >= min_spearman`` and ``reversal <= max_reversal`` (NaN Spearman is not monotone)."""
    rho = stats["spearman"]
    return bool(rho is not None and not math.isnan(rho) and rho >= min_spearman and stats["reversal"] <= max_reversal)


def tone_curve(lighting: np.ndarray, brightness: np.ndarray, mask: np.ndarray, *, window: int = 15,
               bins: int = 32, min_count: int = 20, min_coverage: float = 1.0) -> dict:
    """Bin the window-averaged brightness by lighting (definitions in the module docstring).

    Parameters
    ----------
    lighting, brightness : (H, W) arrays in [0, 1]
    mask : (H, W) bool, object pixels
    window : int
        Odd box side in pixels for the brightness average.
    bins : int
        Equal-width lighting bins over [0, 1].
    min_count : int
        Bins with fewer pixels are left out of the curve.
    min_coverage : float
        Share of a pixel's window that must lie on the object for the pixel to count.

    Returns
    -------
    dict
        ``centers``, ``curve`` (NaN for left-out bins), ``counts`` (lists of length ``bins``),
        ``spearman``, ``reversal``, ``reversal_from`` / ``reversal_to`` (lighting at the ends, or None),
        ``tonal_range``, ``monotone``, ``window``, ``bins``, ``min_count``, ``pixels``.

    Examples
    --------
    A staircase 0, 0.1, ..., 0.9 over ten bins with step 6 lowered to 0.45 (a reversal of 0.05):

    >>> x = np.tile(np.linspace(0, 0.999, 40), (8, 1)); step = np.floor(x * 10)
    >>> b = np.where(step == 6, 0.45, 0.1 * step)
    >>> s = tone_curve(x, b, np.ones_like(x, bool), window=1, bins=10, min_count=1)
    >>> round(s["reversal"], 3), s["reversal_from"], s["reversal_to"], s["monotone"]
    (0.05, 0.55, 0.65, False)
    """
    lighting = np.asarray(lighting, np.float64)
    mask = np.asarray(mask, bool)
    if lighting.shape != mask.shape or np.shape(brightness) != mask.shape:
        raise ValueError(f"lighting {lighting.shape}, brightness {np.shape(brightness)} and mask {mask.shape} differ")
    average, coverage = box_average(brightness, mask, window=window)
    used = mask & (coverage >= min_coverage - 1e-9) & np.isfinite(lighting)
    index = np.clip((lighting[used] * bins).astype(np.int64), 0, bins - 1)
    counts = np.bincount(index, minlength=bins)
    sums = np.bincount(index, weights=average[used], minlength=bins)
    curve = np.full(bins, np.nan)
    kept = counts >= max(int(min_count), 1)
    curve[kept] = sums[kept] / counts[kept]
    centers = (np.arange(bins) + 0.5) / bins
    values = curve[kept]
    if values.size >= 3 and np.ptp(values) > 0:
        from scipy.stats import spearmanr

        rho = float(spearmanr(centers[kept], values).statistic)
    else:
        rho = float("nan")
    drop, i, j = largest_reversal(curve)
    stats = {
        "centers": centers.tolist(), "curve": curve.tolist(), "counts": counts.astype(int).tolist(),
        "spearman": rho, "reversal": float(drop),
        "reversal_from": None if i is None else float(centers[i]),
        "reversal_to": None if j is None else float(centers[j]),
        "tonal_range": float(np.ptp(values)) if values.size else 0.0,
        "window": int(window), "bins": int(bins), "min_count": int(min_count), "pixels": int(used.sum()),
    }
    stats["monotone"] = is_monotone(stats)
    return stats


def stroke_period(tile: np.ndarray) -> float:
    """Dominant wavelength of a tile's pattern in texels: the peak of its radially binned power spectrum.

    A flat tile (no pattern) gives ``nan``.

    Examples
    --------
    >>> tile = np.full((32, 32), 255, np.uint8); tile[:, ::8] = 0
    >>> stroke_period(tile)
    8.0
    """
    x = np.asarray(tile, np.float64)
    x = x - x.mean()
    n = min(x.shape)
    power = np.abs(np.fft.fft2(x)) ** 2
    fy = np.fft.fftfreq(x.shape[0]) * n
    fx = np.fft.fftfreq(x.shape[1]) * n
    radius = np.rint(np.hypot(*np.meshgrid(fy, fx, indexing="ij"))).astype(np.int64)
    profile = np.bincount(radius.ravel(), power.ravel())[1:n // 2 + 1]
    if profile.size == 0 or profile.max() <= 1e-12 * max(power.sum(), 1e-300):
        return float("nan")
    return float(n / (int(np.argmax(profile)) + 1))


def texels_per_pixel(uv: np.ndarray, mask: np.ndarray, *, size: int) -> float:
    """Median level-0 texels per screen pixel: ``size · sqrt(|det d(uv)/d(x, y)|)`` over the object.

    ``uv`` is the G-buffer's (already multiplied by ``[style].uv_scale``); pixels whose
    2×2 neighbourhood leaves the object, or straddles a uv seam (a jump > 0.25), are skipped.

    Examples
    --------
    >>> v, u = np.mgrid[0:16, 0:16] / 64.0
    >>> texels_per_pixel(np.dstack([u, v]), np.ones((16, 16), bool), size=128)
    2.0
    """
    uv = np.asarray(uv, np.float64)
    m = np.asarray(mask, bool)
    dx = uv[:-1, 1:] - uv[:-1, :-1]
    dy = uv[1:, :-1] - uv[:-1, :-1]
    ok = m[:-1, :-1] & m[:-1, 1:] & m[1:, :-1]
    ok &= (np.abs(dx).max(axis=-1) < 0.25) & (np.abs(dy).max(axis=-1) < 0.25)
    if not ok.any():
        return float("nan")
    det = np.abs(dx[..., 0] * dy[..., 1] - dx[..., 1] * dy[..., 0])[ok]
    return float(size * np.median(np.sqrt(det)))


def stroke_window(tiles: np.ndarray, darkness, uv: np.ndarray, mask: np.ndarray, *, lo: int = 9,
                  hi: int | None = None) -> int:
    """About one stroke period in screen pixels, as an odd window side.

    The period is the median :func:`stroke_period` (texels) of the level-0 tiles whose darkness
    lies in [0.1, 0.9] (the hatched tones; all tiles when none does), divided by
    :func:`texels_per_pixel`, rounded to odd and clamped to ``[lo, hi]``
    (``hi`` default: a sixteenth of the shorter image side, at least ``lo``).

    Examples
    --------
    >>> tiles = np.full((2, 32, 32), 255, np.uint8); tiles[:, :, ::16] = 0
    >>> v, u = np.mgrid[0:128, 0:128] / 64.0
    >>> stroke_window(tiles, [0.2, 0.5], np.dstack([u, v]), np.ones((128, 128), bool), lo=3)
    7
    """
    tiles = np.asarray(tiles)
    darkness = np.asarray(darkness, np.float64)
    pick = [t for t in range(tiles.shape[0]) if 0.1 <= darkness[t] <= 0.9] or list(range(tiles.shape[0]))
    periods = [p for p in (stroke_period(tiles[t]) for t in pick) if math.isfinite(p)]
    tpp = texels_per_pixel(uv, mask, size=tiles.shape[-1])
    hi = max(lo, min(mask.shape) // 16) if hi is None else max(lo, hi)
    if not periods or not math.isfinite(tpp) or tpp <= 0:
        return lo | 1
    pixels = float(np.median(periods)) / tpp
    side = int(np.clip(round(pixels), lo, hi))
    return side if side % 2 else (side + 1 if side + 1 <= hi else side - 1)


def curve_json(stats: dict, *, digits: int = 6) -> dict:
    """``stats`` with floats rounded to ``digits`` and NaN as ``None`` (JSON-safe, deterministic).

    Examples
    --------
    >>> curve_json({"curve": [0.1234567, float("nan")], "spearman": 1.0})
    {'curve': [0.123457, None], 'spearman': 1.0}
    """
    def clean(value):
        if isinstance(value, dict):
            return {k: clean(v) for k, v in value.items()}
        if isinstance(value, (list, tuple)):
            return [clean(v) for v in value]
        if isinstance(value, (float, np.floating)):
            value = float(value)
            return None if not math.isfinite(value) else round(value, digits)
        if isinstance(value, np.integer):
            return int(value)
        if isinstance(value, np.bool_):
            return bool(value)
        return value

    return clean(stats)
