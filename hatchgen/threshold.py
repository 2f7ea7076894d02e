"""Threshold textures: per texel, the tone position at which it turns to ink (Webb et al. 2002 style).

An atlas of nested tones says, for every texel, at which tone it is first
inked. :func:`threshold_level` turns one level's ``(T, h, w)`` tiles into a
``(h, w, 2)`` float32 image: channel 0 is the threshold ``theta`` and channel
1 a half-width ``spread``, both as tone positions normalized by ``T - 1``
(0 = lightest tone, 1 = darkest). A renderer then computes, for a tone
position ``p`` in the same units, ``intensity = smoothstep(theta - w,
theta + w, p)`` reversed, with ``w = max(spread, AA width)``: one fetch gives
continuous tone with crisp strokes.

How ``theta`` is refined (nested tones only say "inked between tone t-1 and t"):

- *crisp texels* (darkness jumps by >= 0.75 within one tone step): ``theta``
  lies in ``(t - 1, t]``, ordered from the stroke's centre outwards (centres
  ink first, by toroidal erosion depth: strokes thicken as the tone darkens)
  mixed with a smooth seeded tileable noise so that thin strokes do not all
  appear at once; ``spread = 0``.
- *grey texels* (anti-aliased edges, coarse mip levels): ``theta`` is where the
  piecewise-linear darkness crosses 0.5 and ``spread = 0.5 / slope``, so a
  1×1 level of darkness ``0, .2, .4, .6, .8`` reproduces exactly that ramp.
- a texel never inked gets ``theta = (T - 0.5) / (T - 1)`` (beyond the darkest).

Pure numpy; deterministic for a given atlas and seed.
"""
from __future__ import annotations

import numpy as np

__all__ = ["threshold_level", "threshold_levels", "threshold_darkness", "NEVER_INKED"]

#: half a tone past the darkest: the texel stays paper at every tone position
NEVER_INKED = 0.5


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


def threshold_level(tiles, *, seed: int = 0, noise: float = 0.5) -> np.ndarray:
    """Threshold and spread of one level: ``(T, h, w)`` uint8 tiles -> ``(h, w, 2)`` float32.

    Parameters
    ----------
    tiles : ndarray (T, h, w) uint8
        One level of an atlas, tone 0 lightest; 255 = paper.
    seed : int
        Seed of the tileable noise that orders crisp texels within a tone step.
    noise : float
        Weight of that noise against the centre-first erosion order (0..1).

    Examples
    --------
    >>> tiles = np.full((3, 4, 4), 255, np.uint8); tiles[1:, :, 0] = 0; tiles[2, :, 1] = 0
    >>> th = threshold_level(tiles)
    >>> th.shape, bool((th[:, 0, 0] <= 0.5).all()), bool((th[:, 1, 0] > 0.5).all() and (th[:, 1, 0] <= 1).all())
    ((4, 4, 2), True, True)
    >>> float(th[0, 3, 0]) == 1.25   # never inked: (T - 0.5) / (T - 1)
    True
    >>> grey = np.array([255, 204, 153, 102, 51], np.uint8).reshape(5, 1, 1)  # 1x1 level: 0, .2, ... .8
    >>> np.round(threshold_level(grey)[0, 0] * 4, 3).tolist()   # crosses 0.5 at tone 2.5, ramp half-width 2.5
    [2.5, 2.5]
    """
    tiles = np.asarray(tiles)
    if tiles.ndim != 3 or tiles.shape[0] < 2:
        raise ValueError(f"threshold_level: tiles of shape {tiles.shape} (allowed: (T, h, w) with T >= 2)")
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
    theta = tone_before + (0.5 - lo) / step
    spread = 0.5 / step
    crisp = (step >= 0.75) & ~never
    # crisp texels: order inside (t-1, t] from the stroke centre outwards, mixed with smooth noise
    order = np.zeros(theta.shape)
    field = _smooth_noise(theta.shape, seed)
    for t in np.unique(k[crisp]):
        new = crisp & (k == t)
        depth = _erosion_depth(new)
        thick = _local_max(depth, new, int(depth.max()))
        centre_first = 1.0 - (depth - 0.5) / np.maximum(thick, 1)  # centre ~0, boundary ~1
        order[new] = ((1.0 - noise) * centre_first + noise * field)[new]
    theta = np.where(crisp, tone_before + 0.02 + 0.96 * order, theta)
    spread = np.where(crisp, 0.0, spread)
    theta = np.where(never, T - 1 + NEVER_INKED, theta)
    spread = np.where(never, 0.0, spread)
    return (np.stack([theta, spread], axis=-1) / (T - 1)).astype(np.float32)


def threshold_levels(atlas, *, seed: int | None = None, noise: float = 0.5) -> tuple:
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
    return tuple(threshold_level(level, seed=seed + i, noise=noise) for i, level in enumerate(atlas.levels))


def threshold_darkness(level: np.ndarray, positions) -> np.ndarray:
    """Mean darkness of a thresholded level at normalized tone positions (sharp step, spread as a ramp).

    This is what the GPU draws when a texel covers many pixels; tests and the
    benchmark compare it with the atlas's own tone darkness.

    Examples
    --------
    >>> grey = np.array([255, 204, 153, 102, 51], np.uint8).reshape(5, 1, 1)
    >>> np.round(threshold_darkness(threshold_level(grey), [0, .25, .5, .75]), 3).tolist()
    [0.0, 0.2, 0.4, 0.6]
    """
    theta, spread = level[..., 0].astype(np.float64).ravel(), level[..., 1].astype(np.float64).ravel()
    p = np.asarray(positions, np.float64)[:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        ramp = np.clip((p - theta + spread) / np.where(spread > 0, 2 * spread, 1.0), 0.0, 1.0)
    step = (p > theta).astype(np.float64)
    return np.where(spread > 0, ramp, step).mean(axis=1)
