"""Scan borders and the largest clean square: what to crop from a deskewed scan.

A scan border is a region, touching the edge of the scan (or the rotation's fill corners), that is
farther from any ink than the drawing's own gaps ever are (a frame of blank paper), or farther from any
paper than its densest ink ever is (black where the scanner lid ended). "Ever" is read from the
image's own central part, so the thresholds follow the drawing: a sparse tone tolerates wider gaps.
Distances come from :func:`scipy.ndimage.distance_transform_edt`; the largest square that avoids the
border, the fill corners and any invalid pixel from :func:`scipy.ndimage.distance_transform_cdt`
(chessboard metric: the distance is the half side of the largest square centred on each pixel).
"""
from __future__ import annotations

import numpy as np

__all__ = ["border_mask", "largest_clean_square", "INK_LEVEL", "PAPER_LEVEL"]

INK_LEVEL = 0.3     #: darkness (after a light blur) above which a pixel counts as ink
PAPER_LEVEL = 0.7   #: darkness (after a light blur) below which a pixel counts as (some) paper


def _region_far_from(target: np.ndarray, central: np.ndarray, *, along: float = 0.5) -> np.ndarray:
    """Pixels within reach of an edge region lying farther from ``target`` than the centre ever does.

    Only regions that run along at least ``along`` of one image edge count (a frame or a lid strip
    does; a blank patch in a sparse drawing that merely touches the edge does not).
    """
    from scipy.ndimage import distance_transform_edt, label

    if not target.any():
        return np.zeros(target.shape, bool)
    dist = distance_transform_edt(~target)
    reach = float(np.percentile(dist[central], 99.5)) * 1.5 + 3.0
    far = dist > reach
    if not far.any():
        return np.zeros(target.shape, bool)
    labels, _ = label(far)
    keep = set()
    for edge in (labels[0], labels[-1], labels[:, 0], labels[:, -1]):
        ids, counts = np.unique(edge[edge > 0], return_counts=True)
        keep.update(int(i) for i, c in zip(ids, counts) if c >= along * edge.size)
    if not keep:
        return np.zeros(target.shape, bool)
    region = np.isin(labels, sorted(keep))
    return distance_transform_edt(~region) <= reach


def border_mask(image: np.ndarray, *, valid: np.ndarray | None = None) -> np.ndarray:
    """True on a scan's border: a blank paper frame or a black lid strip connected to the edge.

    Parameters
    ----------
    image : ndarray
        Flat-fielded float image, 1 = paper.
    valid : ndarray of bool, optional
        False where there is no image; such pixels are border too.

    Examples
    --------
    >>> import numpy as np
    >>> img = np.ones((80, 80)); img[10:70:4, 10:70] = 0.0       # strokes inside a 10-px paper frame
    >>> img[:, :4] = 0.0                                           # a black lid strip on the left
    >>> b = border_mask(img)
    >>> bool(b[40, 2]), bool(b[40, 6]), bool(b[5, 40]), bool(b[40, 40])
    (True, True, True, False)
    """
    from scipy.ndimage import gaussian_filter

    f = np.asarray(image, dtype=np.float64)
    valid = np.ones(f.shape, bool) if valid is None else np.asarray(valid, bool)
    k = int(np.ceil(max(f.shape) / 640))
    if k > 1:   # large scans: find the border on a k× smaller copy (block means), then scale the mask up
        h0, w0 = f.shape
        hk, wk = -(-h0 // k) * k, -(-w0 // k) * k
        big = np.pad(f, ((0, hk - h0), (0, wk - w0)), mode="edge")
        small = big.reshape(hk // k, k, wk // k, k).mean(axis=(1, 3))
        ok = np.pad(valid, ((0, hk - h0), (0, wk - w0)), mode="edge").reshape(hk // k, k, wk // k, k).all(axis=(1, 3))
        mask = border_mask(small, valid=ok)
        return np.repeat(np.repeat(mask, k, axis=0), k, axis=1)[:h0, :w0] | ~valid
    h, w = f.shape
    dark = 1.0 - gaussian_filter(f, 0.7, mode="nearest")
    ink, paper = (dark > INK_LEVEL) & valid, (dark < PAPER_LEVEL) & valid
    central = np.zeros(f.shape, bool)
    central[h // 4: h - h // 4, w // 4: w - w // 4] = True
    central &= valid
    lid = _region_far_from(paper, central)
    frame = _region_far_from(ink & ~lid, central)
    return (frame | lid) & valid | ~valid


def largest_clean_square(bad: np.ndarray) -> tuple[int, int, int]:
    """(top, left, side) of the largest axis-aligned square with no ``bad`` pixel (the most central one).

    Examples
    --------
    >>> import numpy as np
    >>> bad = np.zeros((10, 12), bool); bad[:, :3] = True
    >>> largest_clean_square(bad)
    (0, 3, 9)
    """
    from scipy.ndimage import distance_transform_cdt

    bad = np.asarray(bad, bool)
    h, w = bad.shape
    padded = np.pad(~bad, 1, constant_values=False)
    d = distance_transform_cdt(padded, metric="chessboard")[1:-1, 1:-1].astype(np.int64)
    best = int(d.max())
    if best <= 0:
        return 0, 0, 0
    # an odd square of side 2d-1 is centred on a pixel; an even one (2d) on a pixel corner: try both
    yy, xx = np.nonzero(d == best)
    centre = np.argmin((yy - (h - 1) / 2.0) ** 2 + (xx - (w - 1) / 2.0) ** 2)
    cy, cx = int(yy[centre]), int(xx[centre])
    side = 2 * best - 1
    top, left = cy - best + 1, cx - best + 1
    for dy, dx in ((0, 0), (-1, 0), (0, -1), (-1, -1)):
        t, l = top + dy, left + dx
        if t >= 0 and l >= 0 and t + side + 1 <= h and l + side + 1 <= w and \
                not bad[t:t + side + 1, l:l + side + 1].any():
            return t, l, side + 1
    return top, left, side
