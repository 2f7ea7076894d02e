"""Deskew: the dominant stroke orientation of a tone set, and the rotation that puts it on the tile axes.

Orientation comes from the structure tensor (:func:`skimage.feature.structure_tensor`) of each image,
smoothed first so noise and the 8×8 JPEG block grid do not vote. Each pixel's anisotropic energy
(``λ1 − λ2``) votes for its orientation on a circle of *four times* the angle: strokes along 0° and 90°
(cross-hatching) then vote alike, and the mean vector gives the skew modulo 90°. A second vote on
*twice* the angle gives the dominant stroke direction modulo 180° (used with an explicit ``angle``).

The estimate is refined by projection profiles: the page is turned by candidate angles around the
estimate and the one where the row and column sums of darkness are sharpest (highest variance, i.e.
strokes fall into rows or columns) wins, to a few hundredths of a degree.
"""
from __future__ import annotations

import numpy as np

__all__ = ["stroke_orientation", "skew_rotation", "rotate_image", "MIN_SHIFT_PX"]

MIN_SHIFT_PX = 1.0   #: a rotation that moves no point of the tile by this many pixels is skipped


def _votes(image: np.ndarray, valid: np.ndarray | None, sigma: float):
    """Sums of the 2θ and 4θ orientation votes of one image: (c2, s2, c4, s4, energy)."""
    from scipy.ndimage import gaussian_filter
    from skimage.feature import structure_tensor

    f = np.asarray(image, dtype=np.float64)
    arr = structure_tensor(gaussian_filter(f, sigma, mode="nearest"), sigma=2.0 * sigma, order="xy")
    axx, axy, ayy = arr[0], arr[1], arr[2]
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
    w = keep * mask
    return (float((a * w).sum()), float((b * w).sum()), float((c4 * w).sum()), float((s4 * w).sum()),
            float((m * w).sum()))


def _profile_sharpness(image, valid, angle):
    """Variance of row plus column means of darkness after turning the pixel grid by ``angle`` degrees.

    Pixels are split linearly between the two nearest bins (no aliasing of thin strokes on the bin grid).
    """
    dark = 1.0 - np.asarray(image, dtype=np.float64)
    h, w = dark.shape
    yy, xx = np.mgrid[0:h, 0:w]
    cy, cx = (h - 1) / 2.0, (w - 1) / 2.0
    inside = (yy - cy) ** 2 + (xx - cx) ** 2 <= (0.5 * min(h, w) - 2) ** 2
    if valid is not None:
        inside &= valid
    t = np.radians(angle)
    yr = (xx - cx) * np.sin(t) + (yy - cy) * np.cos(t)
    xr = (xx - cx) * np.cos(t) - (yy - cy) * np.sin(t)
    d = dark[inside]
    total = 0.0
    for coord in (yr, xr):
        pos = coord[inside] - coord[inside].min()
        i0 = np.floor(pos).astype(np.int64)
        frac = pos - i0
        n = int(i0.max()) + 2
        sums = np.bincount(i0, d * (1 - frac), n) + np.bincount(i0 + 1, d * frac, n)
        count = np.bincount(i0, 1 - frac, n) + np.bincount(i0 + 1, frac, n)
        ok = count > 0.5 * count.max()
        total += float(np.var(sums[ok] / count[ok]))
    return total


def stroke_orientation(images, *, valid=None, sigma: float = 1.0, refine: bool = True) -> dict:
    """Dominant stroke orientation of a set of images (degrees, counter-clockwise from the x axis).

    Returns ``{"skew": s, "direction": d, "coherence": c}``: ``s`` in (−45, 45] is the stroke
    orientation modulo 90° (0 = strokes on the tile axes), ``d`` in (−90, 90] the dominant stroke
    direction modulo 180°, ``c`` in [0, 1] how strongly the votes agree on ``s``.

    Examples
    --------
    >>> import numpy as np
    >>> from skimage.transform import rotate
    >>> img = np.ones((128, 128)); img[::6] = 0.0                    # horizontal strokes
    >>> o = stroke_orientation([rotate(img, 2.0, order=1, mode="edge")])
    >>> round(o["skew"], 1), round(o["direction"], 1)
    (2.0, 2.0)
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
    if refine and coherence > 0.02:
        skew = _refine(images, valid, skew)
    direction = skew + 90.0 * np.round((direction - skew) / 90.0)
    direction = float((direction + 90.0) % 180.0 - 90.0)
    return {"skew": round(float(skew), 4), "direction": round(direction, 4), "coherence": round(coherence, 4)}


def _refine(images, valid, skew, *, span: float = 1.0, steps: int = 3):
    """Golden-free grid refinement of the skew by projection-profile sharpness (on ≤ 512² copies)."""
    from skimage.transform import rescale

    small = []
    for im, v in zip(images, valid):
        k = max(1, int(np.ceil(max(im.shape) / 512)))
        small.append((im if k == 1 else rescale(im, 1.0 / k, anti_aliasing=True, order=1),
                      v if (v is None or k == 1) else rescale(v.astype(float), 1.0 / k, order=0) > 0.5))
    best, step = skew, span / 4
    for _ in range(steps):
        cands = best + step * np.arange(-4, 5)
        scores = [sum(_profile_sharpness(im, v, c) for im, v in small) for c in cands]
        best = float(cands[int(np.argmax(scores))])
        step /= 4
    return best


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
