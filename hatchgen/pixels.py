"""Pixel helpers shared by hatchgen and the renderer: block sums and means, and the one brightness.

Brightness is **Rec. 601 luma** of the stored values (Y' = 0.299 R + 0.587 G + 0.114 B, no transfer
function applied): the weights of Pillow's ``L`` conversion. Why this one:

- every grayscale image of the project is made with it: a colour scan read by ``hatchgen import`` gives
  the same tones as the same scan converted to ``L`` by Pillow, and the shipped hand-drawn sets
  (``pencil``, ``comic``) were imported with these weights, so a fresh import still reproduces them byte
  for byte;
- what is measured is ink on paper: the frames of the tone curve and of the flicker figure are gray (black
  ink, white paper) or nearly so (sepia ink, paper grain), where any luma gives the same value. Rec. 709
  (the weights of the sRGB primaries) would differ from it only on saturated colour, by at most 0.12.

Gray pixels (R = G = B) read exactly ``value / 255``: uint8 input is weighted with the integer weights
299, 587, 114 and divided once. The tone curve (:mod:`renderer.measure.tonecurve`), the flicker figure
(:mod:`renderer.measure.turntable`), atlas comparisons and ``hatchgen import`` all read brightness here.

Examples
--------
>>> import numpy as np
>>> brightness(np.array([[[255, 255, 255], [128, 128, 128], [255, 0, 0]]], np.uint8)).tolist()
[[1.0, 0.5019607843137255, 0.299]]
>>> block_mean(np.arange(16.0).reshape(4, 4), 2).tolist()
[[2.5, 4.5], [10.5, 12.5]]
"""
from __future__ import annotations

import numpy as np

__all__ = ["LUMA", "brightness", "block_sum", "block_mean"]

#: Rec. 601 luma weights (R, G, B), as Pillow's ``L`` conversion
LUMA = (0.299, 0.587, 0.114)
_LUMA_INT = np.array([299, 587, 114], np.int64)   # LUMA x 1000, exact


def brightness(image) -> np.ndarray:
    """Rec. 601 luma in [0, 1] of an (..., 3) RGB image; an (H, W) image is taken as luma already.

    uint8 input is scaled by 1/255 (integer weights, one division: gray pixels are exact);
    float input is taken as values in [0, 1].

    Examples
    --------
    >>> import numpy as np
    >>> brightness(np.array([[0, 51]], np.uint8)).tolist(), brightness(np.array([[[0.5, 0.5, 0.5]]])).round(9).tolist()
    ([[0.0, 0.2]], [[0.5]])
    """
    a = np.asarray(image)
    if a.ndim == 2:
        return a / 255.0 if a.dtype == np.uint8 else a.astype(np.float64)
    if a.dtype == np.uint8:
        return (a.astype(np.int64) @ _LUMA_INT) / 255_000.0
    return a.astype(np.float64) @ np.asarray(LUMA)


def block_sum(image, factor: int, *, axes=(0, 1), dtype=None) -> np.ndarray:
    """Sums over ``factor`` x ``factor`` blocks of the two ``axes`` (rows and columns beyond whole blocks dropped).

    Other axes (channels, a leading stack of tiles) are kept. ``dtype`` is the accumulator
    (``np.uint32`` gives exact sums of uint8 blocks).

    Examples
    --------
    >>> import numpy as np
    >>> block_sum(np.ones((2, 5, 5), np.uint8), 2, axes=(1, 2), dtype=np.uint32).tolist()
    [[[4, 4], [4, 4]], [[4, 4], [4, 4]]]
    """
    a = np.asarray(image)
    ay, ax = sorted(d % a.ndim for d in axes)
    f = int(factor)
    h, w = a.shape[ay] // f, a.shape[ax] // f
    crop = [slice(None)] * a.ndim
    crop[ay], crop[ax] = slice(0, h * f), slice(0, w * f)
    a = a[tuple(crop)]
    shape = a.shape[:ay] + (h, f) + a.shape[ay + 1:ax] + (w, f) + a.shape[ax + 1:]
    return a.reshape(shape).sum(axis=(ay + 1, ax + 2), dtype=dtype)


def block_mean(image, factor: int, *, axes=(0, 1)) -> np.ndarray:
    """Float64 means over ``factor`` x ``factor`` blocks of the two ``axes`` (see :func:`block_sum`)."""
    return block_sum(np.asarray(image, np.float64), factor, axes=axes) / float(int(factor) ** 2)
