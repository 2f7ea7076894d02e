"""Tonal art maps: nested strokes over tones × mip levels, calibrated to tone targets.

One ordered stroke list per style (:mod:`hatchgen.styles`). At each rendered
level, tone ``t`` is the *prefix* of that list whose measured darkness is
closest to ``targets[t]`` (Praun et al. 2001); strokes are added to one canvas
in order, so every stroke of tone ``t`` is, pixel for pixel, in every darker
tone (ink composes multiplicatively, a pixel never gets lighter). Levels are
rendered from the same strokes with widths kept at one texel or more, and a
coarser level never uses more strokes than the finer one, so every stroke of a
coarse level is also in the finer levels of the same tone.

Mip modes: ``strokes`` renders each level of side >= 16 from the strokes and
box-filters the smaller ones from the 16×16 level (their mean then stays on
target and darkness stays monotone down to 1×1); ``box`` is
:func:`hatchgen.mips.box_chain` of level 0; ``none`` is level 0 only. A target
the strokes cannot reach (for example 1.0) is met by a uniform ink wash over
the full stroke set, which keeps the nesting.
"""
from __future__ import annotations

import numpy as np

from hatchgen.atlas import MIP_MODES, STYLES, Atlas, level_count
from hatchgen.errors import InputError

__all__ = ["make_atlas", "default_targets", "STROKE_MIN_SIDE", "MIN_WIDTH", "MAX_CANVAS"]

STROKE_MIN_SIDE = 16  # smaller levels are box-filtered from the 16×16 strokes level
MIN_WIDTH = 1.0  # smallest stroke width, in texels of the level being rendered
MAX_CANVAS = 16384  # size × supersample


def default_targets(tones: int) -> tuple:
    """Default target darkness per tone: 0.04 (nearly paper) to 0.78, evenly spaced.

    Examples
    --------
    >>> default_targets(5)
    (0.04, 0.225, 0.41, 0.595, 0.78)
    >>> default_targets(2)
    (0.04, 0.78)
    """
    tones = _check_tones(tones)
    return tuple(round(float(x), 6) for x in np.linspace(0.04, 0.78, tones))


def _check_tones(tones) -> int:
    if isinstance(tones, bool) or not isinstance(tones, (int, np.integer)) or not 2 <= tones <= 16:
        raise InputError(f"{tones!r} is not an integer in range (allowed: 2..16)", keyword="tones")
    return int(tones)


def _check_args(style, size, tones, targets, mips, seed, supersample):
    if style not in STYLES:
        raise InputError(f"{style!r} is not a known style (allowed: {'|'.join(STYLES)})", keyword="style")
    if (isinstance(size, bool) or not isinstance(size, (int, np.integer)) or not 32 <= size <= 4096
            or size & (size - 1)):
        raise InputError(f"{size!r} is not a power of two in range (allowed: 32, 64, ..., 4096)", keyword="size")
    tones = _check_tones(tones)
    if mips not in MIP_MODES:
        raise InputError(f"{mips!r} is not a mip mode (allowed: {'|'.join(MIP_MODES)})", keyword="mips")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError(f"{seed!r} is not an integer >= 0 (allowed: 0, 1, 2, ...)", keyword="seed")
    if (isinstance(supersample, bool) or not isinstance(supersample, (int, np.integer))
            or not 1 <= supersample <= 8):
        raise InputError(f"{supersample!r} is not an integer in range (allowed: 1..8)", keyword="supersample")
    if size * supersample > MAX_CANVAS:
        raise InputError(f"{supersample} with size {size} needs a {size * supersample} px canvas "
                         f"(allowed: size × supersample <= {MAX_CANVAS})", keyword="supersample")
    if targets is None:
        return int(size), tones, default_targets(tones), int(seed), int(supersample)
    try:
        values = tuple(float(x) for x in targets)
    except (TypeError, ValueError):
        raise InputError(f"{targets!r} is not a list of numbers (allowed: {tones} values in [0, 1])",
                         keyword="targets") from None
    text = ",".join(f"{x:g}" for x in values)
    if len(values) != tones:
        raise InputError(f"{text} has {len(values)} values for {tones} tones (allowed: exactly `tones` values)",
                         keyword="targets")
    if not all(np.isfinite(values)) or min(values) < 0 or max(values) > 1:
        raise InputError(f"{text} has values outside [0, 1] (allowed: darkness in [0, 1])", keyword="targets")
    if any(b <= a for a, b in zip(values, values[1:])):
        raise InputError(f"{text} is not strictly increasing (allowed: increasing darkness, lightest first)",
                         keyword="targets")
    return int(size), tones, values, int(seed), int(supersample)


def _darkness(canvas: np.ndarray) -> float:
    """Darkness of the tile inside a padded canvas."""
    import cv2

    from hatchgen.strokes import Raster

    return 1.0 - cv2.mean(Raster.inner(canvas))[0] / 255.0


#: smallest darkness step a wash adds (one 8-bit code value of paper)
WASH_STEP = 1.0 / 255.0


def _wash(canvas: np.ndarray, darkness: float, target: float) -> np.ndarray:
    """Darken a canvas uniformly (multiplicatively) so its darkness becomes ``target``."""
    paper = 1.0 - darkness
    scale = 0.0 if paper <= 0 else max(0.0, min(1.0, (1.0 - target) / paper))
    return np.clip(np.rint(canvas * scale), 0, 255).astype(np.uint8)


def _add_strokes(raster, canvas, k, d, target, *, lo, hi):
    """Draw strokes ``k``, ``k + 1``, ... (at most up to ``hi``) until the darkness reaches ``target``.

    Returns ``(canvas, k, d)`` with the stroke count nearest the target (not below ``lo``): steps
    guessed from the darkness per stroke so far, then a bisection inside the step that crosses it.
    """
    while d < target and k < hi:
        # Guess the remaining strokes from the darkness per stroke so far.
        step = 32 if k == 0 or d <= 0 else int((target - d) * k / d) + 8
        step = max(1, min(step, hi - k))
        base = canvas.copy()
        raster.draw(canvas, k, k + step)
        d_new = _darkness(canvas)
        if d_new < target:
            k, d = k + step, d_new
            continue
        # The target lies within this step: bisect for the crossing stroke.
        lo_k, lo_d, hi_k, hi_d, hi_c = k, d, k + step, d_new, canvas
        while hi_k - lo_k > 1:
            mid = (lo_k + hi_k) // 2
            trial = base.copy()
            raster.draw(trial, lo_k, mid)
            dm = _darkness(trial)
            if dm < target:
                lo_k, lo_d, base = mid, dm, trial
            else:
                hi_k, hi_d, hi_c = mid, dm, trial
        if lo_k >= lo and target - lo_d < hi_d - target:
            return base, lo_k, lo_d
        return hi_c, hi_k, hi_d
    return canvas, k, d


def tone_prefixes(raster, targets, *, cap=None):
    """Render the tones of one level: prefix lengths and canvases, nested.

    Parameters
    ----------
    raster : hatchgen.strokes.Raster
        The level's strokes, in priority order.
    targets : sequence of float
        Target darkness per tone, increasing.
    cap : sequence of int, optional
        Most strokes tone ``t`` may use (the finer level's counts).

    Returns
    -------
    counts : list of int
        Strokes used per tone (increasing; equal for a tone that is its lighter neighbour plus a faint
        wash, when one more stroke would overshoot a target closer than one stroke's ink).
    canvases : list of ndarray
        The canvas (supersampled) of each tone.

    Examples
    --------
    >>> import numpy as np
    >>> from hatchgen.strokes import Raster
    >>> from hatchgen.styles import make_strokes
    >>> r = Raster(make_strokes("stipple", seed=0), 32)
    >>> counts, canvases = tone_prefixes(r, (0.1, 0.5))
    >>> counts[0] < counts[1], [round(1 - float(c.mean()) / 255, 2) for c in canvases]
    (True, [0.1, 0.5])
    """
    n = raster.count
    canvas = raster.blank()
    k, d, d_prev = 0, 0.0, 0.0
    counts, canvases = [], []
    for t, target in enumerate(targets):
        hi = n if cap is None else min(n, cap[t])
        lo = min(hi, counts[-1] + 1) if counts else 0
        if k < lo:
            trial = canvas.copy()
            raster.draw(trial, k, lo)
            d_one = _darkness(trial)
            washed = max(target, d + WASH_STEP)
            if d_one > target and d_one - target > washed - target:
                # one more stroke overshoots a target closer than a stroke's ink (nearly equal
                # neighbouring targets): a faint uniform wash is strictly darker and nearer
                canvas = _wash(canvas, d, washed)
                d = _darkness(canvas)
                counts.append(k)
                canvases.append(raster.inner(canvas).copy())
                d_prev = d
                continue
            canvas, k, d = trial, lo, d_one
        canvas, k, d = _add_strokes(raster, canvas, k, d, target, lo=lo, hi=hi)
        if counts and d < d_prev + 0.5 * WASH_STEP:
            # no stroke left to add under the cap (a coarser level of nearly equal targets):
            # stay strictly darker than the lighter tone with a faint wash, which keeps nesting
            canvas = _wash(canvas, d, max(target, d_prev + WASH_STEP))
            d = _darkness(canvas)
        counts.append(k)
        if d < target and k >= n:
            canvases.append(_wash(raster.inner(canvas), d, target))
        else:
            canvases.append(raster.inner(canvas).copy())
        d_prev = d
    return counts, canvases


def make_atlas(style, *, size=256, tones=5, targets=None, mips="strokes", seed=0, supersample=2,
               progress=False) -> Atlas:
    """Generate a tone atlas: ``tones`` nested, seamless tiles with their mip levels.

    Parameters
    ----------
    style : {"crosshatch", "stipple", "bricks"}
    size : int
        Level-0 side, a power of two in 32..4096.
    tones : int
        Number of tones, 2..16 (tone 0 lightest).
    targets : sequence of float, optional
        Darkness per tone, strictly increasing in [0, 1]; default :func:`default_targets`.
    mips : {"strokes", "box", "none"}
    seed : int
        Seed of the strokes (same arguments, same pixels).
    supersample : int
        Render at ``supersample`` × resolution and area-average down (1..8).
    progress : bool
        Show a progress bar over levels (stderr).

    Examples
    --------
    >>> a = make_atlas("crosshatch", size=32, tones=3)
    >>> a.n_levels, a.darkness()[:, 0].round(1).tolist()
    (6, [0.0, 0.4, 0.8])
    """
    from hatchgen.mips import box_chain
    from hatchgen.strokes import Raster, downsample
    from hatchgen.styles import make_strokes

    size, tones, targets, seed, supersample = _check_args(style, size, tones, targets, mips, seed, supersample)
    strokes = make_strokes(style, seed=seed)
    n_levels = level_count(size)
    if mips == "strokes":
        rendered = [lv for lv in range(n_levels) if size >> lv >= min(STROKE_MIN_SIDE, size)]
    else:
        rendered = [0]
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(rendered), desc=f"{style} {size}", unit="level", leave=False)
    levels, cap, counts_per_level = [], None, []
    for lv in rendered:
        side = size >> lv
        raster = Raster(strokes, side, supersample=supersample, min_width=MIN_WIDTH)
        cap, canvases = tone_prefixes(raster, targets, cap=cap)
        counts_per_level.append(cap)
        levels.append(np.stack([downsample(c, side) for c in canvases]))
        if bar is not None:
            bar.update(1)
    if bar is not None:
        bar.close()
    if mips == "strokes":
        levels = levels + list(box_chain(levels[-1])[1:])
    elif mips == "box":
        levels = list(box_chain(levels[0]))
    params = {
        "supersample": supersample,
        "min_width": MIN_WIDTH,
        "stroke_min_side": STROKE_MIN_SIDE,
        "strokes_per_tone": counts_per_level,
        "generator": "hatchgen.tam",
    }
    return Atlas(levels=tuple(levels), style=style, targets=targets, mips=mips, seed=seed, params=params)
