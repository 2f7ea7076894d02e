"""Wrap-around seams of tone tiles: measure them, remove them, resample without adding any.

The seam ratio is the mean absolute difference across the wrap border divided
by the mean absolute difference between interior neighbours in the same
direction, the worse of the two directions: the definition ``hatchgen measure``
uses (:func:`hatchgen.measure.seam_ratios`). 1 means the border looks like any
other pair of neighbouring pixels; a visible seam is well above 1.

Seams are removed by image quilting (Efros & Freeman 2001): near each wrap
border the tile is replaced by its half-offset copy (which is continuous
there), switching between the two along a minimum-difference path so strokes
keep their drawn look, with a one-pixel feather on the cut.
"""
from __future__ import annotations

import numpy as np

__all__ = ["seam_ratio", "make_tileable", "closed_min_cut", "EXACT_CUT_WIDTH", "resample_periodic", "PASS_MARGIN"]

#: a quilting candidate is taken at once when its score (:func:`_candidate_score`) is at most this; else
#: the best of all: the tone curve and nesting applied after the cut move the ink threshold a little
PASS_MARGIN = 0.85


def seam_ratio(tile: np.ndarray) -> float:
    """Worst direction's wrap-border / interior mean |difference| (``hatchgen.measure`` definition).

    Examples
    --------
    >>> import numpy as np
    >>> x = np.tile(np.linspace(0, 1, 8), (8, 1))      # a ramp: a jump at the wrap
    >>> round(seam_ratio(x), 2), round(seam_ratio(np.ones((4, 4))), 2)
    (7.0, 1.0)
    """
    from hatchgen.measure import seam_ratios

    ratio_x, ratio_y = seam_ratios(np.asarray(tile, dtype=np.float64))[:2]
    return float(max(ratio_x, ratio_y))


#: a cut band wider than this is searched coarse to fine (:func:`closed_min_cut`); the bands of 256² tiles never are
EXACT_CUT_WIDTH = 64


def _closed_path(cost: np.ndarray, starts: np.ndarray) -> np.ndarray:
    """Per-row column of the cheapest 8-connected closed top-to-bottom path starting in one of ``starts``.

    Exact over those starts: O(rows × len(starts) × width). The path wraps vertically (row 0
    follows the last row, the last row's column is within one of the first's).
    """
    rows, width = cost.shape
    big = 1e18
    # acc[i, c]: cheapest path starting at column starts[i] in row 0 and reaching column c
    acc = np.full((len(starts), width), big)
    acc[np.arange(len(starts)), starts] = cost[0, starts]
    back = np.zeros((rows, len(starts), width), dtype=np.int8)
    for r in range(1, rows):
        left = np.concatenate([np.full((len(starts), 1), big), acc[:, :-1]], axis=1)
        right = np.concatenate([acc[:, 1:], np.full((len(starts), 1), big)], axis=1)
        stack = np.stack([left, acc, right])          # predecessor column c-1, c, c+1
        choice = np.argmin(stack, axis=0)
        acc = np.take_along_axis(stack, choice[None], axis=0)[0] + cost[r][None, :]
        back[r] = choice.astype(np.int8) - 1
    # close the loop: last row's column within one of the start column
    best, best_i, best_c = big, 0, 0
    for i, s in enumerate(starts):
        for c in (s - 1, s, s + 1):
            if 0 <= c < width and acc[i, c] < best:
                best, best_i, best_c = acc[i, c], i, c
    path = np.zeros(rows, dtype=np.int64)
    path[-1] = best_c
    for r in range(rows - 1, 0, -1):
        path[r - 1] = path[r] + back[r, best_i, path[r]]
    return path


def closed_min_cut(cost: np.ndarray, *, exact_width: int = EXACT_CUT_WIDTH) -> np.ndarray:
    """Per-row column of the cheapest 8-connected top-to-bottom path that ends where it starts.

    The path wraps vertically (row 0 follows the last row), so a tile cut along it stays tileable.
    Up to ``exact_width`` columns every start column is tried (exact, O(rows × width²)); a wider
    band is box-reduced by ``k`` in both directions (to at most ``exact_width`` columns), its closed
    cut is found exactly there, and the full-size cut is the exact one among the 3k start columns
    around the coarse cut's start: O(rows × 3k × width), linear in the band, not quadratic.

    Parameters
    ----------
    cost : ndarray
        (rows, width) non-negative cost of cutting through each pixel.
    exact_width : int
        Widest band searched exactly.

    Returns
    -------
    ndarray
        (rows,) int64: the column of the cut in each row.

    Examples
    --------
    >>> import numpy as np
    >>> cost = np.ones((6, 5)); cost[:, 3] = 0.0
    >>> closed_min_cut(cost).tolist()
    [3, 3, 3, 3, 3, 3]
    """
    rows, width = cost.shape
    if width <= exact_width:
        return _closed_path(cost, np.arange(width))
    k = -(-width // exact_width)
    pad = (-rows % k, -width % k)
    coarse = np.pad(cost, ((0, pad[0]), (0, pad[1])), mode="edge")
    coarse = coarse.reshape(coarse.shape[0] // k, k, coarse.shape[1] // k, k).mean(axis=(1, 3))
    c0 = int(_closed_path(coarse, np.arange(coarse.shape[1]))[0])
    starts = np.arange(max(0, (c0 - 1) * k), min(width, (c0 + 2) * k))
    return _closed_path(cost, starts)


def _replacement_columns(f: np.ndarray, a: np.ndarray, band: int, keep: int, replacement: str,
                         count: int = 4) -> list:
    """Candidate centre columns ``k`` of the band that replaces the one around the wrap, best first.

    ``"quietest"``: the interior column pair (k-1, k) whose columns differ least (the new wrap border is
    as quiet as the quietest interior line); one candidate. ``"matched"`` (default): the ``k`` whose band
    best matches the wrap band where the cuts will run (the least squared difference of the best column
    in each half band, found for every ``k`` at once from column dot products: the shifts at which the
    tile autocorrelates best along the strokes) plus that pair's own difference, so strokes continue
    through the cuts and the wrap border stays quiet; ``count`` candidates, at least ``band`` apart.
    The band ``k-band .. k+band`` never contains the wrap; ties go to the ``k`` nearest the middle.
    """
    n = f.shape[2]
    ks = np.arange(band, n - band + 1)
    tie = 1e-9 * np.abs(ks - n // 2)
    if replacement == "quietest":
        pair_abs = np.abs(f[:, :, ks - 1] - f[:, :, ks]).sum(axis=(0, 1))
        return [int(ks[np.argmin(pair_abs + tie)])]
    pair_cost = ((f[:, :, ks - 1] - f[:, :, ks]) ** 2).sum(axis=(0, 1))
    fa = a.reshape(-1, a.shape[2])                               # (T*rows, 2 band)
    ff = f.reshape(-1, n)                                       # (T*rows, n)
    dist = (fa ** 2).sum(0)[:, None] + (ff ** 2).sum(0)[None, :] - 2.0 * fa.T @ ff   # (2 band, n)
    cols = np.arange(2 * band)
    err = dist[cols[None, :], (ks[:, None] - band + cols[None, :]) % n]           # (len(ks), 2 band)
    score = err[:, keep: band - keep].min(axis=1) + err[:, band + keep: 2 * band - keep].min(axis=1)
    order = np.argsort(score + pair_cost + tie, kind="stable")
    picked = []
    for i in order:
        if all(abs(int(ks[i]) - p) >= band for p in picked):
            picked.append(int(ks[i]))
        if len(picked) == count:
            break
    return picked


def _quilt(f: np.ndarray, a: np.ndarray, k: int, band: int, feather: float, keep: int):
    """The stack with the wrap band replaced by the band around column ``k``; (stack, (left, right) cuts)."""
    n = f.shape[2]
    b = f[:, :, (np.arange(2 * band) + k - band) % n]     # the band around column k (no copy of the stack)
    cost = ((a - b) ** 2).sum(axis=0)
    cost[:, :keep] += 1e6
    cost[:, band - keep: band + keep] += 1e6
    cost[:, 2 * band - keep:] += 1e6
    left = closed_min_cut(cost[:, : band])                # switch a -> b
    right = closed_min_cut(cost[:, band:]) + band         # switch b -> a
    cols = np.arange(2 * band)[None, :]
    # weight of b: 1 between the cuts, a linear feather of ``feather`` pixels across each cut
    w_left = np.clip((cols - left[:, None]) / feather + 0.5, 0.0, 1.0)
    w_right = np.clip((right[:, None] - cols) / feather + 0.5, 0.0, 1.0)
    wb = np.minimum(w_left, w_right)[None]
    out = f.copy()
    out[:, :, (np.arange(2 * band) - band) % n] = a * (1.0 - wb) + b * wb
    return out, [((p - band) % n).astype(np.int64) for p in (left, right)]


def _candidate_score(f, out, paths, band, feather, seam_bound):
    """max(worst seam ratio across the left/right border / ``seam_bound``, worst stroke break vs worst line)."""
    from hatchgen.measure import seam_ratios

    from .continuity import line_break_rates, path_break_rate

    gap = 2 * int(np.ceil(feather / 2)) + 1
    n = f.shape[2]
    interior = np.ones(n, bool)
    interior[np.arange(-band - gap, band + gap + 1) % n] = False
    worst = 0.0
    for t in range(f.shape[0]):
        ref = float(line_break_rates(f[t], gap=gap)[interior].max()) if interior.any() else 0.0
        for at in paths:
            value = path_break_rate(out[t], at, gap=gap)
            worst = max(worst, value / ref if ref > 0 else (0.0 if value == 0 else np.inf))
    seam = max(seam_ratios(t)[0] for t in out)
    return max(seam / seam_bound, worst)


def _fix_vertical_seam(f: np.ndarray, band: int, feather: float, cuts: list | None = None,
                       replacement: str = "matched", seam_bound: float = 1.2, preview=None) -> np.ndarray:
    """Remove the seam between the last and the first column of a (T, n, n) stack, one cut for all tones.

    With ``"matched"`` replacement each candidate band is quilted and measured (seam ratio against
    ``seam_bound``, stroke breaks at the cuts against the worst interior line pair,
    :mod:`.continuity`); the first candidate that passes both with ``PASS_MARGIN`` to spare wins, else
    the best score.
    With ``cuts`` a list, the two cut paths are appended as per-row columns (the first column of the
    switched-to side) in the tile's own coordinates. ``preview`` (stack -> stack) is applied before
    measuring: the candidates are judged as they will look after it (e.g. the tone's calibration curve).
    """
    a = f[:, :, (np.arange(2 * band) - band) % f.shape[2]]   # the band around the wrap, seam in the middle
    keep = int(np.ceil(feather / 2)) + 1                    # keep the feathered cuts inside each half band
    best = None
    for k in _replacement_columns(f, a, band, keep, replacement):
        out, paths = _quilt(f, a, k, band, feather, keep)
        if replacement == "quietest":
            best = (0.0, out, paths)
            break
        look = (lambda x: x) if preview is None else preview
        score = _candidate_score(look(f), look(out), paths, band, feather, seam_bound)
        if best is None or score < best[0] - 1e-12:
            best = (score, out, paths)
        if score <= PASS_MARGIN:
            break
    if cuts is not None:
        cuts.extend(best[2])
    return best[1]


def _directions_to_fix(f: np.ndarray, above: float | None, preview=None) -> tuple[bool, bool]:
    """(x, y): whether the left/right and top/bottom wrap need a cut.

    Without ``above``: both. With it: where the worst tone's seam ratio exceeds ``above``, or where
    strokes break at the wrap more than at the worst interior line pair (:mod:`.continuity`).
    """
    if above is None:
        return True, True
    from hatchgen.measure import seam_ratios

    from .continuity import stroke_continuity

    ratios = np.array([seam_ratios(t)[:2] for t in f]).max(axis=0)
    breaks = {"x": 0.0, "y": 0.0}
    for t in (f if preview is None else preview(f)):
        for row in stroke_continuity(t)["boundaries"]:
            breaks[row["axis"]] = max(breaks[row["axis"]], row["break_vs_worst_line"])
    return bool(ratios[0] > above or breaks["x"] > 1.0), bool(ratios[1] > above or breaks["y"] > 1.0)


def make_tileable(tiles: np.ndarray, *, band: int | None = None, feather: float | None = None,
                  cuts: list | None = None, above: float | None = None, replacement: str = "matched",
                  preview=None) -> np.ndarray:
    """Remove the wrap-around seams of a (n, n) tile or a (T, n, n) stack by quilting.

    Near each wrap border the tile is replaced by a band taken around the
    quietest interior column (row) pair, where it is continuous, switching
    along a minimum-difference cut with a short cross-fade. A stack shares one
    cut, so a pixelwise order between tones (nesting) is kept exactly: the
    result is a per-pixel convex combination with the same weights for every tone.

    Parameters
    ----------
    tiles : ndarray
        Square float64 tile(s), 1 = paper.
    band : int, optional
        Half-width in pixels of the region each side of a wrap border that may be
        replaced; default ``n // 8`` clamped to 8..48 (at most ``n // 4``).
    feather : float, optional
        Width in pixels of the cross-fade across each cut; default ``band / 4``.
    cuts : list, optional
        When given, one dict per cut is appended: ``{"axis": "x" or "y", "at": positions, "feather": f}``;
        an ``"x"`` cut runs top to bottom and ``at[r]`` is the first column after it in row ``r``
        (``"y"``: the first row after it in column ``at[c]``).
    above : float, optional
        Only fix a direction whose seam ratio (worst tone) is above this, or whose wrap breaks
        strokes (:func:`_directions_to_fix`); default: both directions.
    replacement : {"matched", "quietest"}
        How the replacement band is chosen (:func:`_replacement_column`).
    preview : callable, optional
        ``(T, n, n) -> (T, n, n)`` applied before stroke breaks and candidates are measured (the
        calibration curve the tiles will get), so a cut is judged as it will be seen.

    Examples
    --------
    >>> import numpy as np
    >>> from scipy.ndimage import gaussian_filter
    >>> x = gaussian_filter(np.random.default_rng(0).random((48, 48)), 1.5, mode="wrap")[:32, :32]  # a crop
    >>> bool(seam_ratio(x) > 2), bool(seam_ratio(make_tileable(x)) < 1.2)
    (True, True)
    """
    f = np.asarray(tiles, dtype=np.float64)
    single = f.ndim == 2
    f = f[None] if single else f
    n = f.shape[1]
    band = int(band or min(48, max(8, n // 8)))
    band = max(4, min(band, n // 4))
    feather = float(feather or band / 4)
    feather = float(np.clip(feather, 1.0, (band - 2) / 2))
    need = _directions_to_fix(f, above, preview)
    xs, ys = [], []
    bound = above or 1.2
    if need[0]:
        f = _fix_vertical_seam(f, band, feather, xs, replacement, bound, preview)
    if need[1]:
        turned = None if preview is None else (lambda x: np.swapaxes(preview(np.swapaxes(x, 1, 2)), 1, 2))
        f = np.swapaxes(_fix_vertical_seam(np.swapaxes(f, 1, 2), band, feather, ys, replacement, bound, turned),
                        1, 2)
    if cuts is not None:
        cuts.extend([{"axis": "x", "at": at, "feather": feather} for at in xs]
                    + [{"axis": "y", "at": at, "feather": feather} for at in ys])
    return f[0] if single else f


def resample_periodic(tile: np.ndarray, side: int) -> np.ndarray:
    """Resample a (h, w) float image to (side, side) with Lanczos, treating it as periodic.

    The image is wrap-padded before Pillow resamples it, so the filter near a
    border sees the opposite border (no seam is introduced and none is hidden).

    Examples
    --------
    >>> import numpy as np
    >>> resample_periodic(np.ones((10, 20)) * 0.5, 8).shape
    (8, 8)
    """
    from PIL import Image

    f = np.asarray(tile, dtype=np.float64)
    h, w = f.shape
    if (h, w) == (side, side):
        return f.copy()
    pad_y = min(h, max(4, int(np.ceil(3 * h / side)) + 2))
    pad_x = min(w, max(4, int(np.ceil(3 * w / side)) + 2))
    padded = np.pad(f, ((pad_y, pad_y), (pad_x, pad_x)), mode="wrap").astype(np.float32)
    image = Image.fromarray(padded, mode="F")
    box = (pad_x, pad_y, pad_x + w, pad_y + h)
    out = np.asarray(image.resize((side, side), Image.Resampling.LANCZOS, box=box), dtype=np.float64)
    return np.clip(out, 0.0, 1.0)


def quietest_roll(tiles) -> tuple:
    """The cyclic shift ``(dy, dx)`` that puts the wrap border of a tileable stack on its quietest lines.

    A shift of the whole stack changes no pixel's neighbours except which line pair is the border, so it
    keeps tiles seamless, nested and on target; it only picks, per direction, the line pair whose worst
    (over tones) difference relative to that tone's other line pairs is smallest.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.zeros((1, 4, 8)); t[0, :, 3:] = 1.0      # one hard edge, between columns 2 and 3
    >>> quietest_roll(t)[1] != 5                          # not the shift that puts that edge on the border
    True
    """
    f = np.asarray(tiles, dtype=np.float64)
    shift = []
    for axis in (1, 2):  # rows (dy), then columns (dx)
        # pair k = (line k-1, line k), cyclic; rolling by -k makes pair k the wrap border
        pairs = np.abs(f - np.roll(f, 1, axis=axis)).mean(axis=3 - axis)  # (T, n)
        total = pairs.sum(axis=1, keepdims=True)
        others = (total - pairs) / max(pairs.shape[1] - 1, 1)
        ratio = np.where(others > 1e-12, pairs / np.maximum(others, 1e-12), np.where(pairs > 1e-12, np.inf, 1.0))
        shift.append(int(np.argmin(ratio.max(axis=0))))
    return shift[0], shift[1]
