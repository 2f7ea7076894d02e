"""Cross-hatching: near-parallel pen strokes, further directions for darker tones.

Each direction family is a periodic lattice of hatch lines ``p x + q y = c``
(integer ``p, q``, so the family wraps seamlessly on the tile), with short
strokes laid along each line with random lengths and gaps. Lines are added in
bit-reversal order (each new line halves the largest gap), so every prefix is
evenly spaced hatching. Strokes carry jitter (offset, angle), slight curvature,
taper and width variation. Families come in this order: ``/`` (45°), ``\\``,
horizontal, vertical; each starts once the previous one alone has reached a
nominal coverage (:func:`hatchgen.styles.schedule`), then all grow together.
"""
from __future__ import annotations

import numpy as np

from hatchgen.strokes import Strokes
from hatchgen.styles import lattice_rank, line_strokes, schedule

__all__ = ["strokes", "FAMILIES", "WIDTH", "LENGTH"]

# (p, q) normal of each family, nominal coverage where the next family starts.
FAMILIES = (((1, 1), 0.30), ((1, -1), 0.28), ((0, 1), 0.20), ((1, 0), 0.20))
LINE_BITS = 8  # 256 lattice lines per family
WIDTH = 0.0036  # tile units: 1.8 px at 512
LENGTH = 0.16  # mean stroke length, tile units


def family(rng: np.random.Generator, normal, *, bits: int = LINE_BITS, width: float = WIDTH,
           length: float = LENGTH) -> Strokes:
    """The strokes of one direction family, in priority order.

    Examples
    --------
    >>> import numpy as np
    >>> f = family(np.random.default_rng(0), (0, 1), bits=3)
    >>> len(f), bool(np.allclose(f.points[:, :, 1].std(axis=1), 0, atol=0.01))
    (40, True)
    """
    p, q = normal
    nn = float(np.hypot(p, q))
    nhat = np.array([p, q]) / nn
    d = np.array([-q, p]) / nn
    lines = 1 << bits
    per_line = max(1, int(round(nn / (length * 1.25))))
    j = np.repeat(np.arange(lines), per_line)
    spacing = 1.0 / (lines * nn)
    # Lengths and gaps along each closed line, scaled to fill it exactly.
    lens = length * rng.uniform(0.6, 1.4, (lines, per_line))
    gaps = length * rng.uniform(0.08, 0.45, (lines, per_line))
    scale = nn / (lens + gaps).sum(axis=1, keepdims=True)
    lens, gaps = lens * scale, gaps * scale
    start = rng.uniform(0, nn, (lines, 1)) + np.cumsum(lens + gaps, axis=1) - (lens + gaps)
    s = (start + 0.5 * lens).ravel()
    offset = (j + rng.normal(0, 0.2, j.size)) * spacing
    centers = offset[:, None] * nhat[None] + s[:, None] * d[None]
    angle = np.arctan2(d[1], d[0]) + np.deg2rad(rng.normal(0, 0.8, j.size))
    directions = np.stack([np.cos(angle), np.sin(angle)], axis=1)
    lens = lens.ravel()
    out = line_strokes(
        centers, directions, lens, width * rng.uniform(0.75, 1.25, j.size),
        bow=lens * rng.normal(0, 0.018, j.size), taper=0.55,
    )
    # Line by line in bit-reversal order; a line's strokes spread over about three lines' turns.
    key = lattice_rank(j, bits) + rng.uniform(0, 3, j.size)
    return out[np.argsort(key, kind="stable")]


def strokes(rng: np.random.Generator) -> Strokes:
    """All cross-hatching strokes in priority order.

    Examples
    --------
    >>> import numpy as np
    >>> s = strokes(np.random.default_rng(0))
    >>> len(s), bool(s.nominal_area().sum() > 2)
    (6144, True)
    """
    pools = [family(rng, n) for n, _ in FAMILIES]
    return schedule(pools, [th for _, th in FAMILIES])

