"""Threshold textures: per texel, the tone position at which it turns to ink (Webb et al. 2002 style).

An atlas of nested tones says, for every texel, at which tone it is first
inked. :func:`threshold_level` turns one level's ``(T, h, w)`` tiles into a
``(h, w, 2)`` float32 image: channel 0 is the threshold ``theta`` and channel
1 a half-width ``spread``, both as tone positions normalized by ``T - 1``
(0 = lightest tone, 1 = darkest). A renderer computes, for a tone position
``p`` in the same units, darkness ``clamp((p - theta) / (2 w) + 1/2, 0, 1)``
with ``w = max(spread, AA width)``: one fetch gives continuous tone with
crisp strokes.

Two steps per level:

1. **Order.** Every texel gets an inking key from the nested tones: the tone
   position where its darkness crosses 1/2 (grey texels: anti-aliased edges,
   coarse levels), refined for crisp texels (darkness jumps by >= 0.75 within
   one tone step) from the stroke's centre outwards (toroidal erosion depth:
   strokes thicken as the tone darkens) mixed with a smooth seeded tileable
   noise, so thin strokes do not all appear at once. Texels never crossing
   1/2 come last, darkest first. Ties break by total darkness, then noise.
2. **Calibration.** The level's target darkness curve ``d(p)`` is its tiles'
   mean darkness at the tones, piecewise linear in between (extended
   linearly below tone 0 down to 0 and above the darkest tone up to 1). The
   texel of rank ``r`` of ``N`` takes the darkness slot ``[r/N, (r+1)/N]``:
   it ramps from ``d⁻¹(r/N)`` to ``d⁻¹((r+1)/N)``. The mean over texels of
   these ramps is ``d(p)`` exactly wherever no slot straddles a tone
   (``calibrate="nearest"``: what texel-centre sampling sees). The GPU
   interpolates ``theta`` bilinearly, which shrinks a stroke next to paper
   early on and grows it late (tone contrast rises by up to 0.2); with
   ``calibrate="bilinear"`` (the default) a few fixed-point passes remap the
   values monotonically, ``v -> d⁻¹(D(v))`` with ``D`` the darkness of the
   bilinearly reconstructed level (:func:`threshold_darkness`), each texel
   staying inside the tone step its slot starts in, so strokes of tone t
   still ink after those of tone t-1 (stroke order). Where that is not
   within ``TOLERANCE`` the keys are blurred a little (``SMOOTH``, texels)
   and ranked again: a smoother field that interpolation changes less.
   Levels of 4×4 texels or fewer get one ramp over the whole curve.

Pure numpy; deterministic for a given atlas and seed.
"""
from __future__ import annotations

import numpy as np

__all__ = ["threshold_level", "threshold_levels", "threshold_darkness", "target_curve", "CALIBRATIONS"]

#: calibration models of :func:`threshold_level` (``none``: the uncalibrated inking keys)
CALIBRATIONS = ("bilinear", "nearest", "none")
_STEP_WIDTH = 1e-4
#: blurs (texels) of the inking keys tried in turn by :func:`threshold_level` until the drawn darkness is close
SMOOTH = (0.0, 0.5, 0.7, 1.0)
#: max |drawn - target darkness| at which the bilinear calibration stops trying smoother keys
TOLERANCE = 0.02   # ramps narrower than this (normalized tone positions) are treated as steps


# -- step 1: inking order ------------------------------------------------------
def _erosion_depth(mask: np.ndarray, max_iter: int = 16) -> np.ndarray:
    """How many 4-neighbour toroidal erosions each True texel survives (1 = on the boundary)."""
    depth = np.zeros(mask.shape, np.int32)
    m = mask.copy()
    for _ in range(max_iter):
        if not m.any():
            break
        depth += m
        m = m & np.roll(m, 1, 0) & np.roll(m, -1, 0) & np.roll(m, 1, 1) & np.roll(m, -1, 1)
    return depth


def _local_max(values: np.ndarray, mask: np.ndarray, iterations: int) -> np.ndarray:
    out = np.where(mask, values, 0)
    for _ in range(iterations):
        grown = np.maximum.reduce([out, np.roll(out, 1, 0), np.roll(out, -1, 0), np.roll(out, 1, 1), np.roll(out, -1, 1)])
        out = np.where(mask, grown, 0)
    return out


def _smooth_noise(shape: tuple, seed: int) -> np.ndarray:
    """Tileable low-frequency noise in [0, 1] (random phases, Gaussian spectrum), float64."""
    h, w = shape
    rng = np.random.default_rng(seed)
    fy, fx = np.fft.fftfreq(h)[:, None] * h, np.fft.fftfreq(w)[None, :] * w
    amp = np.exp(-(fx ** 2 + fy ** 2) / (2.0 * 3.0 ** 2))
    spectrum = amp * np.exp(2j * np.pi * rng.random((h, w)))
    field = np.real(np.fft.ifft2(spectrum))
    lo, hi = field.min(), field.max()
    return (field - lo) / (hi - lo) if hi > lo else np.full(shape, 0.5)


def _blur(field: np.ndarray, sigma: float) -> np.ndarray:
    """Toroidal Gaussian blur of standard deviation ``sigma`` texels (FFT), float64."""
    if sigma <= 0:
        return field
    fy, fx = np.fft.fftfreq(field.shape[0])[:, None], np.fft.fftfreq(field.shape[1])[None, :]
    gain = np.exp(-2.0 * np.pi ** 2 * sigma ** 2 * (fx ** 2 + fy ** 2))
    return np.real(np.fft.ifft2(np.fft.fft2(field) * gain))


def _inking_rank(tiles: np.ndarray, *, seed: int, noise: float, smooth: float) -> tuple:
    """``(rank, key)``: each texel's inking order 0..N-1 and its key in tone units (see step 1)."""
    T = tiles.shape[0]
    darkness = np.maximum.accumulate(1.0 - tiles.astype(np.float64) / 255.0, axis=0)  # nested: never lighter
    d = np.concatenate([np.zeros((1,) + darkness.shape[1:]), darkness])  # virtual paper tone at position -1
    above = d >= 0.5
    never = ~above.any(axis=0)
    k = np.where(never, 1, np.argmax(above, axis=0))  # first index with d >= 0.5 (>= 1 since d[0] = 0)
    lo = np.take_along_axis(d, (k - 1)[None], 0)[0]
    hi = np.take_along_axis(d, k[None], 0)[0]
    step = np.maximum(hi - lo, 1e-6)
    tone_before = (k - 2).astype(np.float64)  # position of index k-1
    key = tone_before + (0.5 - lo) / step
    crisp = (step >= 0.75) & ~never
    order = np.zeros(key.shape)
    field = _smooth_noise(key.shape, seed)
    for t in np.unique(k[crisp]):
        new = crisp & (k == t)
        depth = _erosion_depth(new)
        thick = _local_max(depth, new, int(depth.max()))
        centre_first = 1.0 - (depth - 0.5) / np.maximum(thick, 1)  # centre ~0, boundary ~1
        order[new] = ((1.0 - noise) * centre_first + noise * field)[new]
    key = np.where(crisp, tone_before + 0.02 + 0.96 * order, key)
    key = np.where(never, T - 0.5 + (0.5 - darkness[-1]), key)  # after every crossing texel, darkest first
    smoothed = _blur(np.clip(key, -1.0, T), smooth)
    ranking = np.lexsort((field.ravel(), -darkness.sum(axis=0).ravel(), key.ravel(), smoothed.ravel()))
    rank = np.empty(ranking.size, np.int64)
    rank[ranking] = np.arange(ranking.size)
    return rank.reshape(key.shape), key


# -- step 2: calibration -------------------------------------------------------
def target_curve(tiles) -> tuple:
    """Knots ``(positions, darkness)`` of a level's target darkness curve, extended to darkness 0 and 1.

    Positions are normalized tone positions (tone ``t`` at ``t / (T - 1)``); the
    darkness at the tones is the tiles' mean darkness, made non-decreasing.
    Below tone 0 and above tone ``T - 1`` the curve continues with the slope of
    its end segment (the mean slope where that one is flat) until 0 and 1.

    Examples
    --------
    >>> grey = np.array([255, 204, 153, 102, 51], np.uint8).reshape(5, 1, 1)   # 0, .2, .4, .6, .8
    >>> [np.round(v, 3).tolist() for v in target_curve(grey)]
    [[0.0, 0.25, 0.5, 0.75, 1.0, 1.25], [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]]
    """
    tiles = np.asarray(tiles)
    T = tiles.shape[0]
    y = np.clip(np.maximum.accumulate(1.0 - tiles.reshape(T, -1).mean(axis=1, dtype=np.float64) / 255.0), 0.0, 1.0)
    x = np.arange(T) / (T - 1)
    mean_slope = y[-1] - y[0]                      # darkness per unit of normalized position
    first, last = (y[1] - y[0]) * (T - 1), (y[-1] - y[-2]) * (T - 1)
    xs, ys = list(x), list(y)
    if y[0] > 0:
        slope = first if first > 0 else (mean_slope if mean_slope > 0 else 1.0)
        xs.insert(0, -y[0] / slope)
        ys.insert(0, 0.0)
    if y[-1] < 1:
        slope = last if last > 0 else (mean_slope if mean_slope > 0 else 1.0)
        xs.append(1.0 + (1.0 - y[-1]) / slope)
        ys.append(1.0)
    return np.array(xs), np.array(ys)


def _inverse(xs: np.ndarray, ys: np.ndarray, y: np.ndarray, *, side: str) -> np.ndarray:
    """Tone position where the curve reaches darkness ``y``: ``left`` = first such p, ``right`` = last."""
    keep = np.r_[True, np.diff(ys) > 0] if side == "left" else np.r_[np.diff(ys) > 0, True]
    return np.interp(y, ys[keep], xs[keep])


def _bilinear(values: np.ndarray, samples: int) -> np.ndarray:
    """Texel-centred bilinear reconstruction (REPEAT) at ``samples`` × ``samples`` points per texel."""
    out = values
    for axis in (0, 1):
        n = out.shape[axis]
        x = (np.arange(n * samples) + 0.5) / samples - 0.5
        i0 = np.floor(x).astype(np.int64)
        f = x - i0
        shape = [1, 1]
        shape[axis] = -1
        f = f.reshape(shape)
        out = np.take(out, i0 % n, axis=axis) * (1 - f) + np.take(out, (i0 + 1) % n, axis=axis) * f
    return out


def _ramp_darkness(lo: np.ndarray, hi: np.ndarray, positions: np.ndarray) -> np.ndarray:
    """Mean over ramps ``clamp((p - lo) / (hi - lo))`` (steps ``p > lo`` where hi - lo < 1e-4), exactly."""
    lo, hi = lo.ravel(), hi.ravel()
    p = np.asarray(positions, np.float64).ravel()
    narrow = hi - lo < _STEP_WIDTH
    centre = np.sort(0.5 * (lo + hi)[narrow])
    total = np.searchsorted(centre, p, side="left").astype(np.float64)
    a, b = lo[~narrow], hi[~narrow]
    if a.size:
        inv = 1.0 / (b - a)
        oa, ob = np.argsort(a), np.argsort(b)
        s1, s2 = np.r_[0, np.cumsum(inv[oa])], np.r_[0, np.cumsum((a * inv)[oa])]
        s3, s4 = np.r_[0, np.cumsum(inv[ob])], np.r_[0, np.cumsum((b * inv)[ob])]
        ia, ib = np.searchsorted(a[oa], p), np.searchsorted(b[ob], p)
        total += p * s1[ia] - s2[ia] - p * s3[ib] + s4[ib]
    return total / lo.size


def _model_darkness(lo: np.ndarray, hi: np.ndarray, positions, *, model: str, samples: int) -> np.ndarray:
    if model == "bilinear" and lo.size > 1:
        lo, hi = _bilinear(lo, samples), _bilinear(hi, samples)
    return _ramp_darkness(lo, hi, positions)


def threshold_level(tiles, *, seed: int = 0, noise: float = 0.5, smooth=SMOOTH, calibrate: str = "nearest",
                    samples: int = 4, iterations: int = 6, tolerance: float = TOLERANCE) -> np.ndarray:
    """Threshold and spread of one level: ``(T, h, w)`` uint8 tiles -> ``(h, w, 2)`` float32.

    Parameters
    ----------
    tiles : ndarray (T, h, w) uint8
        One level of an atlas, tone 0 lightest; 255 = paper.
    seed : int
        Seed of the tileable noise that orders crisp texels within a tone step.
    noise : float
        Weight of that noise against the centre-first erosion order (0..1).
    smooth : float or sequence of float
        Standard deviation in texels of the toroidal Gaussian blur of the keys before ranking: a
        smoother field, so that bilinear interpolation changes its darkness less (0: raw keys, the
        crispest strokes). With several, the first whose calibrated darkness is within
        ``tolerance`` of the target at the tones and midpoints is kept (else the closest).
    calibrate : {"bilinear", "nearest", "none"}
        Which sampling the drawn darkness is matched to (module docstring);
        ``none`` keeps the raw inking keys (the crossing of darkness 1/2, spread 0).
    samples : int
        Points per texel side of the bilinear model.
    iterations : int
        Fixed-point passes of the bilinear calibration.
    tolerance : float
        See ``smooth``.

    Examples
    --------
    >>> tiles = np.full((3, 4, 4), 255, np.uint8); tiles[1:, :, 0] = 0; tiles[2, :, 1] = 0
    >>> th = threshold_level(tiles, calibrate="nearest")
    >>> th.shape, bool((th[:, 0, 0] <= 0.5).all()), bool((th[:, 1, 0] > 0.5).all() and (th[:, 1, 0] <= 1).all())
    ((4, 4, 2), True, True)
    >>> bool((th[:, 2:, 0] - th[:, 2:, 1] >= 1).all())   # never inked up to the darkest tone
    True
    >>> grey = np.array([255, 204, 153, 102, 51], np.uint8).reshape(5, 1, 1)  # 1x1 level: 0, .2, ... .8
    >>> np.round(threshold_level(grey)[0, 0] * 4, 3).tolist()   # one ramp from tone 0 to tone 5
    [2.5, 2.5]
    """
    tiles = np.asarray(tiles)
    if tiles.ndim != 3 or tiles.shape[0] < 2:
        raise ValueError(f"threshold_level: tiles of shape {tiles.shape} (allowed: (T, h, w) with T >= 2)")
    if calibrate not in CALIBRATIONS:
        raise ValueError(f"threshold_level: calibrate {calibrate!r} (allowed: {', '.join(CALIBRATIONS)})")
    T = tiles.shape[0]
    sigmas = [float(smooth)] if np.ndim(smooth) == 0 else [float(v) for v in smooth]
    if calibrate != "bilinear" or tiles.shape[1] * tiles.shape[2] <= 16:
        sigmas = sigmas[:1]
    xs, ys = target_curve(tiles)
    checks = np.arange(2 * T - 1) / (2 * (T - 1))
    best = None
    for sigma in sigmas:
        rank, key = _inking_rank(tiles, seed=seed, noise=noise, smooth=sigma)
        if calibrate == "none":
            return np.stack([key / (T - 1), np.zeros_like(key)], axis=-1).astype(np.float32)
        lo, hi = _calibrated(rank, xs, ys, model=calibrate, samples=samples, iterations=iterations)
        error = np.abs(_model_darkness(lo, hi, checks, model=calibrate, samples=samples)
                       - np.interp(checks, xs, ys)).max()
        if best is None or error < best[0]:
            best = (error, lo, hi)
        if error <= tolerance:
            break
    _, lo, hi = best
    return np.stack([0.5 * (lo + hi), 0.5 * (hi - lo)], axis=-1).astype(np.float32)


def _calibrated(rank: np.ndarray, xs: np.ndarray, ys: np.ndarray, *, model: str, samples: int,
                iterations: int) -> tuple:
    """Ramp ends ``(lo, hi)`` per texel: the rank's darkness slot, remapped for the bilinear model."""
    n = rank.size
    lo = _inverse(xs, ys, rank / n, side="right")
    hi = _inverse(xs, ys, (rank + 1) / n, side="left")
    if model == "bilinear" and n <= 16:   # 1x1 to 4x4: one ramp over the whole curve for every texel
        return np.full(rank.shape, xs[0]), np.full(rank.shape, xs[-1])
    if model == "bilinear":
        # each texel may move only within the tone step its darkness slot starts in: strokes of tone t
        # still ink after those of tone t-1 (stroke order), the remap only redistributes inside a step
        step = np.clip(np.searchsorted(xs, lo, side="right") - 1, 0, len(xs) - 2)
        floor, ceil = xs[step], xs[step + 1]
        for _ in range(iterations):
            drawn = _model_darkness(lo, hi, np.concatenate([lo.ravel(), hi.ravel()]), model="bilinear",
                                    samples=samples)
            lo = np.clip(_inverse(xs, ys, drawn[:n].reshape(lo.shape), side="right"), floor, ceil)
            hi = np.clip(np.maximum(_inverse(xs, ys, drawn[n:].reshape(hi.shape), side="left"), lo), floor, ceil)
    return lo, hi


def threshold_levels(atlas, *, seed: int | None = None, noise: float = 0.5, smooth=SMOOTH,
                     calibrate: str = "nearest") -> tuple:
    """:func:`threshold_level` of every level of an :class:`hatchgen.atlas.Atlas` (the atlas's seed by default).

    Examples
    --------
    >>> from hatchgen.atlas import Atlas
    >>> from hatchgen.mips import box_chain
    >>> tiles = np.full((3, 8, 8), 255, np.uint8); tiles[1:, :, ::4] = 0; tiles[2, :, 1::4] = 0
    >>> levels = threshold_levels(Atlas(levels=box_chain(tiles), style="crosshatch", targets=(0, .25, .5),
    ...                                 mips="box", seed=0))
    >>> [lv.shape for lv in levels]
    [(8, 8, 2), (4, 4, 2), (2, 2, 2), (1, 1, 2)]
    """
    seed = atlas.seed if seed is None else seed
    return tuple(threshold_level(level, seed=seed + i, noise=noise, smooth=smooth, calibrate=calibrate)
                 for i, level in enumerate(atlas.levels))


def threshold_darkness(level: np.ndarray, positions, *, model: str = "bilinear", samples: int = 4) -> np.ndarray:
    """Mean darkness of a thresholded level at normalized tone positions, as the GPU draws it.

    Each texel ramps from ``theta - spread`` to ``theta + spread`` (a step where
    the spread is ~0). ``model="bilinear"`` reconstructs both channels
    bilinearly at ``samples`` points per texel side (the sampler's LINEAR
    filter, when a texel covers a pixel or more); ``"nearest"`` uses the texels
    as they are. Tests and the benchmark compare this with the atlas's darkness.

    Examples
    --------
    >>> grey = np.array([255, 204, 153, 102, 51], np.uint8).reshape(5, 1, 1)
    >>> np.round(threshold_darkness(threshold_level(grey), [0, .25, .5, .75]), 3).tolist()
    [0.0, 0.2, 0.4, 0.6]
    """
    if model not in ("bilinear", "nearest"):
        raise ValueError(f"threshold_darkness: model {model!r} (allowed: bilinear, nearest)")
    theta, spread = level[..., 0].astype(np.float64), level[..., 1].astype(np.float64)
    return _model_darkness(theta - spread, theta + spread, positions, model=model, samples=samples)
