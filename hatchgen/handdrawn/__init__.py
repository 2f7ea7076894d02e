"""Import of drawn or scanned tone sets as calibrated, tileable, monotone atlases.

Steps of :func:`import_tones` (each one reported):

1. load and validate every source (:mod:`.load`): modes, alpha over paper,
   16-bit, sizes; nothing is computed before every input is known good;
2. resample to a power-of-two square with a periodic Lanczos filter
   (:func:`.seams.resample_periodic`) when the tiles are not one already;
3. order the images lightest to darkest and choose (or reuse) one per target
   tone (:func:`.calibrate.choose_sources`);
4. remove wrap-around seams where the seam ratio is above 1.2
   (:func:`.seams.make_tileable`);
5. calibrate each tone onto its target darkness with a monotone tone curve;
   with ``nested=True`` (default) each tone is also composited under the
   lighter one, so ink never disappears in a darker tone;
6. mip chain by area filtering (:func:`hatchgen.mips.box_chain`), optionally
   with contrast-preserving levels, then strictly increasing darkness is
   enforced at every level.
"""
from __future__ import annotations

import numpy as np

from hatchgen.errors import InputError

from .calibrate import calibrate_tone, choose_sources, darkness, enforce_level_order, nesting_loss
from .calibrate import contrast_levels as _contrast_levels
from .load import load_sources
from .seams import make_tileable, quietest_roll, resample_periodic, seam_ratio

__all__ = ["import_tones", "default_targets", "SEAM_FIX_ABOVE", "LICENCE_NOTE"]

SEAM_FIX_ABOVE = 1.2   #: seam ratio above which a tile is made tileable
MIN_SIZE, MAX_SIZE = 32, 4096
LICENCE_NOTE = "the licence of the source images applies to the imported atlas"


def default_targets(tones: int) -> tuple:
    """Target darkness per tone: :func:`hatchgen.tam.default_targets` when available.

    The fallback (same spirit) spaces tones evenly from 0.04 (nearly white) to 0.78.

    Examples
    --------
    >>> t = default_targets(5)
    >>> len(t), t[0] < 0.1, t[-1] > 0.7, all(a < b for a, b in zip(t, t[1:]))
    (5, True, True, True)
    """
    from hatchgen.tam import default_targets as tam_targets

    return tuple(float(x) for x in tam_targets(tones))


def _check_options(tones, targets, size):
    if isinstance(tones, bool) or not isinstance(tones, (int, np.integer)) or not 2 <= tones <= 16:
        raise InputError(f"tones: {tones!r} is out of range (allowed: 2..16)", key="tones")
    if size is not None:
        if isinstance(size, bool) or not isinstance(size, (int, np.integer)) or size & (size - 1) \
                or not MIN_SIZE <= size <= MAX_SIZE:
            raise InputError(f"size: {size!r} is not a power of two in {MIN_SIZE}..{MAX_SIZE}", key="size")
    if targets is None:
        return tuple(default_targets(int(tones)))
    targets = tuple(float(x) for x in targets)
    if len(targets) != tones:
        raise InputError(f"targets: {len(targets)} values given for {tones} tones (allowed: one per tone)", key="targets")
    if not all(np.isfinite(targets)) or min(targets) < 0 or max(targets) > 1 or \
            any(b <= a for a, b in zip(targets, targets[1:])):
        raise InputError(f"targets: {','.join(f'{x:g}' for x in targets)} "
                         "(allowed: strictly increasing values in 0..1)", key="targets")
    return targets


def _side_for(shape, size):
    if size is not None:
        return int(size)
    side = np.sqrt(shape[0] * shape[1])
    return int(np.clip(2 ** int(np.round(np.log2(side))), MIN_SIZE, MAX_SIZE))


def _r(x, digits=4):
    return float(round(float(x), digits))


#: largest |darkness - target| an import may leave (a blank or solid source cannot be calibrated)
TARGET_TOLERANCE = 0.02


def import_tones(sources, *, tones=5, targets=None, size=None, split=None, contrast_levels=False, seamless=True, nested=True, name="handdrawn", licence=None):
    """Import hand-drawn tone images as an :class:`~hatchgen.atlas.Atlas`; return (atlas, report).

    Parameters
    ----------
    sources : path, list of paths / folders, or list of 2-D arrays
        Tone images in any order (folders are read in natural order), or with
        ``split`` one strip image.
    tones : int
        Number of tones T of the atlas.
    targets : sequence of float, optional
        Target darkness per tone; default :func:`default_targets`.
    size : int, optional
        Side of level 0 (power of two, 32..4096); default the power of two
        nearest the input side.
    split : int, optional
        Cut the single source into this many equal tiles along its longer side.
    contrast_levels : bool
        Re-stretch mip levels around their mean (strokes stay visible).
    seamless : bool
        Make tiles tileable where their seam ratio exceeds ``SEAM_FIX_ABOVE``.
    nested : bool
        Composite each tone under the lighter one (pixelwise minimum) so ink
        never disappears in a darker tone.
    name : str
        Atlas name (file stem on export).
    licence : str, optional
        Licence note stored with the provenance.

    Returns
    -------
    atlas, report
        ``report`` is a JSON-ready dict of what was found and fixed.

    Examples
    --------
    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> imgs = [np.where(rng.random((32, 32)) < p, 0.0, 1.0) for p in (0.6, 0.1, 0.3, 0.8, 0.45)]
    >>> atlas, report = import_tones(imgs, tones=4, name="demo")
    >>> atlas.tones, atlas.size, report["order_was_monotone"]
    (4, 32, False)
    >>> bool(np.all(np.diff(atlas.darkness(), axis=0) > 0))
    True
    """
    targets = _check_options(tones, targets, size)
    images, infos, notes = load_sources(sources, split=split)
    fixed = []

    # 2. resample
    side = _side_for(images[0].shape, size)
    h, w = images[0].shape
    resampled = None
    if (h, w) != (side, side):
        images = [resample_periodic(img, side) for img in images]
        resampled = {"from": [int(w), int(h)], "to": [side, side], "filter": "lanczos, periodic"}
        fixed.append(f"resampled {w}×{h} to {side}×{side} (power-of-two square)")

    # 3. order and choose
    source_dark = [darkness(img) for img in images]
    order = sorted(range(len(images)), key=lambda i: (source_dark[i], i))
    monotone = order == list(range(len(images)))
    if not monotone:
        fixed.append("reordered sources lightest to darkest: " + ", ".join(infos[i]["file"] for i in order))
    picks = [order[k] for k in choose_sources([source_dark[i] for i in order], targets)]
    unused = [infos[i]["file"] for i in order if i not in picks]
    if unused:
        notes.append(f"unused sources (farthest from the targets): {', '.join(unused)}")
    if len(set(picks)) < len(picks):
        notes.append("fewer sources than tones: some tones are derived from the same source by a tone curve")

    # 4. seams of the sources (each on its own)
    chosen, seam_rows = [], []
    for i in picks:
        img = images[i]
        before = seam_ratio(img)
        did = bool(seamless and before > SEAM_FIX_ABOVE)
        chosen.append(make_tileable(img) if did else img)
        seam_rows.append([before, did])
    loss_before = nesting_loss(chosen)

    # 5. calibrate (nested: under the lighter calibrated tone)
    def calibrate_all(tiles):
        done, infos_ = [], []
        for t, img in enumerate(tiles):
            out, info = calibrate_tone(img, targets[t], ceiling=done[-1] if (nested and done) else None)
            done.append(out)
            infos_.append(info)
        return done, infos_

    calibrated, curves = calibrate_all(chosen)
    joint = False
    if seamless and max(seam_ratio(c) for c in calibrated) > SEAM_FIX_ABOVE:
        # curves and nesting can bring a seam back: one shared quilting cut for the whole stack keeps the
        # pixelwise order of the tones, then a small curve puts each mean back on its target. A few cut
        # widths are tried; the one with the quietest worst border wins (ties: the first).
        side_ = calibrated[0].shape[0]
        best = (max(seam_ratio(c) for c in calibrated), calibrated, curves, False)
        bands = sorted({min(48, max(8, side_ // 8)), min(max(8, side_ // 6), side_ // 4), side_ // 4})
        for band, feather in [(b, None) for b in bands] + [(b, b / 2 - 1) for b in bands]:
            if best[0] <= SEAM_FIX_ABOVE and feather is not None:
                break
            cand, cand_curves = calibrate_all(list(make_tileable(np.stack(calibrated), band=band,
                                                                 feather=feather)))
            worst = max(seam_ratio(c) for c in cand)
            if worst < best[0] - 1e-9:
                best = (worst, cand, cand_curves, True)
        first_pass = curves
        _, calibrated, curves, joint = best
        if joint:
            for c, c0 in zip(curves, first_pass):
                c["darkness_before"] = c0["darkness_before"]
            for row in seam_rows:
                row[1] = True
    worst = max(seam_ratio(c) for c in calibrated)
    if seamless and worst > SEAM_FIX_ABOVE:
        # sparse or noisy tiles: the wrap border can still be a busier line than average; a cyclic shift
        # of the whole stack moves it onto the quietest line pair (keeps tileability, nesting and means)
        dy, dx = quietest_roll(np.stack(calibrated))
        rolled = [np.roll(c, (-dy, -dx), axis=(0, 1)) for c in calibrated]
        if max(seam_ratio(c) for c in rolled) < worst - 1e-9:
            calibrated = rolled
            fixed.append(f"shifted all tones by ({dx}, {dy}) px so the wrap border lies on the quietest lines")
    if any(r[1] for r in seam_rows):
        fixed.append("made tileable (seam ratio > %.1f): %s" % (SEAM_FIX_ABOVE, ", ".join(
            f"tone {t}" for t, r in enumerate(seam_rows) if r[1])) + ("; one shared cut after calibration"
                                                                         if joint else ""))
    if nested:
        fixed.append("nested: each tone composited under the lighter one (ink never disappears)")
    fixed.append("calibrated darkness onto the targets with monotone tone curves")
    level0 = np.stack([np.clip(np.rint(c * 255.0), 0, 255).astype(np.uint8) for c in calibrated])
    for t, target in enumerate(targets):
        reached = 1.0 - level0[t].mean(dtype=np.float64) / 255.0
        if abs(reached - target) > TARGET_TOLERANCE:
            source = infos[picks[t]]["file"]
            raise InputError(f"{source}: tone {t} cannot be calibrated to darkness {target:.3f} (reached "
                             f"{reached:.3f}: too little ink variation; allowed: drawings with strokes, "
                             f"not blank or solid images)")

    # 6. mips
    from hatchgen.atlas import Atlas
    from hatchgen.mips import box_chain

    chain = box_chain(level0)
    if contrast_levels:
        chain = _contrast_levels(chain)
        fixed.append("contrast-preserving mip levels")
    chain, order_notes = enforce_level_order(chain)
    if order_notes:
        fixed.append(f"adjusted {len(order_notes)} tiles to keep darkness increasing at every level")
        notes.extend(order_notes)

    dark = np.array([[1.0 - lv[t].mean(dtype=np.float64) / 255.0 for lv in chain] for t in range(tones)])
    drift = [_r(np.max(np.abs(dark[:, li] - dark[:, 0]))) for li in range(dark.shape[1])]
    loss_after = nesting_loss([level0[t] / 255.0 for t in range(tones)])
    provenance = [infos[i]["file"] for i in picks]
    params = {
        "sources": [info["file"] for info in infos],
        "tone_sources": provenance,
        "licence": licence or LICENCE_NOTE,
        "nested": bool(nested),
        "seamless": bool(seamless),
        "contrast_levels": bool(contrast_levels),
        "curves": [{"curve": c["curve"], "blur": c["blur"]} for c in curves],
        "resampled": resampled,
    }
    atlas = Atlas(levels=chain, style="handdrawn", targets=targets, mips="box", seed=0, name=name, params=params)
    report = {
        "name": name,
        "sources": [{"file": info["file"], "mode": info["mode"], "size": info["size"], "alpha": info["alpha"],
                     "darkness": _r(d)} for info, d in zip(infos, source_dark)],
        "order_was_monotone": bool(monotone),
        "order": [infos[i]["file"] for i in order],
        "resampled": resampled,
        "size": side,
        "targets": [_r(x) for x in targets],
        "tones": [
            {"tone": t, "source": infos[picks[t]]["file"], "target": _r(targets[t]),
             "darkness_before": _r(source_dark[picks[t]]), "darkness_after": _r(dark[t, 0]),
             "curve": curves[t]["curve"], "blur": curves[t]["blur"],
             "seam_ratio_before": _r(seam_rows[t][0], 3), "seam_ratio_after": _r(seam_ratio(level0[t] / 255.0), 3),
             "seam_fixed": bool(seam_rows[t][1])}
            for t in range(tones)
        ],
        "nesting_loss_before": _r(loss_before),
        "nesting_loss_after": _r(loss_after),
        "darkness": [[_r(x) for x in row] for row in dark],
        "level_drift": drift,
        "monotone_every_level": bool(np.all(np.diff(dark, axis=0) > 0)),
        "fixed": fixed,
        "notes": notes,
    }
    return atlas, report

