"""Stroke scale and stroke-orientation seams measured on rendered frames (numpy + scipy, no GL).

Inputs are a rendered frame's brightness (H, W) in [0, 1], the object mask and,
where named, G-buffer planes (``lighting``, ``normal``, ``position``) of the
same view (:meth:`renderer.gpu.pipeline.Renderer.gbuffer`).

Definitions
-----------
region
    Object pixels at least ``margin`` pixels inside the silhouette whose
    G-buffer lighting lies in ``band`` (mid tones: the same tones are compared
    on every mesh, whatever its shape does to the lighting).
stroke width
    Ink is brightness < 0.5. Per 16 x 16 tile inside the region, the ink area
    divided by the length of the ink's skeleton (the mean width across a
    stroke, whatever its orientation); the median over the tiles.
ink-run period
    The same on the paper (the gap between strokes), added to the stroke
    width: the distance from one stroke to the next.
orientation
    The structure tensor ``J = G_rho * (grad I grad I^T)`` (gradients of a
    Gaussian of sigma 1 px); the stroke orientation is its minor eigenvector,
    written as the doubled-angle unit vector, and its coherence
    ``((l1 - l2) / (l1 + l2))``.
seam share
    A pixel is a seam pixel when the orientations at ``d`` = 2 rho pixels on
    either side of it (horizontally or vertically) differ by more than
    ``jump_degrees`` (30), both sides being coherent (``>= min_coherence``),
    and all three points farther than ``d + 2 rho`` from the background, an
    inner occlusion, a crease or a grazing view (:func:`discontinuities`).
    The seam share is the fraction of eligible pixels that are seam pixels:
    stroke orientation jumping inside the object, away from silhouettes and
    creases.

Examples
--------
Vertical strokes 2 px wide every 8 px: width 2, period 8, no seam.

>>> img = np.ones((64, 64)); img[:, 3::8] = 0; img[:, 4::8] = 0
>>> mask = np.ones((64, 64), bool); light = np.full((64, 64), 0.5)
>>> s = stroke_scale(img, mask, light, margin=4)
>>> s["width"], s["period"]
(2.0, 8.0)
>>> round(seam_share(img, mask, lighting=light)["seam_share"], 3)
0.0
"""
from __future__ import annotations

import numpy as np

__all__ = ["region_mask", "stroke_scale", "orientation_field", "discontinuities", "seam_share", "orientation_difference"]


def region_mask(mask, lighting=None, *, margin=6, band=(0.0, 1.0)):
    """Object pixels ``margin`` px inside the silhouette whose lighting lies in ``band``."""
    from scipy import ndimage

    region = ndimage.binary_erosion(np.asarray(mask, bool), iterations=int(margin)) if margin else np.asarray(mask, bool)
    if lighting is not None:
        light = np.asarray(lighting, np.float64)
        region &= (light >= band[0]) & (light <= band[1])
    return region


def _block_widths(binary, region, block):
    """Per ``block`` x ``block`` tile: area of ``binary`` / length of its skeleton (the mean width there)."""
    from skimage.morphology import skeletonize

    skeleton = skeletonize(binary)
    h, w = binary.shape
    hb, wb = h // block, w // block

    def tiles(a):
        return a[:hb * block, :wb * block].reshape(hb, block, wb, block).sum(axis=(1, 3))

    inside = tiles(region) == block * block
    area, length = tiles(binary & region), tiles(skeleton & region)
    keep = inside & (length >= block // 2)
    return area[keep] / length[keep]


def stroke_scale(brightness, mask, lighting, *, margin=6, band=(0.3, 0.7), block=16) -> dict:
    """Median stroke width and ink-run period in pixels (definitions in the module docstring).

    Widths are measured per ``block`` x ``block`` tile lying wholly in the region, as the ink area
    divided by the length of the ink skeleton (the mean width across a stroke, whatever its orientation
    and pixel parity); gaps likewise on the paper; medians over the tiles.
    Returns ``width``, ``gap``, ``period`` (floats, ``nan`` without strokes), ``tiles`` and ``pixels``.
    """
    b = np.asarray(brightness, np.float64)
    m = np.asarray(mask, bool)
    region = region_mask(m, lighting, margin=margin, band=band)
    widths = _block_widths((b < 0.5) & m, region, block)
    gaps = _block_widths((b >= 0.5) & m, region, block)
    width = float(np.median(widths)) if widths.size else float("nan")
    gap = float(np.median(gaps)) if gaps.size else float("nan")
    return {"width": width, "gap": gap, "period": width + gap, "tiles": int(min(widths.size, gaps.size)),
            "pixels": int(region.sum())}


def orientation_field(brightness, *, rho=4.0):
    """Stroke orientation as a doubled-angle unit vector (H, W, 2) and its coherence (H, W) in [0, 1].

    Examples
    --------
    Vertical stripes: the strokes run vertically (angle 90 degrees, doubled 180: (-1, 0)).

    >>> img = np.ones((32, 32)); img[:, ::6] = 0
    >>> v, c = orientation_field(img)
    >>> float(v[16, 16, 0].round(3)), bool(c[16, 16] > 0.9)
    (-1.0, True)
    """
    from scipy import ndimage

    b = np.asarray(brightness, np.float64)
    gx = ndimage.gaussian_filter(b, 1.0, order=(0, 1))
    gy = ndimage.gaussian_filter(b, 1.0, order=(1, 0))
    jxx = ndimage.gaussian_filter(gx * gx, rho)
    jyy = ndimage.gaussian_filter(gy * gy, rho)
    jxy = ndimage.gaussian_filter(gx * gy, rho)
    # the gradient's doubled angle; strokes run perpendicular to it: negate
    c2, s2 = -(jxx - jyy), -2.0 * jxy
    norm = np.hypot(c2, s2)
    coherence = norm / np.maximum(jxx + jyy, 1e-12)
    unit = np.stack([c2, s2], -1) / np.maximum(norm, 1e-12)[..., None]
    return unit, np.clip(coherence, 0.0, 1.0)


def _shift(a, dy, dx):
    """``a`` sampled at (y + dy, x + dx), edges padded with the nearest value."""
    h, w = a.shape[:2]
    ys = np.clip(np.arange(h) + dy, 0, h - 1)
    xs = np.clip(np.arange(w) + dx, 0, w - 1)
    return a[ys][:, xs]


def discontinuities(mask, *, normal=None, position=None, eye=None, crease_degrees=20.0, occlusion=4.0,
                    grazing=0.35):
    """Pixels at a silhouette, an inner occlusion, a crease or grazing view (the edge ramp's ink band).

    Occlusion: the position step to a 4-neighbour exceeds ``occlusion`` times the median step;
    crease: neighbouring normals differ by more than ``crease_degrees``; grazing: N.V < ``grazing``.
    """
    from scipy import ndimage

    m = np.asarray(mask, bool)
    edge = m & ~ndimage.binary_erosion(m)
    if position is not None:
        p = np.asarray(position, np.float64)
        steps = [np.linalg.norm(_shift(p, dy, dx) - p, axis=-1) for dy, dx in ((0, 1), (1, 0))]
        both = m & _shift(m, 0, 1) & _shift(m, 1, 0)
        typical = np.median(np.concatenate([st[both] for st in steps])) if both.any() else 0.0
        for st in steps:
            edge |= both & (st > occlusion * max(typical, 1e-12))
    if normal is not None:
        n = np.asarray(normal, np.float64)
        limit = np.cos(np.radians(crease_degrees))
        for dy, dx in ((0, 1), (1, 0)):
            edge |= m & _shift(m, dy, dx) & (np.einsum("ijk,ijk->ij", n, _shift(n, dy, dx)) < limit)
        if position is not None and eye is not None:
            view = np.asarray(eye, np.float64)[None, None, :] - np.asarray(position, np.float64)
            view /= np.maximum(np.linalg.norm(view, axis=-1, keepdims=True), 1e-12)
            edge |= m & (np.abs(np.einsum("ijk,ijk->ij", n, view)) < grazing)
    return edge


def seam_share(brightness, mask, *, lighting=None, normal=None, position=None, eye=None, rho=4.0, distance=None,
               jump_degrees=30.0, min_coherence=0.3) -> dict:
    """Share of eligible object pixels where the stroke orientation jumps (see the module docstring).

    Pixels within ``distance + 2 rho`` of a :func:`discontinuities` pixel or of the background are not
    eligible (the structure tensor there sees the silhouette, the occlusion or the crease).
    Returns ``seam_share``, ``eligible`` (pixel count), ``seam_pixels`` and the ``seam`` map (H, W) bool.
    """
    from scipy import ndimage

    unit, coherence = orientation_field(brightness, rho=rho)
    d = int(round(2 * rho)) if distance is None else int(distance)
    m = np.asarray(mask, bool)
    edges = discontinuities(m, normal=normal, position=position, eye=eye)
    keep_out = int(d + 2 * rho)
    region = m & ~ndimage.binary_dilation(edges | ~m, iterations=keep_out)
    if lighting is not None:
        region &= np.asarray(lighting, np.float64) >= 0.02      # unlit: the darkest tone, cross-hatched
    cos_jump = np.cos(np.radians(2.0 * jump_degrees))
    seam = np.zeros(region.shape, bool)
    eligible = np.zeros(region.shape, bool)
    for dy, dx in ((0, d), (d, 0)):
        ok = region & _shift(region, -dy, -dx) & _shift(region, dy, dx)
        ok &= (_shift(coherence, -dy, -dx) >= min_coherence) & (_shift(coherence, dy, dx) >= min_coherence)
        jump = np.einsum("ijk,ijk->ij", _shift(unit, -dy, -dx), _shift(unit, dy, dx)) < cos_jump
        eligible |= ok
        seam |= ok & jump
    n = int(eligible.sum())
    return {"seam_share": float(seam.sum() / n) if n else float("nan"), "eligible": n,
            "seam_pixels": int(seam.sum()), "seam": seam}


def orientation_difference(brightness_a, brightness_b, mask, *, rho=4.0, margin=6, min_coherence=0.3) -> float:
    """Median angle in degrees between the stroke orientations of two frames of the same view (coherent pixels).

    Examples
    --------
    >>> a = np.ones((48, 48)); a[:, ::6] = 0
    >>> round(orientation_difference(a, a.T, np.ones((48, 48), bool)), 1)
    90.0
    """
    ua, ca = orientation_field(brightness_a, rho=rho)
    ub, cb = orientation_field(brightness_b, rho=rho)
    region = region_mask(mask, margin=margin) & (ca >= min_coherence) & (cb >= min_coherence)
    if not region.any():
        return float("nan")
    cos2 = np.clip(np.einsum("ijk,ijk->ij", ua, ub)[region], -1.0, 1.0)
    return float(np.degrees(0.5 * np.median(np.arccos(cos2))))
