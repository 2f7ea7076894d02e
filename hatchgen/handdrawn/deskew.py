"""Deskew: the dominant stroke orientation of a tone set, and the rotation that puts it on the tile axes.

Orientation comes from the structure tensor (as :func:`skimage.feature.structure_tensor`) of each image,
smoothed first (σ = 2 px: dotted or halftone strokes merge into lines, noise and the 8×8 JPEG block
grid fade). Each pixel's anisotropic energy (``λ1 − λ2``), weighted by the ink around it (JPEG blocks
and noise on bare paper would vote for the scan's own axes), votes for its orientation on a circle of
*four times* the angle: strokes along 0° and 90° (cross-hatching) then vote alike, and the mean vector
gives the skew modulo 90°. A second vote on *twice* the angle gives the dominant stroke direction
modulo 180° (used with an explicit ``angle``).

A projection-profile refinement (the angle at which row and column sums of darkness are sharpest) was
tried and dropped: on JPEG scans the 8×8 block grid pulls it onto the scan's axes (a 0.8° skew read as 0).
"""
from __future__ import annotations

import numpy as np

__all__ = ["stroke_orientation", "set_orientation", "skew_rotation", "rotate_image", "MIN_SHIFT_PX"]

MIN_SHIFT_PX = 1.0   #: a rotation that moves no point of the tile by this many pixels is skipped


def _votes(image: np.ndarray, valid: np.ndarray | None, sigma: float):
    """Sums of the 2θ and 4θ orientation votes of one image: (c2, s2, c4, s4, energy)."""
    from scipy.ndimage import gaussian_filter

    f = np.asarray(image, dtype=np.float64)
    smooth = gaussian_filter(f, sigma, mode="nearest")
    # the structure tensor (as skimage.feature.structure_tensor, without importing scipy.stats)
    gy, gx = np.gradient(smooth)
    axx, axy, ayy = (gaussian_filter(g, 2.0 * sigma, mode="nearest") for g in (gx * gx, gx * gy, gy * gy))
    a, b = axx - ayy, 2.0 * axy            # doubled-angle gradient vector (cos 2φ, sin 2φ) × (λ1 − λ2)
    m = np.hypot(a, b)
    if valid is not None:
        m = np.where(valid, m, 0.0)
    safe = np.maximum(m, 1e-30)
    c4, s4 = (a * a - b * b) / safe, 2.0 * a * b / safe
    mask = 1.0 if valid is None else valid
    edge = max(2, int(4 * sigma))         # image borders give spurious axis-aligned gradients
    keep = np.zeros(f.shape)
    keep[edge:-edge, edge:-edge] = 1.0
    # votes where there is ink: JPEG blocks and noise on bare paper vote for the scan's own axes
    ink = np.clip(1.0 - gaussian_filter(smooth, 2.0 * sigma, mode="nearest"), 0.0, 1.0)
    w = keep * mask * ink
    return (float((a * w).sum()), float((b * w).sum()), float((c4 * w).sum()), float((s4 * w).sum()),
            float((m * w).sum()))


def stroke_orientation(images, *, valid=None, sigma: float = 2.0) -> dict:
    """Dominant stroke orientation of a set of images (degrees, counter-clockwise from the x axis).

    Returns ``{"skew": s, "direction": d, "coherence": c}``: ``s`` in (−45, 45] is the stroke
    orientation modulo 90° (0 = strokes on the tile axes), ``d`` in (−90, 90] the dominant stroke
    direction modulo 180°, ``c`` in [0, 1] how strongly the votes agree on ``s``.

    Examples
    --------
    >>> import numpy as np
    >>> from skimage.transform import rotate
    >>> img = np.ones((256, 256)); img[::8] = 0.0; img[1::8] = 0.0     # 2-px horizontal strokes
    >>> o = stroke_orientation([rotate(img, 2.0, order=1, mode="reflect")])
    >>> round(o["skew"]), round(o["direction"])
    (2, 2)
    """
    images = [np.asarray(im, dtype=np.float64) for im in images]
    valid = [None] * len(images) if valid is None else list(valid)
    c2 = s2 = c4 = s4 = energy = 0.0
    for im, v in zip(images, valid):
        a, b, c, d, e = _votes(im, v, sigma)
        c2, s2, c4, s4, energy = c2 + a, s2 + b, c4 + c, s4 + d, energy + e
    if energy <= 0:
        return {"skew": 0.0, "direction": 0.0, "coherence": 0.0}
    # gradient orientation φ; strokes run across the gradient (φ + 90°), so 4(φ+90) ≡ 4φ and 2(φ+90) = 2φ + 180
    skew = float(np.degrees(np.arctan2(s4, c4)) / 4.0)
    direction = float(np.degrees(np.arctan2(-s2, -c2)) / 2.0)
    coherence = float(np.hypot(c4, s4) / energy)
    # image rows grow downwards: a counter-clockwise angle on screen is a negative one in (x, y=row)
    skew, direction = -skew, -direction
    direction = skew + 90.0 * np.round((direction - skew) / 90.0)
    direction = float((direction + 90.0) % 180.0 - 90.0)
    return {"skew": round(float(skew), 4), "direction": round(direction, 4), "coherence": round(coherence, 4)}


def set_orientation(images, *, valid=None, passes: int = 2) -> dict:
    """:func:`stroke_orientation` of a set, re-measured on copies turned back by the estimate.

    The pixel grid pulls the structure tensor's reading a few per cent towards the axes (staircase
    edges of a slanted stroke vote for 0°); measured again on a copy rotated by the first estimate,
    the residual is small and so is its pull. Copies are at most 512² (order-1 rotation, mask eroded
    by the fill corners).

    Examples
    --------
    >>> import numpy as np
    >>> from skimage.transform import rotate
    >>> img = np.ones((256, 256)); img[::8] = 0.0; img[1::8] = 0.0     # 2-px horizontal strokes
    >>> round(set_orientation([rotate(img, 2.0, order=1, mode="reflect")])["skew"], 1)
    2.0
    """
    from skimage.transform import rescale, rotate

    images = [np.asarray(im, dtype=np.float64) for im in images]
    valid = [None] * len(images) if valid is None else list(valid)
    small = []
    for im, v in zip(images, valid):
        k = max(1, int(np.ceil(max(im.shape) / 512)))
        v = np.ones(im.shape, bool) if v is None else np.asarray(v, bool)
        small.append((im if k == 1 else rescale(im, 1.0 / k, anti_aliasing=True, order=1),
                      v if k == 1 else rescale(v.astype(float), 1.0 / k, order=0) > 0.5))
    first = stroke_orientation([a for a, _ in small], valid=[b for _, b in small])
    total = dict(first)
    for _ in range(max(0, passes - 1)):
        turn = -total["skew"]
        rotated = [(rotate(a, turn, order=1, mode="reflect"),
                    rotate(b.astype(float), turn, order=0, mode="constant", cval=0.0) > 0.5) for a, b in small]
        again = stroke_orientation([a for a, _ in rotated], valid=[b for _, b in rotated])
        total["skew"] = round(total["skew"] + again["skew"], 4)
        total["direction"] = round(float((total["direction"] + again["skew"] + 90.0) % 180.0 - 90.0), 4)
    return total


def skew_rotation(orientation: dict, *, side: int, angle: float | None = None) -> float:
    """Rotation in degrees (counter-clockwise) that puts the strokes on the tile axes, or on ``angle``.

    Without ``angle`` the strokes go to the nearest multiple of 45° (the axes or the diagonals: both
    wrap on a square tile). A rotation that moves no point of a ``side``-pixel tile by
    ``MIN_SHIFT_PX`` is 0 (nothing to correct).

    Examples
    --------
    >>> skew_rotation({"skew": 2.0, "direction": 2.0}, side=256)
    -2.0
    >>> skew_rotation({"skew": 0.1, "direction": 0.1}, side=256)
    0.0
    >>> skew_rotation({"skew": 1.0, "direction": 1.0}, side=256, angle=30.0)
    29.0
    """
    if angle is not None:
        rot = float(angle) - orientation["direction"]
        rot = (rot + 90.0) % 180.0 - 90.0
    else:
        s = orientation["skew"]
        rot = 45.0 * np.round(s / 45.0) - s
    if abs(np.tan(np.radians(rot))) * side / 2.0 < MIN_SHIFT_PX:
        return 0.0
    return round(float(rot), 4)


def rotate_image(image: np.ndarray, angle: float, *, valid: np.ndarray | None = None):
    """Rotate about the centre by ``angle`` degrees (counter-clockwise); return (image, valid mask).

    The mask is False in the fill corners (and wherever ``valid`` was False).

    Examples
    --------
    >>> import numpy as np
    >>> img, ok = rotate_image(np.ones((20, 20)), 10.0)
    >>> bool(ok[10, 10]), bool(ok[0, 0])
    (True, False)
    """
    from skimage.transform import rotate

    f = np.asarray(image, dtype=np.float64)
    v = np.ones(f.shape) if valid is None else np.asarray(valid, dtype=np.float64)
    out = rotate(f, angle, resize=False, order=3, mode="edge")
    ok = rotate(v, angle, resize=False, order=1, mode="constant", cval=0.0) > 0.999
    return np.clip(out, 0.0, 1.0), ok
