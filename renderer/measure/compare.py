"""Render one scene with several atlases (and modes) and measure each: the engine of ``hatchrender compare``.

For every (atlas, mode) entry:

atlas metrics
    From :func:`hatchgen.measure.measure_atlas`: ``monotonicity_margin``,
    ``mip_drift``, ``nesting_loss``, ``seam_ratio`` (definitions there).
tone
    The rendered tone curve (:func:`renderer.measure.tonecurve.tone_curve`) on the
    *tone scene* (default: the lit sphere of ``assets/scenes/sphere_tone.toml``,
    no highlights, no silhouettes) in the entry's mode, with the window
    :func:`renderer.measure.tonecurve.stroke_window` derives from the atlas:
    ``spearman``, ``reversal``, ``tonal_range``, ``monotone``, ``window``.
artifact
    How far the frame is from a 4×-supersampled render of the same scene and
    atlas (rendered at 4W × 4H with the same settings, then area-downsampled
    by averaging 4 × 4 blocks): ``artifact`` = mean absolute brightness
    difference (0..1) over the object's pixels (the G-buffer mask at W × H);
    ``artifact_dssim`` = 1 − SSIM (scikit-image, gray, data range 1, 7 × 7
    window, the SSIM map averaged over the object's pixels). Aliasing, shimmer-prone moiré, mip blur and mip tone drift all
    raise it; 0 means the frame already equals its supersampled version.

Examples
--------
>>> downsample(np.arange(16, dtype=np.float64).reshape(4, 4), 2).tolist()
[[2.5, 4.5], [10.5, 12.5]]
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from hatchgen.pixels import block_mean, brightness
from hatchgen.names import PRESET
from renderer.measure import tonecurve as tc
from renderer.scene.shaders import SHADER

__all__ = ["SPHERE_TONE", "ATLAS_METRICS", "tone_scene", "atlas_label", "downsample", "artifact",
           "measure_tone", "compare", "metrics_json", "format_table"]

SUPERSAMPLE = 4
ATLAS_METRICS = ("monotonicity_margin", "mip_drift", "nesting_loss", "seam_ratio")

# Built-in equivalent of assets/scenes/sphere_tone.toml (used when the file is not installed).
SPHERE_TONE = {
    "mesh": {"source": "sphere", "tessellation": 16},
    "light": {"directional": [1.0, 0.3, 0.6]},
    "camera": {"theta": 1.5707963, "phi": 0.0, "r": 3.2},
    "style": {"shader": SHADER.penink, "atlas": PRESET.crosshatch, "highlights": False, "silhouettes": False,
              "uv_scale": 1.0},
    "output": {"size": [512, 512], "samples": 4, "background": [1.0, 1.0, 1.0]},
}


def tone_scene(path=None, *, overrides=None):
    """The tone-curve scene: ``path``, else ``assets/scenes/sphere_tone.toml``, else :data:`SPHERE_TONE`.

    Examples
    --------
    >>> s = tone_scene()
    >>> s.mesh.source, s.style.highlights, s.style.silhouettes, s.output.background
    ('sphere', False, False, (1.0, 1.0, 1.0))
    """
    from renderer.scene import load_scene, parse_scene

    if path is None:
        from renderer.resources import scene_path

        default = scene_path("sphere_tone")
        if not default.is_file():
            scene = parse_scene(SPHERE_TONE)
            return scene.replace(**overrides) if overrides else scene
        path = default
    return load_scene(path, overrides=overrides)


def atlas_label(spec) -> str:
    """Short name of an atlas spec: a preset name as given, a path's file stem.

    Examples
    --------
    >>> atlas_label("comic"), atlas_label("out/atlases/mine.json")
    ('comic', 'mine')
    """
    text = str(spec)
    return Path(text).stem if text.endswith(".json") or "/" in text else text


def downsample(image: np.ndarray, factor: int) -> np.ndarray:
    """Area downsampling: the mean of each ``factor`` × ``factor`` block (float64; sides must divide)."""
    h, w = np.shape(image)[:2]
    if h % factor or w % factor:
        raise ValueError(f"image {w}x{h} is not divisible by {factor}")
    return block_mean(image, factor)


def artifact(frame: np.ndarray, reference: np.ndarray, mask: np.ndarray) -> dict:
    """``artifact`` (mean |brightness difference| over ``mask``) and ``artifact_dssim`` (1 − mean SSIM over ``mask``).

    ``frame`` is a uint8 RGB frame, ``reference`` its float brightness reference in [0, 1].

    Examples
    --------
    >>> f = np.full((16, 16, 3), 255, np.uint8); ref = np.ones((16, 16)); ref[:8] = 0.5
    >>> artifact(f, ref, np.ones((16, 16), bool))["artifact"]
    0.25
    """
    from skimage.metrics import structural_similarity

    b = brightness(frame)
    ref = np.asarray(reference, np.float64)
    mask = np.asarray(mask, bool)
    mad = float(np.abs(b - ref)[mask].mean()) if mask.any() else 0.0
    side = min(b.shape)
    win = min(7, side if side % 2 else side - 1)
    ssim = 1.0
    if win >= 3 and mask.any():
        _, ssim_map = structural_similarity(b, ref, data_range=1.0, win_size=win, full=True)
        ssim = float(ssim_map[mask].mean())
    return {"artifact": mad, "artifact_dssim": 1.0 - ssim}


def measure_tone(renderer, scene, atlas, *, window="auto", gbuffer=None) -> dict:
    """Render ``scene`` with ``atlas`` and measure its tone curve (window ``"auto"`` or an odd int)."""
    g = gbuffer if gbuffer is not None else renderer.gbuffer(scene)
    frame = renderer.render(scene, atlas=atlas)
    if window == "auto":
        window = tc.stroke_window(atlas.levels[0], atlas.darkness()[:, 0], g["uv"], g["mask"])
    stats = tc.tone_curve(g["lighting"], brightness(frame), g["mask"], window=int(window))
    stats["frame"] = frame
    return stats


def compare(scene, atlases, *, modes=("array",), renderer=None, supersample: int = SUPERSAMPLE,
            tone=None, window="auto", labels=None, progress=None) -> list:
    """Render and measure every (atlas, mode) pair.

    Parameters
    ----------
    scene : renderer.scene.Scene
        What to render (its ``[style].mode`` is replaced by each mode).
    atlases : sequence of hatchgen.atlas.Atlas
    modes : sequence of ``"seed"`` / ``"array"``
    renderer : renderer.gpu.pipeline.Renderer, optional
        Reused for all frames (default: a temporary one).
    supersample : int
        Factor of the artifact reference render (0 or 1: no artifact measure).
    tone : renderer.scene.Scene or None or False
        The tone-curve scene (default :func:`tone_scene`); ``False`` skips the tone curve.
    window : "auto" or int
        Tone-curve window (see :func:`measure_tone`).
    labels : sequence of str, optional
        Names of the atlases (default: ``atlas.name``).
    progress : callable, optional
        Called with a message before each entry.

    Returns
    -------
    list of dict
        One per entry, atlases outer and modes inner: ``atlas``, ``mode``, the atlas metrics,
        ``tone`` (stats dict or None), ``artifact``, ``artifact_dssim``, and ``frame`` (uint8 RGB).
    """
    from hatchgen.measure import measure_atlas

    from renderer.gpu.pipeline import renderer_or_new

    if tone is None:
        tone = tone_scene()
    labels = list(labels) if labels is not None else [a.name for a in atlases]
    entries = []
    with renderer_or_new(renderer) as renderer:
        mask = renderer.gbuffer(scene)["mask"]
        tone_gbuffer = renderer.gbuffer(tone) if tone else None
        w, h = scene.output.size
        for atlas, label in zip(atlases, labels):
            m = measure_atlas(atlas)
            for mode in modes:
                if progress is not None:
                    progress(f"{label} / {mode}")
                s = scene.replace(**{"style.mode": mode})
                entry = {"atlas": label, "mode": mode, **{k: m[k] for k in ATLAS_METRICS},
                         "atlas_monotone": bool(m["monotone"])}
                frame = renderer.render(s, atlas=atlas)
                if supersample and supersample > 1:
                    big = renderer.render(s.replace(**{"output.size": [w * supersample, h * supersample]}),
                                          atlas=atlas)
                    entry.update(artifact(frame, downsample(brightness(big), supersample), mask))
                else:
                    entry.update({"artifact": None, "artifact_dssim": None})
                if tone:
                    stats = measure_tone(renderer, tone.replace(**{"style.mode": mode}), atlas, window=window,
                                         gbuffer=tone_gbuffer)
                    stats.pop("frame")
                    entry["tone"] = stats
                else:
                    entry["tone"] = None
                entry["frame"] = frame
                entries.append(entry)
    return entries


def metrics_json(entries, *, meta=None) -> str:
    """Deterministic JSON of the entries (frames left out; floats to 6 digits; sorted keys)."""
    rows = [{k: v for k, v in e.items() if k != "frame"} for e in entries]
    data = tc.curve_json({"entries": rows, **(meta or {})})
    return json.dumps(data, sort_keys=True, indent=2) + "\n"


def _cell(value, digits=3):
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "NO"
    value = float(value)
    return "nan" if value != value else f"{value:.{digits}f}"


def format_table(entries) -> str:
    """Fixed-width text table of the entries (what ``hatchrender compare`` prints).

    Examples
    --------
    >>> row = {"atlas": "a", "mode": "array", "monotonicity_margin": 0.1, "mip_drift": 0.0, "nesting_loss": 0.0,
    ...        "seam_ratio": 1.0, "artifact": 0.05, "artifact_dssim": 0.2,
    ...        "tone": {"spearman": 1.0, "reversal": 0.0, "tonal_range": 0.7, "monotone": True, "window": 9}}
    >>> print(format_table([row]))  # doctest: +NORMALIZE_WHITESPACE
    atlas mode margin mip_drift nesting seam spearman reversal range window monotone artifact dssim
    a array 0.100 0.000 0.000 1.000 1.000 0.000 0.700 9 yes 0.050 0.200
    """
    head = ["atlas", "mode", "margin", "mip_drift", "nesting", "seam", "spearman", "reversal", "range",
            "window", "monotone", "artifact", "dssim"]
    rows = [head]
    for e in entries:
        t = e.get("tone") or {}
        rows.append([e["atlas"], e["mode"], _cell(e["monotonicity_margin"]), _cell(e["mip_drift"]),
                     _cell(e["nesting_loss"]), _cell(e["seam_ratio"]), _cell(t.get("spearman")),
                     _cell(t.get("reversal")), _cell(t.get("tonal_range")), str(t.get("window", "-")),
                     _cell(t.get("monotone")), _cell(e.get("artifact")), _cell(e.get("artifact_dssim"))])
    widths = [max(len(r[i]) for r in rows) for i in range(len(head))]
    return "\n".join("  ".join(c.ljust(wd) for c, wd in zip(r, widths)).rstrip() for r in rows)
