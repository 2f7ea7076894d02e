"""The calibration's "levels" curve: one monotone piecewise-linear tone curve with a parameter in [-1, 1].

Used by calibration (:mod:`.calibrate`, one parameter per tone) and by levelling (:mod:`.level`, a
parameter per pixel).
"""
from __future__ import annotations

import numpy as np

__all__ = ["levels_curve"]


def levels_curve(tile: np.ndarray, s) -> np.ndarray:
    """Apply the monotone piecewise-linear curve ``(f − max(s, 0)) / (1 − |s|)`` with parameter ``s`` in [-1, 1].

    ``s`` is one number, or an array of the tile's shape (a per-pixel curve, :mod:`.level`).

    Examples
    --------
    >>> import numpy as np
    >>> v = np.array([0.0, 0.25, 0.5, 1.0])
    >>> levels_curve(v, -0.5).tolist(), levels_curve(v, 0.5).tolist()
    ([0.0, 0.5, 1.0, 1.0], [0.0, 0.0, 0.0, 1.0])
    >>> levels_curve(v, np.array([-0.5, -0.5, 0.5, 0.5])).tolist()
    [0.0, 0.5, 0.0, 1.0]
    """
    s = np.clip(s, -0.999, 0.999)
    out = np.asarray(tile, dtype=np.float64) - np.maximum(s, 0.0)
    out /= 1.0 - np.abs(s)
    return np.clip(out, 0.0, 1.0, out=out)
