"""Mip strategies for tone atlases: ``none``, ``box`` (area filter) and ``strokes``.

``box`` is here; ``strokes`` re-renders the stroke set at each level's
resolution and lives with the stroke renderer (:mod:`hatchgen.tam`).
"""
from __future__ import annotations

import numpy as np

from hatchgen.pixels import block_mean

__all__ = ["box_chain", "box_halve"]


def box_halve(tiles: np.ndarray) -> np.ndarray:
    """Halve (T, n, n) tiles by 2×2 area averaging (float64 accumulate, rounded).

    Examples
    --------
    >>> import numpy as np
    >>> box_halve(np.array([[[0, 255], [255, 255]]], np.uint8)).tolist()
    [[[191]]]
    """
    t, n, _ = tiles.shape
    if n == 1:
        return tiles.copy()
    acc = block_mean(tiles, 2, axes=(1, 2))
    return np.clip(np.rint(acc), 0, 255).astype(np.uint8)


def box_chain(level0: np.ndarray) -> tuple:
    """Area-filtered mip chain of (T, n, n) uint8 tiles, level 0 first, down to 1×1.

    Each level is averaged from level 0 directly (not from the previous rounded
    level), so rounding error does not accumulate down the chain.

    Examples
    --------
    >>> import numpy as np
    >>> chain = box_chain(np.zeros((3, 8, 8), np.uint8))
    >>> [lv.shape for lv in chain]
    [(3, 8, 8), (3, 4, 4), (3, 2, 2), (3, 1, 1)]
    """
    level0 = np.asarray(level0, dtype=np.uint8)
    t, n, _ = level0.shape
    out = [level0]
    # exact integer block sums, each level summed from the previous level's sums: O(n^2) in total
    sums = level0.astype(np.uint32)  # 255 * 4096^2 < 2^32
    count = 1
    while sums.shape[1] > 1:
        sums = sums[:, 0::2, 0::2] + sums[:, 1::2, 0::2] + sums[:, 0::2, 1::2] + sums[:, 1::2, 1::2]
        count *= 4
        out.append(np.clip(np.rint(sums / count), 0, 255).astype(np.uint8))
    return tuple(out)
