""":func:`import_tones`, one function per named step (see the package docstring for the order)."""
from __future__ import annotations

import numpy as np

from hatchgen.errors import InputError

from .calibrate import calibrate_tone, choose_sources, darkness, enforce_level_order, nesting_loss
from .calibrate import contrast_levels as _contrast_levels
from .load import load_sources
from .scan import clean_scans
from .seams import make_tileable, quietest_roll, resample_periodic, seam_ratio

__all__ = ["import_tones", "default_targets", "check_options", "SEAM_FIX_ABOVE", "LICENCE_NOTE",
           "TARGET_TOLERANCE", "MIN_SIZE", "MAX_SIZE"]

SEAM_FIX_ABOVE = 1.2   #: seam ratio above which a tile is made tileable
MIN_SIZE, MAX_SIZE = 32, 4096
LICENCE_NOTE = "the licence of the source images applies to the imported atlas"
#: largest |darkness - target| an import may leave (a blank or solid source cannot be calibrated)
TARGET_TOLERANCE = 0.02


def default_targets(tones: int) -> tuple:
    """Target darkness per tone: :func:`hatchgen.tam.default_targets`.

    Examples
    --------
    >>> t = default_targets(5)
    >>> len(t), t[0] < 0.1, t[-1] > 0.7, all(a < b for a, b in zip(t, t[1:]))
    (5, True, True, True)
    """
    from hatchgen.tam import default_targets as tam_targets

    return tuple(float(x) for x in tam_targets(tones))


def check_options(tones, targets, size) -> tuple:
    """Validate ``tones``, ``targets`` and ``size``; return the targets (default ones when None).

    Examples
    --------
    >>> check_options(2, (0.1, 0.5), 64)
    (0.1, 0.5)
    >>> check_options(2, None, 100)
    Traceback (most recent call last):
    ...
    hatchgen.errors.InputError: size: 100 is not a power of two in 32..4096
    """
    if isinstance(tones, bool) or not isinstance(tones, (int, np.integer)) or not 2 <= tones <= 16:
        raise InputError(f"{tones!r} is out of range (allowed: 2..16)", keyword="tones")
    if size is not None:
        if isinstance(size, bool) or not isinstance(size, (int, np.integer)) or size & (size - 1) \
                or not MIN_SIZE <= size <= MAX_SIZE:
            raise InputError(f"{size!r} is not a power of two in {MIN_SIZE}..{MAX_SIZE}", keyword="size")
    if targets is None:
        return tuple(default_targets(int(tones)))
    targets = tuple(float(x) for x in targets)
    if len(targets) != tones:
        raise InputError(f"{len(targets)} values given for {tones} tones (allowed: one per tone)",
                         keyword="targets")
    if not all(np.isfinite(targets)) or min(targets) < 0 or max(targets) > 1 or \
            any(b <= a for a, b in zip(targets, targets[1:])):
        raise InputError(f"{','.join(f'{x:g}' for x in targets)} (allowed: strictly increasing values in 0..1)",
                         keyword="targets")
    return targets


def _side_for(shape, size):
    if size is not None:
        return int(size)
    side = np.sqrt(shape[0] * shape[1])
    return int(np.clip(2 ** int(np.round(np.log2(side))), MIN_SIZE, MAX_SIZE))


def _r(x, digits=4):
    return float(round(float(x), digits))


def resample_all(images, side: int) -> tuple[list, dict | None]:
    """Resample every image to ``side``² (periodic Lanczos); return (images, report or None)."""
    if all(img.shape == (side, side) for img in images):
        return list(images), None
    h, w = images[0].shape
    report = {"from": [int(w), int(h)], "to": [side, side], "filter": "lanczos, periodic"}
    if len({img.shape for img in images}) > 1:
        report["from_each"] = [[int(img.shape[1]), int(img.shape[0])] for img in images]
    return [resample_periodic(img, side) for img in images], report


def order_and_choose(images, infos, targets, notes: list, fixed: list) -> dict:
    """Order the sources lightest first and pick one per target tone; notes and fixes are appended."""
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
    return {"darkness": source_dark, "order": order, "monotone": monotone, "picks": picks}


def seam_sources(images, picks, seamless: bool) -> tuple[list, list, list]:
    """Each picked source made tileable on its own where its seam ratio is above ``SEAM_FIX_ABOVE``
    or strokes break at its wrap (a cyclic shift when that is enough, else quilting).

    Returns (tiles, [seam ratio before, fixed] per tone, the quilting cuts of each tone).
    """
    from .continuity import stroke_continuity

    chosen, rows, cuts = [], [], []
    for i in picks:
        before = seam_ratio(images[i])
        broken = stroke_continuity(images[i])["worst"] > 1.0
        did = bool(seamless and (before > SEAM_FIX_ABOVE or broken))
        tone_cuts = []
        img = images[i]
        if did:
            # a cyclic shift cuts no stroke: it is enough when the wrap is only a busier line
            dy, dx = quietest_roll(img[None])
            rolled = np.roll(img, (-dy, -dx), axis=(0, 1))
            whole = seam_ratio(rolled) <= SEAM_FIX_ABOVE and stroke_continuity(rolled)["worst"] <= 1.0
            img = rolled if whole else make_tileable(img, cuts=tone_cuts, above=SEAM_FIX_ABOVE)
        chosen.append(img)
        rows.append([before, did])
        cuts.append(tone_cuts)
    return chosen, rows, cuts


def calibrate_all(tiles, targets, nested: bool, level: bool = False) -> tuple[list, list]:
    """Calibrate each tone onto its target (nested: under the lighter calibrated tone; level: evenly)."""
    done, infos = [], []
    for t, img in enumerate(tiles):
        out, info = calibrate_tone(img, targets[t], ceiling=done[-1] if (nested and done) else None, level=level)
        done.append(out)
        infos.append(info)
    return done, infos


def stack_score(tiles, cuts=None, extra=()) -> float:
    """Worst tone's max(seam ratio / ``SEAM_FIX_ABOVE``, stroke breaks at the wrap and its cuts vs worst line).

    ≤ 1: every tile passes both wrap checks. ``cuts`` are each tone's own cuts, ``extra`` cuts all share.
    """
    from .continuity import stroke_continuity

    cuts = cuts or [[] for _ in tiles]
    return max(max(seam_ratio(t) / SEAM_FIX_ABOVE, stroke_continuity(t, list(c) + list(extra))["worst"])
               for t, c in zip(tiles, cuts))


def joint_seam_fix(calibrated, curves, targets, nested: bool, level: bool = False,
                   cuts=None) -> tuple[list, list, bool, list]:
    """One quilting cut for the whole calibrated stack where curves or nesting brought a seam or a
    stroke break at the wrap back (:func:`stack_score` above 1).

    One cut keeps the pixelwise order of the tones; the stack is then calibrated again (means back on
    target). A few cut widths are tried; the one with the lowest :func:`stack_score` wins (ties: the
    first). ``cuts``: each tone's earlier cuts (measured with the new ones).
    Returns (tiles, curves, whether a cut was made, the shared cuts).
    """
    side = calibrated[0].shape[0]
    best = (stack_score(calibrated, cuts), calibrated, curves, False, [])
    bands = sorted({min(48, max(8, side // 8)), min(max(8, side // 6), side // 4), side // 4})
    for band, feather in [(b, None) for b in bands] + [(b, b / 2 - 1) for b in bands]:
        if best[0] <= 1.0 and feather is not None:
            break
        cand_cuts = []
        stack = make_tileable(np.stack(calibrated), band=band, feather=feather, cuts=cand_cuts,
                              above=SEAM_FIX_ABOVE)
        cand, cand_curves = calibrate_all(list(stack), targets, nested, level)
        worst = stack_score(cand, cuts, cand_cuts)
        if worst < best[0] - 1e-9:
            best = (worst, cand, cand_curves, True, cand_cuts)
    _, out, out_curves, joint, cuts = best
    if joint:
        for c, c0 in zip(out_curves, curves):
            c["darkness_before"] = c0["darkness_before"]
    return out, out_curves, joint, cuts


def roll_to_quietest(calibrated, fixed: list, cuts: list) -> list:
    """Shift the stack cyclically so the wrap border lies on its quietest lines, when that helps.

    The cuts (per tone) are shifted with the pixels.
    """
    worst = max(seam_ratio(c) for c in calibrated)
    dy, dx = quietest_roll(np.stack(calibrated))
    rolled = [np.roll(c, (-dy, -dx), axis=(0, 1)) for c in calibrated]
    if max(seam_ratio(c) for c in rolled) < worst - 1e-9:
        fixed.append(f"shifted all tones by ({dx}, {dy}) px so the wrap border lies on the quietest lines")
        n = calibrated[0].shape[0]
        for tone_cuts in cuts:
            for c in tone_cuts:
                along, across = (dy, dx) if c["axis"] == "x" else (dx, dy)
                c["at"] = (np.roll(c["at"], -along) - across) % n
        return rolled
    return calibrated


def tileable_stack(chosen, targets, *, nested: bool, seamless: bool, fixed: list, seam_rows: list, cuts: list,
                   level: bool = False):
    """Calibrate the chosen sources and remove the seams and wrap breaks calibration brings back;
    return (tiles, curves).

    ``cuts`` (the quilting cuts per tone) gets the shared cuts and follows any shift.
    """
    calibrated, curves = calibrate_all(chosen, targets, nested, level)
    joint = False
    if seamless and stack_score(calibrated, cuts) > 1.0:
        calibrated, curves, joint, shared = joint_seam_fix(calibrated, curves, targets, nested, level, cuts)
        if joint:
            for row, tone_cuts in zip(seam_rows, cuts):
                row[1] = True
                tone_cuts.extend(dict(c) for c in shared)
    if seamless and max(seam_ratio(c) for c in calibrated) > SEAM_FIX_ABOVE:
        # sparse or noisy tiles: the wrap border can still be busier than average
        calibrated = roll_to_quietest(calibrated, fixed, cuts)
    if any(r[1] for r in seam_rows):
        fixed.append("made tileable (seam ratio > %.1f): %s" % (SEAM_FIX_ABOVE, ", ".join(
            f"tone {t}" for t, r in enumerate(seam_rows) if r[1])) + ("; one shared cut after calibration"
                                                                         if joint else ""))
    if nested:
        fixed.append("nested: each tone composited under the lighter one (ink never disappears)")
    fixed.append("calibrated darkness onto the targets with monotone tone curves" + (
        ", levelled (local coverage even across each tile)" if level else ""))
    return calibrated, curves


def to_level0(calibrated, targets, sources) -> np.ndarray:
    """8-bit level 0; InputError naming the source of a tone that could not reach its target."""
    level0 = np.stack([np.clip(np.rint(c * 255.0), 0, 255).astype(np.uint8) for c in calibrated])
    for t, target in enumerate(targets):
        reached = 1.0 - level0[t].mean(dtype=np.float64) / 255.0
        if abs(reached - target) > TARGET_TOLERANCE:
            raise InputError(f"{sources[t]}: tone {t} cannot be calibrated to darkness {target:.3f} (reached "
                             f"{reached:.3f}: too little ink variation; allowed: drawings with strokes, "
                             f"not blank or solid images)")
    return level0


def mip_chain(level0, *, contrast: bool, fixed: list, notes: list) -> tuple:
    """Area-filtered mips (optionally contrast-preserving) with darkness increasing at every level."""
    from hatchgen.mips import box_chain

    chain = box_chain(level0)
    if contrast:
        chain = _contrast_levels(chain)
        fixed.append("contrast-preserving mip levels")
    chain, order_notes = enforce_level_order(chain)
    if order_notes:
        fixed.append(f"adjusted {len(order_notes)} tiles to keep darkness increasing at every level")
        notes.extend(order_notes)
    return chain


def _tone_rows(infos, chosen, targets, dark, curves, seam_rows, level0, cuts):
    from .continuity import stroke_continuity

    return [{"tone": t, "source": infos[chosen["picks"][t]]["file"], "target": _r(targets[t]),
             "darkness_before": _r(chosen["darkness"][chosen["picks"][t]]), "darkness_after": _r(dark[t, 0]),
             "curve": curves[t]["curve"], "blur": curves[t]["blur"], "level": curves[t].get("level"),
             "seam_ratio_before": _r(seam_rows[t][0], 3), "seam_ratio_after": _r(seam_ratio(level0[t] / 255.0), 3),
             "seam_fixed": bool(seam_rows[t][1]), "cuts": len(cuts[t]),
             "stroke_breaks": stroke_continuity(level0[t], cuts[t])["worst"]} for t in range(len(targets))]


def build_report(*, name, infos, chosen, targets, side, resampled, scan, curves, seam_rows, cuts, level0, chain,
                 loss_before, fixed, notes) -> dict:
    """The JSON-ready import report."""
    tones = len(targets)
    dark = np.array([[1.0 - lv[t].mean(dtype=np.float64) / 255.0 for lv in chain] for t in range(tones)])
    return {
        "name": name,
        "sources": [{"file": info["file"], "mode": info["mode"], "size": info["size"], "alpha": info["alpha"],
                     "darkness": _r(d)} for info, d in zip(infos, chosen["darkness"])],
        "order_was_monotone": bool(chosen["monotone"]),
        "order": [infos[i]["file"] for i in chosen["order"]],
        "scan": scan,
        "resampled": resampled,
        "size": side,
        "targets": [_r(x) for x in targets],
        "tones": _tone_rows(infos, chosen, targets, dark, curves, seam_rows, level0, cuts),
        "nesting_loss_before": _r(loss_before),
        "nesting_loss_after": _r(nesting_loss([level0[t] / 255.0 for t in range(tones)])),
        "darkness": [[_r(x) for x in row] for row in dark],
        "level_drift": [_r(np.max(np.abs(dark[:, li] - dark[:, 0]))) for li in range(dark.shape[1])],
        "monotone_every_level": bool(np.all(np.diff(dark, axis=0) > 0)),
        "fixed": fixed,
        "notes": notes,
    }


def _scan_fixes(scan: dict) -> list:
    out = []
    ff = scan.get("flat_field", {})
    if any(ff.get("flattened", [])):
        out.append(f"flat-field: paper {ff['paper_level']:.3f} -> 1, falloff up to "
                   f"{100 * max(ff['falloff']):.1f} % divided out")
    dk = scan.get("deskew", {})
    if dk.get("rotation"):
        out.append(f"deskewed: rotated by {dk['rotation']:+.2f}° (strokes at {dk['orientation']['skew']:+.2f}°)")
    squares = scan.get("crop_border", {}).get("squares", [])
    if any(squares):
        out.append(f"cropped {sum(1 for s in squares if s)} images to their largest clean square "
                   "(rotation corners, scan border)")
    return out


def _params(infos, chosen, curves, scan, *, licence, nested, seamless, contrast, resampled, crops) -> dict:
    """The atlas provenance (``Atlas.params``); the scan report only when a clean-up step changed something."""
    params = {"sources": [info["file"] for info in infos],
              "tone_sources": [infos[i]["file"] for i in chosen["picks"]],
              "licence": licence or LICENCE_NOTE, "nested": bool(nested), "seamless": bool(seamless),
              "contrast_levels": bool(contrast),
              "curves": [{"curve": c["curve"], "blur": c["blur"]} for c in curves], "resampled": resampled}
    if any(_scan_fixes(scan)) or crops:
        params["scan"] = scan
    return params


def import_tones(sources, *, tones=5, targets=None, size=None, split=None, contrast_levels=False, seamless=True,
                 nested=True, name="handdrawn", licence=None, flat_field=True, deskew=True, crop_border=True,
                 angle=None, crops=None, level=True):
    """Import hand-drawn or scanned tone images as an :class:`~hatchgen.atlas.Atlas`; return (atlas, report).

    Parameters
    ----------
    sources : path, list of paths / folders, or list of 2-D arrays
        Tone images in any order (folders in natural order), or with ``split`` one strip image.
    tones : int
        Number of tones T of the atlas.
    targets : sequence of float, optional
        Target darkness per tone; default :func:`default_targets`.
    size : int, optional
        Side of level 0 (power of two, 32..4096); default the power of two nearest the input side.
    split : int, optional
        Cut the single source into this many equal tiles along its longer side.
    contrast_levels : bool
        Re-stretch mip levels around their mean (strokes stay visible).
    seamless : bool
        Make tiles tileable where their seam ratio exceeds ``SEAM_FIX_ABOVE``.
    nested : bool
        Composite each tone under the lighter one (pixelwise minimum): ink never disappears.
    name : str
        Atlas name (file stem on export).
    licence : str, optional
        Licence note stored with the provenance.
    flat_field, deskew, crop_border : bool
        Scan clean-up steps (:mod:`hatchgen.handdrawn.scan`); each does nothing on a clean set.
    angle : float, optional
        Stroke orientation (degrees, counter-clockwise) to rotate the set's dominant strokes to;
        default: the nearest multiple of 45°.
    crops : list of "x,y,w,h", optional
        Rectangle to cut from each image first (one for all, or one per image), e.g. from a photo.
    level : bool
        Even out each tile's low-frequency darkness while calibrating (:mod:`.level`): no bands when tiled.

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
    from hatchgen.atlas import Atlas

    targets = check_options(tones, targets, size)
    images, infos, notes = load_sources(sources, split=split)
    side = _side_for(images[0].shape, size)
    images, scan, scan_notes = clean_scans(images, infos, flat_field=flat_field, deskew=deskew,
                                           crop_border=crop_border, angle=angle, crops=crops)
    notes.extend(scan_notes)
    fixed = _scan_fixes(scan)
    images, resampled = resample_all(images, side)
    if resampled:
        fixed.append(f"resampled {resampled['from'][0]}×{resampled['from'][1]} to {side}×{side} "
                     "(power-of-two square)")
    chosen = order_and_choose(images, infos, targets, notes, fixed)
    picked, seam_rows, cuts = seam_sources(images, chosen["picks"], seamless)
    loss_before = nesting_loss(picked)
    calibrated, curves = tileable_stack(picked, targets, nested=nested, seamless=seamless, fixed=fixed,
                                        seam_rows=seam_rows, cuts=cuts, level=level)
    level0 = to_level0(calibrated, targets, [infos[i]["file"] for i in chosen["picks"]])
    chain = mip_chain(level0, contrast=contrast_levels, fixed=fixed, notes=notes)
    params = _params(infos, chosen, curves, scan, licence=licence, nested=nested, seamless=seamless,
                     contrast=contrast_levels, resampled=resampled, crops=crops)
    atlas = Atlas(levels=chain, style="handdrawn", targets=targets, mips="box", seed=0, name=name, params=params)
    report = build_report(name=name, infos=infos, chosen=chosen, targets=targets, side=side, resampled=resampled,
                          scan=scan, curves=curves, seam_rows=seam_rows, cuts=cuts, level0=level0, chain=chain,
                          loss_before=loss_before, fixed=fixed, notes=notes)
    return atlas, report
