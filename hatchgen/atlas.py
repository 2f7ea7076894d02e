"""Atlas: a tonal art map as plain numpy data (tones × mip levels) plus metadata.

This is the contract between ``hatchgen`` and everything downstream: the
renderer, ``hatchgen measure``, the import of hand-drawn sets and the file
formats all read and write this one structure.

Conventions: intensity is 8-bit, 255 = paper, 0 = ink; darkness = 1 − mean
intensity / 255. Tone 0 is the lightest (highlight/paper), tone T−1 the
darkest. Level 0 is full resolution; level l has side ``size >> l``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hatchgen.names import STYLES  # declared once, in hatchgen.names

__all__ = ["Atlas", "STYLES", "MIP_MODES", "level_count", "strip"]

MIP_MODES = ("strokes", "box", "none")


def level_count(size: int) -> int:
    """Number of levels of a full chain from ``size`` down to 1×1.

    Examples
    --------
    >>> level_count(256)
    9
    """
    return int(size).bit_length()


@dataclass(frozen=True, eq=False)
class Atlas:
    """Tones × levels of 8-bit grayscale tiles.

    Parameters
    ----------
    levels : tuple of ndarray
        ``levels[l]`` has shape ``(T, size >> l, size >> l)``, dtype uint8.
    style : str
        ``crosshatch``, ``stipple``, ``bricks``, or ``handdrawn`` for imports.
    targets : tuple of float
        Target darkness per tone, strictly increasing, in [0, 1].
    mips : str
        How levels 1.. were made: ``strokes``, ``box`` or ``none`` (level 0 only).
    seed : int
        Random seed the strokes were drawn with.
    name : str
        File stem used on export; defaults to the style.
    params : dict
        Everything else that determined the pixels (supersample, provenance, …),
        JSON-serializable.

    Examples
    --------
    >>> import numpy as np
    >>> tiles = np.full((2, 4, 4), 255, np.uint8); tiles[1, :, :2] = 0
    >>> a = Atlas(levels=(tiles,), style="crosshatch", targets=(0.0, 0.5), mips="none", seed=0)
    >>> a.tones, a.size, a.darkness().round(2).tolist()
    (2, 4, [[0.0], [0.5]])
    """

    levels: tuple
    style: str
    targets: tuple
    mips: str
    seed: int
    name: str = ""
    params: dict = field(default_factory=dict)

    def __post_init__(self):
        levels = tuple(np.ascontiguousarray(lv, dtype=np.uint8) for lv in self.levels)
        if not levels:
            raise ValueError("Atlas needs at least one level")
        t, h, w = levels[0].shape
        if h != w or h & (h - 1):
            raise ValueError(f"Atlas level 0 must be square with a power-of-two side, got {h}×{w}")
        for i, lv in enumerate(levels):
            side = max(h >> i, 1)
            if lv.shape != (t, side, side):
                raise ValueError(f"Atlas level {i} has shape {lv.shape}, expected {(t, side, side)}")
        if len(self.targets) != t:
            raise ValueError(f"Atlas has {t} tones but {len(self.targets)} targets")
        object.__setattr__(self, "levels", levels)
        object.__setattr__(self, "targets", tuple(float(x) for x in self.targets))
        if not self.name:
            object.__setattr__(self, "name", self.style)

    @property
    def tones(self) -> int:
        return self.levels[0].shape[0]

    @property
    def size(self) -> int:
        return self.levels[0].shape[1]

    @property
    def n_levels(self) -> int:
        return len(self.levels)

    def tile(self, tone: int, level: int = 0) -> np.ndarray:
        """The (side, side) uint8 tile of one tone at one level."""
        return self.levels[level][tone]

    def darkness(self) -> np.ndarray:
        """Measured darkness, shape (T, L), float64 (1 − mean intensity)."""
        return np.array(
            [[1.0 - float(lv[t].mean(dtype=np.float64)) / 255.0 for lv in self.levels] for t in range(self.tones)]
        )


def strip(atlas: Atlas, level: int = 0) -> np.ndarray:
    """The seed's layout: the T tiles of one level side by side, lightest left.

    Examples
    --------
    >>> import numpy as np
    >>> a = Atlas(levels=(np.zeros((5, 8, 8), np.uint8),), style="bricks", targets=(0, .2, .4, .6, .8), mips="none", seed=1)
    >>> strip(a).shape
    (8, 40)
    """
    lv = atlas.levels[level]
    return np.concatenate(list(lv), axis=1)
