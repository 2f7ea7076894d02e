"""Flat-field: estimate the paper's brightness field of a scan and divide it out.

The paper is the brightest thing on a drawing, so its brightness is read where
paper shows: the image is cut into blocks and each block's high percentile
(of a lightly blurred copy, so noise and JPEG ringing do not lift it) is a
sample of paper brightness × illumination. A low-order polynomial surface is
fitted to the logarithm of those samples as an *upper envelope*: blocks far
below the surface are ink-dominated and lose their weight, blocks above it keep
theirs. A smooth falloff (linear, vignetting, a tilted page) is a low-order
surface, a drawing is not, so strokes do not leak into the field.

One paper per set: the level (paper grey) is the brightest paper level seen in
the set (in a dark tone paper hardly shows, its own level would read the gaps
between strokes), the shape (falloff) is each image's own.
"""
from __future__ import annotations

import numpy as np

__all__ = ["paper_field", "paper_share", "flatten_set", "FLAT_BELOW", "MIN_PAPER_SHARE"]

FLAT_BELOW = 0.025       #: a field whose relative variation and grey are both below this is left alone
MIN_PAPER_SHARE = 0.5    #: an image showing less paper than this takes the set's falloff shape


def _block_samples(image: np.ndarray, valid: np.ndarray, grid: int, percentile: float):
    """(centres y, centres x, samples, weights) of ``grid``×``grid`` blocks: the high percentile of each."""
    h, w = image.shape
    ys = np.linspace(0, h, grid + 1).astype(int)
    xs = np.linspace(0, w, grid + 1).astype(int)
    cy, cx, val, wt = [], [], [], []
    for i in range(grid):
        for j in range(grid):
            block = image[ys[i]:ys[i + 1], xs[j]:xs[j + 1]]
            ok = valid[ys[i]:ys[i + 1], xs[j]:xs[j + 1]]
            if ok.sum() < max(8, ok.size // 4):
                continue
            cy.append((ys[i] + ys[i + 1] - 1) / 2.0)
            cx.append((xs[j] + xs[j + 1] - 1) / 2.0)
            val.append(np.percentile(block[ok], percentile))
            wt.append(1.0)
    return np.array(cy), np.array(cx), np.array(val), np.array(wt)


def _design(y: np.ndarray, x: np.ndarray, degree: int, shape) -> np.ndarray:
    h, w = shape
    u = 2.0 * np.asarray(x, dtype=np.float64) / max(w - 1, 1) - 1.0
    v = 2.0 * np.asarray(y, dtype=np.float64) / max(h - 1, 1) - 1.0
    return np.stack([u ** a * v ** b for a in range(degree + 1) for b in range(degree + 1 - a)], axis=-1)


def paper_field(image: np.ndarray, *, valid: np.ndarray | None = None, grid: int = 8, percentile: float = 95.0,
                degree: int = 2, tolerance: float = 0.03, iterations: int = 8) -> np.ndarray:
    """The paper brightness field of a float image (1 = white paper), same shape.

    Parameters
    ----------
    image : ndarray
        2-D float image in [0, 1].
    valid : ndarray of bool, optional
        Pixels that may be paper (``False`` for a black scanner-lid border, say).
    grid : int
        Blocks per side.
    percentile : float
        Percentile of each block read as its paper brightness.
    degree : int
        Degree of the polynomial surface fitted to log brightness.
    tolerance : float
        Blocks more than this (relative) below the surface are taken as ink and lose weight.
    iterations : int
        Reweighting rounds of the upper-envelope fit.

    Examples
    --------
    >>> import numpy as np
    >>> y, x = np.mgrid[0:64, 0:64] / 63.0
    >>> paper = 0.8 * (1 - 0.2 * x)                      # grey paper, light falling off to the right
    >>> ink = np.ones((64, 64)); ink[::6] = 0.1          # strokes every 6 rows
    >>> field = paper_field(paper * ink)
    >>> bool(np.abs(field / paper - 1).max() < 0.02)
    True
    """
    from scipy.ndimage import gaussian_filter

    f = np.asarray(image, dtype=np.float64)
    valid = np.ones(f.shape, bool) if valid is None else np.asarray(valid, bool)
    smooth = gaussian_filter(f, 1.0, mode="nearest")
    grid = int(max(2, min(grid, min(f.shape) // 8)))
    cy, cx, val, wt = _block_samples(smooth, valid, grid, percentile)
    if val.size < 3 or not np.any(val > 1e-3):
        return np.full(f.shape, float(np.clip(np.percentile(smooth, percentile), 1e-3, 1.0)))
    degree = int(min(degree, 1 if val.size < 12 else degree))
    a = _design(cy, cx, degree, f.shape)
    logv = np.log(np.clip(val, 1e-3, None))
    coef = np.zeros(a.shape[1])
    wt = (val >= np.median(val)).astype(np.float64)      # start from the brighter half (paper, not lid or ink)
    for _ in range(iterations):
        sw = np.sqrt(wt)
        coef = np.linalg.lstsq(a * sw[:, None], logv * sw, rcond=None)[0]
        resid = logv - a @ coef
        wt = np.where(resid >= -tolerance, 1.0, np.exp(-((resid + tolerance) / tolerance) ** 2))
        wt = np.maximum(wt, 1e-6)
    # evaluated term by term as outer products of a column and a row (no full-size design matrix)
    h, w = f.shape
    u = 2.0 * np.arange(w) / max(w - 1, 1) - 1.0
    v = 2.0 * np.arange(h) / max(h - 1, 1) - 1.0
    terms = [(a_, b_) for a_ in range(degree + 1) for b_ in range(degree + 1 - a_)]
    field = np.exp(sum(c * np.outer(v ** b_, u ** a_) for c, (a_, b_) in zip(coef, terms)))
    # the surface cannot be brighter than the brightest block nor darker than the darkest trusted one
    trusted = val[wt > 0.5] if np.any(wt > 0.5) else val
    return np.clip(field, max(float(trusted.min()) * 0.9, 1e-3), float(val.max()) * 1.02)


def paper_share(image: np.ndarray, field: np.ndarray) -> float:
    """Share of pixels within 10 % of the paper field: how much paper an image shows.

    Examples
    --------
    >>> import numpy as np
    >>> img = np.ones((16, 16)); img[:4] = 0.0                 # a quarter ink, three quarters paper
    >>> round(paper_share(img, np.ones((16, 16))), 2)
    0.69
    """
    from scipy.ndimage import gaussian_filter

    smooth = gaussian_filter(np.asarray(image, dtype=np.float64), 1.0, mode="nearest")
    return float((smooth >= 0.9 * field).mean())


def flatten_set(images, *, valid=None, min_paper: float = MIN_PAPER_SHARE) -> tuple[list, dict]:
    """Divide each image by its paper field, with one paper level for the set; return (images, report).

    The level is the brightest paper of the set. The shape (falloff) is each image's own where it
    shows enough paper (``paper_share >= min_paper``); a dark tone, where the gaps between strokes are
    not paper, takes the mean shape of the images that do (weighted by their paper share), so a
    drawing that is denser on one side is not read as light falloff. A field that varies by less
    than ``FLAT_BELOW`` on paper already white leaves the image unchanged.

    Examples
    --------
    >>> import numpy as np
    >>> y, x = np.mgrid[0:64, 0:64] / 63.0
    >>> ink = np.ones((64, 64)); ink[::10] = 0.0                 # mostly paper: its own falloff shape
    >>> out, rep = flatten_set([0.85 * (1 - 0.15 * y) * ink, np.full((64, 64), 0.85)])
    >>> round(float(np.median(out[0])), 2), round(rep["paper_level"], 2), rep["flattened"]
    (1.0, 0.85, [True, True])
    """
    images = [np.asarray(im, dtype=np.float64) for im in images]
    valid = [None] * len(images) if valid is None else list(valid)
    fields = [paper_field(im, valid=v) for im, v in zip(images, valid)]
    levels = [float(np.percentile(fd, 99)) for fd in fields]
    level = max(levels)
    shares = [paper_share(im, fd) for im, fd in zip(images, fields)]
    shapes = [fd / float(np.percentile(fd, 99)) for fd in fields]
    own = [sh >= min_paper for sh in shares]
    same_size = len({im.shape for im in images}) == 1
    if not any(own):                                  # no image is mostly paper: trust the one that shows most
        own = [i == int(np.argmax(shares)) for i in range(len(images))]
    if same_size and not all(own):
        wts = np.array([sh for sh, o in zip(shares, own) if o])
        logs = np.stack([np.log(s) for s, o in zip(shapes, own) if o])
        common = np.exp(np.tensordot(wts / wts.sum(), logs, axes=1))
        common /= float(np.percentile(common, 99))
        shapes = [s if o else common for s, o in zip(shapes, own)]
    out, flattened, falloff = [], [], []
    for im, shape in zip(images, shapes):
        variation = float(shape.max() - shape.min())
        falloff.append(round(variation, 4))
        if variation < FLAT_BELOW and abs(level - 1.0) < FLAT_BELOW:
            out.append(im)
            flattened.append(False)
            continue
        out.append(np.clip(im / (shape * level), 0.0, 1.0))
        flattened.append(True)
    report = {"paper_level": round(level, 4), "falloff": falloff, "flattened": flattened,
              "own_shape": [bool(o) for o in own], "paper_share": [round(x, 3) for x in shares],
              "method": "block 95th percentile, quadratic upper-envelope fit of log brightness"}
    return out, report
