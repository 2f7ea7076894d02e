"""Tone calibration of hand-drawn tiles: choose sources, move darkness onto targets, keep order.

The tone curve is the piecewise-linear "levels" curve with one parameter
``s`` in [-1, 1]: for ``s < 0`` the white point moves down to ``1 + s``
(light greys become paper, stroke cores stay ink: strokes thin), for ``s > 0``
the black point moves up to ``s`` (greys become ink: strokes thicken).
Darkness is monotone in ``s``, so bisection finds the curve that puts the mean
darkness on the target. A binary drawing (only 0 and 1) has no greys to move;
it is first blurred by a fraction of a pixel (wrap-around), which turns the
curve into a sub-pixel thinning or thickening of the strokes.
"""
from __future__ import annotations

import numpy as np

from .curve import levels_curve

__all__ = ["darkness", "levels_curve", "calibrate_tone", "choose_sources", "nesting_loss",
           "enforce_level_order", "contrast_levels", "BLURS", "TOLERANCE"]

BLURS = (0.0, 0.6, 1.0, 1.5)   #: pre-blur sigmas tried, in order, when the curve alone cannot reach a target
TOLERANCE = 0.002              #: darkness error accepted by the calibration


def darkness(tile: np.ndarray) -> float:
    """1 − mean intensity of a float tile (1 = paper).

    Examples
    --------
    >>> import numpy as np
    >>> darkness(np.array([[0.0, 1.0]]))
    0.5
    """
    return 1.0 - float(np.mean(tile, dtype=np.float64))


def _blur(tile: np.ndarray, sigma: float) -> np.ndarray:
    if sigma <= 0:
        return np.asarray(tile, dtype=np.float64)
    from scipy.ndimage import gaussian_filter

    return gaussian_filter(np.asarray(tile, dtype=np.float64), sigma, mode="wrap")


def _bisect(fn, target: float, *, iters: int = 40) -> float:
    """Parameter in [-1, 1] where the increasing function ``fn`` is closest to ``target``."""
    lo, hi = -0.999, 0.999
    if fn(lo) >= target:
        return lo
    if fn(hi) <= target:
        return hi
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        if fn(mid) < target:
            lo = mid
        else:
            hi = mid
    return lo if abs(fn(lo) - target) <= abs(fn(hi) - target) else hi


def calibrate_tone(tile: np.ndarray, target: float, *, ceiling: np.ndarray | None = None,
                   tolerance: float = TOLERANCE, level: bool = False) -> tuple[np.ndarray, dict]:
    """Move the darkness of a float tile onto ``target`` with a monotone tone curve.

    Parameters
    ----------
    tile : ndarray
        Float64 tile in [0, 1], 1 = paper.
    target : float
        Wanted darkness.
    ceiling : ndarray, optional
        When given (the calibrated lighter tone), the result is
        ``min(curve(tile), ceiling)``: every stroke of the lighter tone stays
        (nesting) and the curve is found for the composite.
    tolerance : float
        Darkness error at which a pre-blur is not needed.
    level : bool
        Also even out the tile's low-frequency darkness (:func:`.level.level_tone`): the curve
        parameter then varies smoothly over the tile, ``s`` is its start.

    Returns
    -------
    tile, info
        The calibrated tile and ``{"curve": s, "blur": sigma, "darkness_before", "darkness_after"}``
        (with ``level``, also ``"level"``: the info of :func:`.level.level_tone`).

    Examples
    --------
    >>> import numpy as np
    >>> x = np.random.default_rng(1).random((16, 16))
    >>> y, info = calibrate_tone(x, 0.3)
    >>> round(darkness(y), 3), info["blur"]
    (0.3, 0.0)
    """
    best = None
    for sigma in BLURS:
        src = _blur(tile, sigma)

        def composite(s, src=src):
            out = levels_curve(src, s)
            return out if ceiling is None else np.minimum(out, ceiling)

        s = _bisect(lambda p: darkness(composite(p)), target)
        out = composite(s)
        err = abs(darkness(out) - target)
        if best is None or err < best[0] - 1e-9:
            best = (err, out, s, sigma)
        if err <= tolerance:
            break
    err, out, s, sigma = best
    info = {"curve": round(float(s), 4), "blur": float(sigma)}
    if level:
        out, info["level"], info["blur"] = _levelled(tile, target, sigma, s, ceiling)
    info.update(darkness_before=round(darkness(tile), 4), darkness_after=round(darkness(out), 4))
    return out, info


def _levelled(tile, target, sigma, s, ceiling):
    """:func:`.level.level_tone` from the calibration's blur up: where the curve leaves a gradient across
    the tile above ``LEVEL_GRADIENT`` (binary or solid ink has no greys to move) the next pre-blur of
    ``BLURS`` is tried, and taken only where it halves that gradient (strokes stay sharp where a blur
    would not help; the first that does not ends the search). Returns (tile, info, blur)."""
    from .level import LEVEL_GRADIENT, level_tone

    best = None
    for blur in [b for b in BLURS if b >= sigma]:
        src = _blur(tile, blur)
        if blur != sigma:
            s = _bisect(lambda p, src=src: darkness(levels_curve(src, p) if ceiling is None
                                                    else np.minimum(levels_curve(src, p), ceiling)), target)
        out, info = level_tone(src, target, s=s, ceiling=ceiling)
        if best is not None and info["gradient_after"] >= best[1]["gradient_after"] / 2:
            break                                # a blur that does not unlock the curve: none will
        best = (out, info, float(blur))
        if info["gradient_after"] <= LEVEL_GRADIENT:
            break
    return best


def choose_sources(source_darkness, targets) -> list[int]:
    """Indices (into darkness-sorted sources) to use for each target, in order.

    With at least as many sources as targets this is the increasing subset
    closest to the targets (least squares, dynamic programming); with fewer,
    each target takes the nearest source (a source may serve two tones, its
    curves then differ).

    Examples
    --------
    >>> choose_sources([0.12, 0.27, 0.41, 0.56, 0.72, 0.87], [0.04, 0.23, 0.41, 0.6, 0.78])
    [0, 1, 2, 3, 4]
    >>> choose_sources([0.1, 0.9], [0.1, 0.5, 0.9])
    [0, 0, 1]
    """
    d = np.asarray(source_darkness, dtype=np.float64)
    t = np.asarray(targets, dtype=np.float64)
    n, k = len(d), len(t)
    if n < k:
        return [int(np.argmin(np.abs(d - x))) for x in t]
    cost = (d[:, None] - t[None, :]) ** 2
    acc = np.full((n, k), np.inf)
    back = np.zeros((n, k), dtype=np.int64)
    acc[:, 0] = cost[:, 0]
    for j in range(1, k):
        run_min, run_arg = np.inf, -1
        for i in range(n):
            if i >= 1 and acc[i - 1, j - 1] < run_min:
                run_min, run_arg = acc[i - 1, j - 1], i - 1
            if run_arg >= 0:
                acc[i, j] = run_min + cost[i, j]
                back[i, j] = run_arg
    i = int(np.argmin(acc[:, k - 1]))
    picks = [i]
    for j in range(k - 1, 0, -1):
        i = int(back[i, j])
        picks.append(i)
    return picks[::-1]


def nesting_loss(tiles, *, tolerance: int = 1) -> float:
    """Largest share of pixels that lose ink from one tone to the next darker one.

    The definition of :func:`hatchgen.measure.measure_atlas` at one level: a
    pixel loses ink when its 8-bit intensity rises by more than ``tolerance``
    code values; the result is the max over tone pairs (0 = nested).

    Examples
    --------
    >>> import numpy as np
    >>> a = np.ones((2, 2)); a[0, 0] = 0; b = np.ones((2, 2)); b[1, 1] = 0
    >>> nesting_loss([a, b]), nesting_loss([a, np.minimum(a, b)])
    (0.25, 0.0)
    """
    codes = [np.rint(np.asarray(x, dtype=np.float64) * 255.0).astype(np.int16) for x in tiles]
    losses = [float((hi > lo + tolerance).mean()) for lo, hi in zip(codes, codes[1:])]
    return max(losses, default=0.0)


def enforce_level_order(levels, *, margin: float = 1.0 / 255) -> tuple[tuple, list[str]]:
    """Make darkness strictly increase with tone at every level; return (levels, notes).

    Where tone t is not at least ``margin`` darker than tone t−1 at some level,
    that level's tile of tone t gets a small curve (or, at 1×1, a new value).

    Examples
    --------
    >>> import numpy as np
    >>> lv = np.array([[[100]], [[120]]], np.uint8)       # tone 1 lighter than tone 0
    >>> fixed, notes = enforce_level_order((lv,))
    >>> fixed[0].ravel().tolist(), len(notes)
    ([100, 99], 1)
    """
    out, notes = [], []
    for li, lv in enumerate(levels):
        lv = np.array(lv, dtype=np.uint8, copy=True)
        for t in range(1, lv.shape[0]):
            prev = 1.0 - lv[t - 1].mean(dtype=np.float64) / 255.0
            cur = 1.0 - lv[t].mean(dtype=np.float64) / 255.0
            if cur >= prev + margin - 1e-12:
                continue
            want = prev + margin
            tile = lv[t].astype(np.float64) / 255.0
            for extra in range(0, 64):
                s = _bisect(lambda p: darkness(np.rint(levels_curve(tile, p) * 255) / 255), want + extra / 255.0)
                new = np.clip(np.rint(levels_curve(tile, s) * 255), 0, 255).astype(np.uint8)
                if 1.0 - new.mean(dtype=np.float64) / 255.0 >= want - 1e-12:
                    break
            if 1.0 - new.mean(dtype=np.float64) / 255.0 < want - 1e-12:   # curve saturated: shift values
                shift = int(np.ceil((want - (1.0 - new.mean() / 255.0)) * 255 + 1e-9))
                new = np.clip(new.astype(np.int64) - shift, 0, 255).astype(np.uint8)
            notes.append(f"level {li}: tone {t} darkness {cur:.4f} not above tone {t - 1} ({prev:.4f}); "
                         f"adjusted to {1.0 - new.mean(dtype=np.float64) / 255.0:.4f}")
            lv[t] = new
        out.append(lv)
    return tuple(out), notes


def contrast_levels(levels, *, restore: float = 0.5, max_gain: float = 4.0) -> tuple:
    """Re-stretch levels 1.. around their mean so strokes stay visible; the mean stays put.

    Each level's contrast (standard deviation) is moved ``restore`` of the way
    back to level 0's, gain at most ``max_gain``; an offset found by bisection
    keeps the level's mean where area filtering put it (clipping would move it).

    Examples
    --------
    >>> import numpy as np
    >>> from hatchgen.mips import box_chain
    >>> x = np.where(np.random.default_rng(0).random((1, 16, 16)) < 0.3, 0, 255).astype(np.uint8)
    >>> chain = contrast_levels(box_chain(x))
    >>> bool(chain[1].std() > box_chain(x)[1].std()), abs(int(chain[1].mean()) - int(x.mean())) <= 1
    (True, True)
    """
    base = np.asarray(levels[0], dtype=np.float64) / 255.0
    out = [np.asarray(levels[0], dtype=np.uint8)]
    for lv in levels[1:]:
        f = np.asarray(lv, dtype=np.float64) / 255.0
        new = np.empty_like(lv, dtype=np.uint8)
        for t in range(f.shape[0]):
            std0, std = base[t].std(), f[t].std()
            mean = f[t].mean()
            if f.shape[1] < 2 or std <= 1e-9:
                new[t] = lv[t]
                continue
            gain = min(max_gain, (std + restore * max(std0 - std, 0.0)) / std)

            def level_mean(c, ft=f[t], gain=gain, mean=mean):
                return float(np.clip(np.rint((mean + c + gain * (ft - mean)) * 255), 0, 255).mean() / 255)

            lo, hi = -1.0, 1.0
            for _ in range(40):
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if level_mean(mid) < mean else (lo, mid)
            c = lo if abs(level_mean(lo) - mean) <= abs(level_mean(hi) - mean) else hi
            new[t] = np.clip(np.rint((mean + c + gain * (f[t] - mean)) * 255), 0, 255).astype(np.uint8)
        out.append(new)
    return tuple(out)
