"""1D toon ramps: the seed's diffuse, specular and edge (silhouette) step functions.

A ramp is an N×1 lookup texture. Texel ``i`` represents the shading term
``x = (i + 0.5) / width``; index 0 is the unlit / dark end. Values are linear
data (not sRGB), meant to be sampled with nearest filtering and clamp-to-edge,
without mipmaps — what three.js ``gradientMap``, Godot and Unity toon shaders
expect.

Kinds
-----
diffuse
    ``bands`` flat bands of ``max(N·L, 0)``; band ``k`` (0-based, darkest first)
    has value ``(k + 1) / bands``, so the unlit band is not black (the
    silhouette ramp provides the black outline). Band edges are the
    ``bands - 1`` thresholds: ``threshold`` (for 2 bands, default 0.5) or a
    list of increasing thresholds; default evenly spaced ``k / bands``.
specular
    One step of the highlight term: 0 below ``threshold`` (default 0.5),
    255 at or above it. ``bands`` is ignored.
edge
    Silhouette ramp of ``max(N·V, 0)``: 0 (ink) below the width ``threshold``
    (default 0.3), 255 (white, multiplies to no change) at or above it.

Softness
--------
``softness = 0`` gives the seed's hard steps exactly: texel ``i`` takes the
upper value iff ``x_i >= threshold``. ``softness = s > 0`` replaces each step
at threshold ``t`` by a smoothstep over ``[t - h, t + h]`` with
``h = s * g / 2``, where ``g`` is the distance from ``t`` to the nearest other
threshold or to the ends 0 and 1 — so transitions never overlap and at
``s = 1`` neighbouring transitions just touch. The smoothstep is integrated
exactly over each texel's footprint (area anti-aliasing), so even a
transition narrower than a texel gives an intermediate value at the step.
"""
from __future__ import annotations

import numbers

import numpy as np

from hatchgen.errors import InputError

__all__ = ["KINDS", "DEFAULT_THRESHOLD", "ramp_params", "make_ramp"]

KINDS = ("diffuse", "specular", "edge")
DEFAULT_THRESHOLD = {"diffuse": 0.5, "specular": 0.5, "edge": 0.3}
#: the edge ramp is kept to a band along the silhouette at most this fraction of the frame height wide
#: (shaders/chunks/edge_pars.glsl, the three.js material, renderer.measure.reference.edge_index)
EDGE_BAND = 0.08
WIDTH_RANGE = (2, 4096)
BANDS_RANGE = (1, 256)


def _is_int(value) -> bool:
    return isinstance(value, numbers.Integral) and not isinstance(value, bool)


def _is_real(value) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def _check_unit(value, keyword: str) -> float:
    if not _is_real(value) or not np.isfinite(float(value)) or not 0.0 <= float(value) <= 1.0:
        raise InputError(f"{value!r} is not a number in [0, 1] (allowed: 0..1)", keyword=keyword)
    return float(value)


def ramp_params(kind, *, width=256, bands=2, threshold=None, softness=0.0) -> dict:
    """Validate ramp options and return them in canonical form.

    Returns a dict with ``kind``, ``width``, ``bands`` (1 for specular and
    edge), ``thresholds`` (list of floats, the step positions) and
    ``softness``. Raises :class:`~hatchgen.errors.InputError` naming the CLI
    flag on bad input.

    Examples
    --------
    >>> ramp_params("diffuse", bands=4)["thresholds"]
    [0.25, 0.5, 0.75]
    >>> ramp_params("edge")["thresholds"]
    [0.3]
    >>> ramp_params("toon")
    Traceback (most recent call last):
    ...
    hatchgen.errors.InputError: kind: 'toon' is not a ramp kind (allowed: diffuse, specular, edge)
    """
    if kind not in KINDS:
        raise InputError(f"{kind!r} is not a ramp kind (allowed: {', '.join(KINDS)})", keyword="kind")
    lo, hi = WIDTH_RANGE
    if not _is_int(width) or not lo <= width <= hi:
        raise InputError(f"{width!r} is out of range (allowed: integers {lo}..{hi})", keyword="width")
    lo, hi = BANDS_RANGE
    if not _is_int(bands) or not lo <= bands <= hi:
        raise InputError(f"{bands!r} is out of range (allowed: integers {lo}..{hi})", keyword="bands")
    softness = _check_unit(softness, "softness")
    if kind != "diffuse":
        t = DEFAULT_THRESHOLD[kind] if threshold is None else threshold
        if not _is_real(t):
            raise InputError(f"{threshold!r} is not a single number in [0, 1] (allowed: 0..1)",
                             keyword="threshold")
        return {"kind": kind, "width": int(width), "bands": 1, "thresholds": [_check_unit(t, "threshold")],
                "softness": softness}
    n = int(bands)
    if threshold is None:
        thresholds = [DEFAULT_THRESHOLD["diffuse"]] if n == 2 else [k / n for k in range(1, n)]
    else:
        values = [threshold] if _is_real(threshold) else list(threshold) if isinstance(threshold, (list, tuple)) else None
        if values is None:
            raise InputError(f"{threshold!r} is not a number or a list of numbers (allowed: 0..1)",
                             keyword="threshold")
        thresholds = [_check_unit(v, "threshold") for v in values]
        if len(thresholds) != n - 1:
            raise InputError(
                f"{len(thresholds)} value(s) given for bands {n} (allowed: exactly {n - 1} "
                "increasing values, or none for evenly spaced bands)", keyword="threshold"
            )
        if any(b <= a for a, b in zip(thresholds, thresholds[1:])):
            raise InputError(f"{thresholds} is not strictly increasing (allowed: increasing values in [0, 1])",
                             keyword="threshold")
    return {"kind": kind, "width": int(width), "bands": n, "thresholds": thresholds, "softness": softness}


def _smoothstep_integral(u: np.ndarray) -> np.ndarray:
    """Antiderivative of smoothstep(u) = 3u² − 2u³ clamped to [0, 1], zero at u <= 0."""
    c = np.clip(u, 0.0, 1.0)
    return c**3 - 0.5 * c**4 + np.maximum(u - 1.0, 0.0)


def _step_coverage(edges: np.ndarray, t: float, h: float) -> np.ndarray:
    """Mean of a (smooth) step at ``t`` over each texel [edges[i], edges[i+1]]."""
    a, b = edges[:-1], edges[1:]
    if h <= 0.0:
        centre = 0.5 * (a + b)
        return (centre >= t).astype(np.float64)
    if h < 1e-6 * float(b[0] - a[0]):  # the limit h -> 0: box-filtered hard step
        return np.clip((b - t) / (b - a), 0.0, 1.0)
    ua, ub = (a - (t - h)) / (2 * h), (b - (t - h)) / (2 * h)
    cover = (2 * h) * (_smoothstep_integral(ub) - _smoothstep_integral(ua)) / (b - a)
    cover[a >= t + h] = 1.0  # exactly flat outside the transition (no float noise)
    cover[b <= t - h] = 0.0
    return np.clip(cover, 0.0, 1.0)


def make_ramp(kind, *, width=256, bands=2, threshold=None, softness=0.0) -> np.ndarray:
    """A 1D toon ramp as a ``(width,)`` uint8 array, index 0 = unlit/dark end.

    Parameters
    ----------
    kind : {"diffuse", "specular", "edge"}
        Which ramp (see the module docstring).
    width : int
        Number of texels, 2..4096.
    bands : int
        Number of diffuse bands, 1..256 (ignored for specular and edge).
    threshold : float or list of float, optional
        Step position(s) in [0, 1]; defaults 0.5 (diffuse, 2 bands), evenly
        spaced (diffuse, more bands), 0.5 (specular), 0.3 (edge).
    softness : float
        0 = hard steps exactly; up to 1 = widest smooth transitions.

    Returns
    -------
    ndarray of uint8, shape (width,)

    Examples
    --------
    >>> make_ramp("diffuse", width=8).tolist()
    [128, 128, 128, 128, 255, 255, 255, 255]
    >>> make_ramp("diffuse", width=6, bands=3).tolist()
    [85, 85, 170, 170, 255, 255]
    >>> make_ramp("edge", width=10).tolist()
    [0, 0, 0, 255, 255, 255, 255, 255, 255, 255]
    >>> make_ramp("specular", width=8, threshold=0.8, softness=0.5).tolist()
    [0, 0, 0, 0, 0, 0, 153, 255]
    """
    p = ramp_params(kind, width=width, bands=bands, threshold=threshold, softness=softness)
    n = p["width"]
    edges = np.arange(n + 1, dtype=np.float64) / n
    thresholds = p["thresholds"]
    if kind == "diffuse":
        base, step = 1.0 / p["bands"], 1.0 / p["bands"]
    else:
        base, step = 0.0, 1.0
    bounds = [0.0, *thresholds, 1.0]
    value = np.full(n, base)
    for k, t in enumerate(thresholds):
        gap = min(t - bounds[k], bounds[k + 2] - t)
        value += step * _step_coverage(edges, t, p["softness"] * gap / 2.0)
    # round half up, robust to float noise (band values like 0.5 * 255 = 127.5 are exact halves)
    return np.clip(np.floor(value * 255.0 + 0.5 + 1e-7), 0, 255).astype(np.uint8)
