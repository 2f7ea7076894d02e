"""The packed tone layout shared by the renderer and the engine exports.

Layer ``k`` of an RGBA8 texture holds tones ``3k .. 3k+3`` (neighbouring layers overlap by one tone;
missing tones at the end repeat the darkest), so the two tones adjacent to any tone position are in one
texel: one texture fetch per fragment blends them.
"""
from __future__ import annotations

import numpy as np

__all__ = ["packed_layer_count", "pack_tones"]


def packed_layer_count(tones: int) -> int:
    """RGBA layers needed so that every pair (t, t+1) shares a layer.

    Examples
    --------
    >>> [packed_layer_count(t) for t in (2, 4, 5, 7, 16)]
    [1, 1, 2, 2, 5]
    """
    return max(1, -(-(int(tones) - 1) // 3))


def pack_tones(level: np.ndarray) -> np.ndarray:
    """(T, h, w) uint8 tiles -> (layers, h, w, 4) uint8 with layer k channel c = tone min(3k + c, T - 1).

    Examples
    --------
    >>> tiles = np.arange(5, dtype=np.uint8)[:, None, None] * np.ones((1, 2, 2), np.uint8)
    >>> pack_tones(tiles)[:, 0, 0].tolist()
    [[0, 1, 2, 3], [3, 4, 4, 4]]
    """
    level = np.asarray(level, dtype=np.uint8)
    tones = level.shape[0]
    layers = packed_layer_count(tones)
    index = np.minimum(3 * np.arange(layers)[:, None] + np.arange(4)[None, :], tones - 1)  # (layers, 4)
    return np.ascontiguousarray(np.moveaxis(level[index], 1, -1))
