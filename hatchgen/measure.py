"""Tone measurements of an atlas: what ``hatchgen measure`` prints and tests assert.

Definitions (intensity ``i`` in 0..255, 255 = paper; darkness = 1 − mean(i)/255;
``d[t, l]`` = darkness of tone ``t`` at level ``l``; T tones, L levels):

darkness
    ``d``, a T×L table.
monotonicity_margin
    ``min over l, t of d[t+1, l] − d[t, l]``: the smallest darkness step between
    adjacent tones over all levels (``None`` for a single tone).
monotone
    ``margin > 0``: darkness strictly increases with tone at every level.
mip_drift
    ``max over t, l of |d[t, l] − d[t, 0]|``; ``mip_drift_ge4`` the same over
    levels whose side is at least 4 texels; ``mip_drift_per_level`` the max
    over tones for each level.
target_error
    ``max over t of |d[t, 0] − target[t]|``.
nesting_loss
    For tones ``t`` and ``t+1`` at the same level, the share of pixels whose
    intensity *rises* by more than ``nesting_tolerance`` code values (default 1,
    to ignore 8-bit rounding) — pixels that lose ink in the darker tone.
    Reported as the max over ``t`` and levels (``nesting_loss``) and per level.
seam_ratio
    Per tone at level 0 and per direction: the mean absolute difference across
    the wrap-around border (last column vs first column; last row vs first row)
    divided by the mean absolute difference between interior neighbours in the
    same direction. A seamless tile gives about 1; a visible seam gives more.
    A tile with no interior variation gives 1 when the border has none either,
    else ``inf``. Reported as the max over tones (``seam_ratio``), and per
    direction (``seam_ratio_x``: across the left/right border, ``seam_ratio_y``:
    across the top/bottom border). For structured tiles (stripes or brick
    mortar that happen to meet the border) the border is one sample at one
    phase of the structure, so this ratio can exceed 1 without any seam;
    ``seam_vs_worst_line`` divides the border difference by the *largest*
    interior neighbour-line difference instead (columns or rows, each averaged
    along the line): <= 1 means the border is no worse than some interior line,
    which holds for any toroidally seamless tile whose structure repeats, and a
    real discontinuity pushes it above 1. ``seam_rank_max`` is, for the worst
    tone and direction of ``seam_ratio``, the share of interior lines whose
    difference is smaller than the border's (about uniform in [0, 1] for a
    seamless random tile, 1 for a seam).
crispness
    Per level, how far the tiles are from a flat gray of the same darkness,
    towards pure ink and paper: for a tile of darkness ``d`` with contrast
    ``c = mean |2 i / 255 − 1|``, crispness = ``(c − |1 − 2d|) / (1 − |1 − 2d|)``
    (0 = a uniform gray smear, 1 = only pure black and white pixels), averaged
    over the tones whose darkness lies in [0.005, 0.995] (others are nearly
    flat by nature; ``None`` when no tone qualifies).
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["measure_atlas", "seam_ratios", "crispness", "format_report"]


def seam_ratios(tile: np.ndarray) -> tuple:
    """(ratio_x, ratio_y, rank_x, rank_y, vs_worst_x, vs_worst_y) of one tile; see the module docstring.

    Examples
    --------
    >>> t = np.tile(np.array([0, 255], np.uint8), (4, 2))  # columns alternate 0/255: seamless
    >>> [round(v, 3) for v in seam_ratios(t)[:2]]
    [1.0, 1.0]
    >>> g = np.tile(np.arange(0, 256, 32, dtype=np.uint8), (8, 1))  # a ramp wraps from 224 to 0
    >>> round(seam_ratios(g)[0], 3)
    7.0
    """
    f = np.asarray(tile, dtype=np.float64)
    out, ranks, worst = [], [], []
    for axis in (1, 0):
        g = f if axis == 1 else f.T
        if g.shape[1] < 3:
            out.append(1.0)
            ranks.append(0.0)
            worst.append(1.0)
            continue
        interior_lines = np.abs(np.diff(g, axis=1)).mean(axis=0)
        border = float(np.abs(g[:, 0] - g[:, -1]).mean())
        interior = float(interior_lines.mean())
        if interior <= 1e-12:
            out.append(1.0 if border <= 1e-12 else math.inf)
        else:
            out.append(border / interior)
        ranks.append(float((interior_lines < border - 1e-12).mean()))
        top = float(interior_lines.max())
        worst.append(border / top if top > 1e-12 else (1.0 if border <= 1e-12 else math.inf))
    return out[0], out[1], ranks[0], ranks[1], worst[0], worst[1]


def crispness(tile: np.ndarray):
    """Crispness of one tile in [0, 1], or None for a nearly flat white/black tile.

    Examples
    --------
    >>> crispness(np.array([[0, 255], [255, 255]], np.uint8))
    1.0
    >>> crispness(np.full((4, 4), 128, np.uint8))
    0.0
    """
    f = np.asarray(tile, dtype=np.float64) / 255.0
    d = 1.0 - float(f.mean())
    if not 0.005 <= d <= 0.995:
        return None
    base = abs(1.0 - 2.0 * d)
    c = float(np.abs(2.0 * f - 1.0).mean())
    return max(0.0, min(1.0, (c - base) / (1.0 - base)))


def measure_atlas(atlas, *, nesting_tolerance: int = 1) -> dict:
    """Measure an atlas's tones (definitions in the module docstring).

    Parameters
    ----------
    atlas : hatchgen.atlas.Atlas
    nesting_tolerance : int
        Intensity rise (code values) from tone t to t+1 that is still not counted
        as lost ink.

    Returns
    -------
    dict
        ``darkness`` (T×L nested list), ``monotonicity_margin``, ``monotone``,
        ``worst_step`` ((tone, level) of the smallest step), ``mip_drift``,
        ``mip_drift_ge4``, ``mip_drift_per_level``, ``target_error``,
        ``nesting_loss``, ``nesting_loss_per_level``, ``seam_ratio``,
        ``seam_ratio_x``, ``seam_ratio_y``, ``seam_rank_max``, ``seam_vs_worst_line``, ``crispness``
        (per level), plus ``tones``, ``levels``, ``size``, ``targets``.

    Examples
    --------
    >>> from hatchgen.atlas import Atlas
    >>> tiles = np.full((3, 4, 4), 255, np.uint8); tiles[1, 0] = 0; tiles[2, :2] = 0
    >>> m = measure_atlas(Atlas(levels=(tiles,), style="bricks", targets=(0, .25, .5), mips="none", seed=0))
    >>> m["monotone"], m["monotonicity_margin"], m["nesting_loss"], m["target_error"]
    (True, 0.25, 0.0, 0.0)
    """
    tones, n_levels = atlas.tones, atlas.n_levels
    d = atlas.darkness()
    if tones >= 2:
        steps = np.diff(d, axis=0)  # (T-1, L)
        t_w, l_w = np.unravel_index(int(np.argmin(steps)), steps.shape)
        margin = float(steps[t_w, l_w])
        worst = [int(t_w), int(l_w)]
    else:
        margin, worst = None, None
    drift = np.abs(d - d[:, :1])
    sides = [atlas.size >> lv for lv in range(n_levels)]
    ge4 = [lv for lv, s in enumerate(sides) if s >= 4]
    nest = []
    for lv in range(n_levels):
        tiles = atlas.levels[lv].astype(np.int16)
        losses = [float((tiles[t + 1] > tiles[t] + nesting_tolerance).mean()) for t in range(tones - 1)]
        nest.append(max(losses, default=0.0))
    seams = np.array([seam_ratios(atlas.tile(t, 0)) for t in range(tones)])
    worst_dir = int(np.argmax(seams[:, :2].max(axis=0)))
    worst_tone = int(np.argmax(seams[:, worst_dir]))
    crisp = []
    for lv in range(n_levels):
        values = [c for c in (crispness(atlas.tile(t, lv)) for t in range(tones)) if c is not None]
        crisp.append(float(np.mean(values)) if values else None)
    return {
        "tones": tones,
        "levels": n_levels,
        "size": atlas.size,
        "targets": list(atlas.targets),
        "darkness": d.tolist(),
        "monotonicity_margin": margin,
        "monotone": margin is None or margin > 0,
        "worst_step": worst,
        "mip_drift": float(drift.max()),
        "mip_drift_ge4": float(drift[:, ge4].max()) if ge4 else 0.0,
        "mip_drift_per_level": drift.max(axis=0).tolist(),
        "target_error": float(np.abs(d[:, 0] - np.asarray(atlas.targets)).max()),
        "nesting_loss": max(nest),
        "nesting_loss_per_level": nest,
        "seam_ratio": float(seams[:, :2].max()),
        "seam_ratio_x": float(seams[:, 0].max()),
        "seam_ratio_y": float(seams[:, 1].max()),
        "seam_rank_max": float(seams[worst_tone, 2 + worst_dir]),
        "seam_vs_worst_line": float(seams[:, 4:6].max()),
        "crispness": crisp,
    }


def _fmt(x, digits=4):
    if x is None:
        return "-"
    if isinstance(x, float) and not math.isfinite(x):
        return str(x)
    return f"{x:.{digits}f}"


def format_report(m: dict, *, title: str = "") -> str:
    """A readable text table of :func:`measure_atlas`'s result."""
    lines = []
    if title:
        lines.append(title)
    sides = [m["size"] >> lv for lv in range(m["levels"])]
    head = "tone  target  " + " ".join(f"{s:>7}" for s in sides)
    lines += ["darkness per tone (rows) and level side (columns):", head]
    for t, row in enumerate(m["darkness"]):
        lines.append(f"{t:>4}  {m['targets'][t]:6.3f}  " + " ".join(f"{v:7.4f}" for v in row))
    lines.append("crisp         " + " ".join(f"{_fmt(c, 3):>7}" for c in m["crispness"]))
    lines.append("nestloss      " + " ".join(f"{c:7.4f}" for c in m["nesting_loss_per_level"]))
    worst = m["worst_step"]
    where = f" (tone {worst[0]}→{worst[0] + 1}, level {worst[1]})" if worst else ""
    lines += [
        f"monotone             {'yes' if m['monotone'] else 'NO'}",
        f"monotonicity margin  {_fmt(m['monotonicity_margin'])}{where}",
        f"mip drift            {_fmt(m['mip_drift'])} (levels >= 4 px: {_fmt(m['mip_drift_ge4'])})",
        f"target error         {_fmt(m['target_error'])}",
        f"nesting loss         {_fmt(m['nesting_loss'])}",
        f"seam ratio           {_fmt(m['seam_ratio'], 3)} (x {_fmt(m['seam_ratio_x'], 3)}, "
        f"y {_fmt(m['seam_ratio_y'], 3)}; border vs worst interior line {_fmt(m['seam_vs_worst_line'], 3)}, "
        f"rank {_fmt(m['seam_rank_max'], 3)})",
    ]
    return "\n".join(lines)
