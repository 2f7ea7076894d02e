"""The checks of a scan import against the import of the clean source (tests and ``bench/bench_scans.py``).

:func:`compare_imports` returns every figure the scan clean-up is judged by: darkness gradient across
each tile against the clean import's, each tone's darkness against its target, the dominant stroke
orientation against the clean import's, stroke breaks at every cut and at the wrap
(:mod:`.continuity`), and the atlas checks (monotone at every level, nested, seam ratio).
"""
from __future__ import annotations

import numpy as np

from hatchgen.names import HANDDRAWN_PRESETS, PRESET

__all__ = ["compare_imports", "source_sets", "LIMITS"]

#: the bounds of issue 17
LIMITS = {"gradient": 0.02, "darkness": 0.01, "orientation": 0.5, "breaks": 1.0, "seam_ratio": 1.2}


def source_sets(side: int = 256) -> dict:
    """The clean tone sets the suite degrades: shipped pencil and comic (6 each), hatchgen crosshatch (6).

    Examples
    --------
    >>> sets = source_sets()
    >>> sorted(sets), [len(v) for v in sets.values()], sets["crosshatch"][0].shape
    (['comic', 'crosshatch', 'pencil'], [6, 6, 6], (256, 256))
    """
    from hatchgen.resources import handdrawn_dir
    from hatchgen.tam import make_atlas

    from .load import load_sources

    out = {}
    for name in HANDDRAWN_PRESETS:
        images, _, _ = load_sources([handdrawn_dir() / "sources" / name])
        out[name] = images
    atlas = make_atlas(PRESET.crosshatch, size=side, tones=6, mips="none", seed=3)
    out[PRESET.crosshatch] = [t.astype(np.float64) / 255.0 for t in atlas.levels[0]]
    return out


def _orientation(atlas, tones: int = 2) -> float:
    """Dominant stroke orientation of the lightest ``tones`` tiles (:func:`.continuity.tile_orientation`;
    single strokes: the darker tones are nested composites of several stroke families)."""
    from .continuity import tile_orientation

    return tile_orientation(list(atlas.levels[0][:tones]))


def _angle_gap(a: float, b: float) -> float:
    return round(abs((a - b + 45.0) % 90.0 - 45.0), 3)


def compare_imports(atlas, report, clean_atlas, control_atlas=None, clean_report=None) -> dict:
    """Figures of a scan import against the clean import; ``ok`` says whether all are inside ``LIMITS``.

    ``orientation_vs_clean`` is read on the lightest tiles of both imports; with ``clean_report``,
    ``deskewed_vs_clean`` compares the stroke orientation of the sources right after deskew (what
    the deskew step controls, before crop, resampling, quilting and tone curves re-draw the tiles).
    ``control_atlas``, when given, is the import of the same scan geometry (skew, frame, lid) with no
    photometric damage (white paper, no falloff, no noise, no JPEG): the crop and the cyclic shift
    then take the same part of the drawing, so ``gradient_vs_control`` isolates the light falloff
    left over from the drawing's own density changes, which ``gradient_vs_clean`` also contains.
    """
    from hatchgen.measure import measure_atlas

    from .continuity import stroke_continuity, tile_gradient

    lv, lc = atlas.levels[0], clean_atlas.levels[0]
    grads = [np.abs(np.subtract(tile_gradient(a), tile_gradient(c))).max() for a, c in zip(lv, lc)]
    dark = np.abs(atlas.darkness()[:, 0] - np.asarray(atlas.targets))
    m = measure_atlas(atlas)
    wraps = [stroke_continuity(t)["worst"] for t in lv]
    figures = {
        "gradient_vs_clean": round(float(max(grads)), 4),
        "gradient_abs": round(float(max(np.abs(tile_gradient(t)).max() for t in lv)), 4),
        "darkness_error": round(float(dark.max()), 4),
        "orientation_vs_clean": _angle_gap(_orientation(atlas), _orientation(clean_atlas)),
        "breaks_wrap": round(float(max(wraps)), 3),
        "breaks_cuts": round(float(max(t["stroke_breaks"] for t in report["tones"])), 3),
        "cuts": int(sum(t["cuts"] for t in report["tones"])),
        "monotone": bool(m["monotone"]),
        "nesting_loss": float(m["nesting_loss"]),
        "seam_ratio": round(float(m["seam_ratio"]), 3),
        "rotation": report["scan"]["deskew"].get("rotation", 0.0),
    }
    if clean_report is not None:
        figures["deskewed_vs_clean"] = _angle_gap(report["scan"]["deskew"]["after"],
                                                  clean_report["scan"]["deskew"]["after"])
    if control_atlas is not None:
        figures["gradient_vs_control"] = round(float(max(
            np.abs(np.subtract(tile_gradient(a), tile_gradient(c))).max()
            for a, c in zip(lv, control_atlas.levels[0]))), 4)
    gradient = figures.get("gradient_vs_control", figures["gradient_vs_clean"])
    figures["ok"] = bool(gradient <= LIMITS["gradient"]
                         and figures["darkness_error"] <= LIMITS["darkness"]
                         and figures["orientation_vs_clean"] <= LIMITS["orientation"]
                         and max(figures["breaks_wrap"], figures["breaks_cuts"]) <= LIMITS["breaks"]
                         and figures["monotone"] and figures["nesting_loss"] == 0.0
                         and figures["seam_ratio"] <= LIMITS["seam_ratio"])
    return figures
