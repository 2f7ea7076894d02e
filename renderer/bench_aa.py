"""Anti-aliasing in the render benchmark: the geometric edges of the ground truth, ``edge_error``, the ``aa``
label, and the done-when comparison of the anti-aliasing methods (timing rules as in :mod:`renderer.bench`).

Definitions:

geometric edge
    Found in the G-buffer of the scene rendered ``edge_factor`` times larger (4, less
    so that a side stays within 2048 px), between 4-neighbouring pixels: a coverage
    change or a jump of the eye distance above 2 % (depth discontinuity), unit normals
    more than ``[style].crease_angle`` apart, or two different mesh groups (part
    boundary). A frame pixel is an edge pixel when its block holds one.
edge_error
    Mean |frame − ground truth| (as ``error``) over the pixels within 2 px
    (8-neighbourhood) of an edge pixel, background included.

Examples
--------
>>> aa_label(base_scene(size=64)), aa_label(base_scene(size=64, aa="edge")), aa_label(base_scene(size=64, samples=0))
('msaa samples=4', 'edge crease=60', 'none')
"""
from __future__ import annotations

import math

import numpy as np

from renderer.bench import area_downsample, base_scene, coverage, gl_frame, image_error, time_frames

__all__ = ["EDGE_SIDE", "EDGE_RADIUS", "DEPTH_JUMP", "aa_label", "edge_factor", "edge_pixels", "geometric_edges",
           "EdgeTruths", "aa_scenes", "aa_comparison", "aa_flicker", "thin_cases", "thin_comparison", "aa_notes"]

EDGE_SIDE = 2048
EDGE_RADIUS = 2
DEPTH_JUMP = 0.02


def aa_label(scene) -> str:
    """The ``aa`` column: the method the scene is drawn with and its parameters."""
    from renderer.scene_effects import aa_method

    aa = aa_method(scene)
    if aa == "msaa":
        return f"msaa samples={scene.output.samples}"
    if aa == "edge":
        return f"edge crease={scene.style.crease_angle:g}"
    return "none"


def edge_factor(scene, *, max_side: int = EDGE_SIDE) -> int:
    """Magnification of the G-buffer the edges are found in: 4, less to keep a side within ``max_side``.

    >>> edge_factor(base_scene(size=512)), edge_factor(base_scene(size=1024)), edge_factor(base_scene(size=4096))
    (4, 2, 1)
    """
    return max(1, min(4, int(max_side) // max(scene.output.size)))


def edge_pixels(distance, normal, covered, group, *, crease_angle: float, depth_jump: float = DEPTH_JUMP) -> np.ndarray:
    """Pixels on a geometric edge, from G-buffer planes (H, W): eye ``distance``, unit ``normal`` (H, W, 3),
    ``covered`` (bool), ``group`` (int label per pixel; any constant when the mesh has one part).

    Examples
    --------
    >>> d = np.ones((4, 4)); n = np.zeros((4, 4, 3)); n[..., 2] = 1; c = np.ones((4, 4), bool); g = np.zeros((4, 4), int)
    >>> d[:, 2:] = 2.0                                     # a depth step between columns 1 and 2
    >>> edge_pixels(d, n, c, g, crease_angle=60).astype(int).tolist()[0]
    [0, 1, 1, 0]
    """
    cos_limit = math.cos(math.radians(crease_angle))
    out = np.zeros(covered.shape, bool)
    for axis in (0, 1):
        a = [slice(None)] * 2
        b = [slice(None)] * 2
        a[axis], b[axis] = slice(None, -1), slice(1, None)
        a, b = tuple(a), tuple(b)
        both = covered[a] & covered[b]
        jump = np.abs(distance[a] - distance[b]) > depth_jump * np.minimum(distance[a], distance[b])
        crease = np.einsum("...i,...i->...", normal[a], normal[b]) < cos_limit
        edge = (covered[a] != covered[b]) | (both & (jump | crease | (group[a] != group[b])))
        out[a] |= edge
        out[b] |= edge
    return out


def _group_image(renderer, scene, mesh):
    """Mesh group index + 1 per pixel (0 = background), drawn flat without anti-aliasing; None for one group."""
    from renderer.scene import parse_scene

    mesh = mesh if mesh is not None else renderer.mesh(scene)
    names = list(mesh.groups)
    if len(names) < 2:
        return None
    data = scene.to_dict()
    data.pop("parts", None)
    data["style"] = {**data["style"], "shader": "flat", "paper_texture": "none"}
    data["output"] = {**data["output"], "aa": "none", "background": [0.0, 0.0, 0.0]}
    data["parts"] = {name: {"ink": [(k + 1) / 255.0, 0.0, 0.0]} for k, name in enumerate(names)}
    flat = parse_scene(data, base_dir=scene.base_dir)
    return renderer.render(flat, mesh=mesh)[..., 0].astype(np.int64)


def geometric_edges(renderer, scene, *, mesh=None, radius: int = EDGE_RADIUS) -> np.ndarray:
    """(H, W) bool at the frame size: pixels within ``radius`` px of a geometric edge (module docstring)."""
    f = edge_factor(scene)
    w, h = scene.output.size
    big = scene.replace(**{"output.size": [w * f, h * f], "output.aa": "none"})
    g = renderer.gbuffer(big, mesh=mesh)
    distance = np.linalg.norm(g["position"] - np.asarray(g["eye"], np.float32), axis=-1)
    group = _group_image(renderer, big, mesh)
    group = np.zeros(distance.shape, np.int64) if group is None else group
    edges = edge_pixels(distance, g["normal"], g["mask"], group, crease_angle=scene.style.crease_angle)
    block = edges[:h * f, :w * f].reshape(h, f, w, f).any(axis=(1, 3))
    return coverage(block, dilate=radius)


class EdgeTruths:
    """Edge masks per (size, camera, mesh, crease angle), computed once."""

    def __init__(self, renderer):
        self.renderer, self._cache = renderer, {}

    def mask(self, scene, *, mesh=None) -> np.ndarray:
        key = (scene.output.size, repr(scene.camera), scene.mesh, scene.style.crease_angle, id(mesh))
        if key not in self._cache:
            self._cache[key] = geometric_edges(self.renderer, scene, mesh=mesh)
        return self._cache[key]


def aa_scenes(*, size, shaders=("penink", "toon", "basic")) -> list:
    """``(shader, scene)`` per shader and method: MSAA 4, edge, none (the done-when comparison)."""
    out = []
    for shader in shaders:
        for aa, samples in (("msaa", 4), ("edge", 4), ("none", 0)):
            out.append((shader, base_scene(size=size, samples=samples, aa=aa, **{"style.shader": shader})))
    return out


def aa_comparison(renderer, truths, edge_truths, *, size, frames: int, mesh=None, log=None) -> list:
    """Rows per shader x method at ``size``: ms, readback, total, error, edge_error, and ratios to MSAA 4."""
    from renderer.bench import config_name

    pairs = aa_scenes(size=size)
    times = time_frames([gl_frame(renderer, s, mesh=mesh) for _, s in pairs], frames=frames)
    rows = []
    for (shader, scene), t in zip(pairs, times):
        image = renderer.render(scene, mesh=mesh)
        truth = truths.image(scene, mesh=mesh)
        row = {"section": "aa", "shader": shader, "config": config_name(scene), "aa": aa_label(scene),
               "size": "x".join(map(str, scene.output.size)),
               "samples": scene.output.samples, **t, "total_ms": t["ms"] + (t["readback_ms"] or 0.0),
               "error": image_error(image, truth, truths.mask(scene, mesh=mesh)),
               "edge_error": image_error(image, truth, edge_truths.mask(scene, mesh=mesh))}
        rows.append(row)
    for row in rows:
        ref = next(r for r in rows if r["shader"] == row["shader"] and r["aa"].startswith("msaa"))
        row["vs_msaa4_total"] = row["total_ms"] / ref["total_ms"]
        row["fps"] = 1e3 / row["ms"]
        if log:
            log(f"aa {row['config']}: total {row['total_ms']:.2f} ms ({row['vs_msaa4_total']:.2f}x msaa4) "
                f"error {row['error']:.4f} edge_error {row['edge_error']:.4f}")
    return rows


def aa_flicker(renderer, truths, *, size=512, frames: int = 24, degrees_per_frame: float = 2.0,
               shaders=("penink", "toon", "basic"), mesh=None, log=None) -> list:
    """Turntable flicker of MSAA 4 and edge AA per shader: ``flicker`` (raw) and ``excess_flicker`` (vs the truth)."""
    from renderer.bench import WINDOW
    from renderer.turntable import excess_flicker, flicker, render_turntable

    rows = []
    degrees = degrees_per_frame * frames
    for shader, scene in aa_scenes(size=size, shaders=shaders):
        if scene.output.aa == "none":
            continue
        test = render_turntable(renderer, scene, frames=frames, degrees=degrees, mesh=mesh)
        truth = truths.turntable(scene, frames=frames, degrees=degrees, mesh=mesh)
        rows.append({"section": "flicker", "shader": shader, "aa": aa_label(scene), "frames": frames,
                     "size": f"{size}x{size}", "flicker": flicker(test, window=WINDOW),
                     "excess_flicker": excess_flicker(test, truth, window=WINDOW)})
        if log:
            log(f"flicker {shader} {rows[-1]['aa']}: {rows[-1]['flicker']:.5f} excess {rows[-1]['excess_flicker']:.5f}")
    return rows


def thin_cases(*, size=512) -> list:
    """``(case, scene, mesh or None)``: the wireframe teapot and a torus of minor radius 0.02, per AA method."""
    from renderer.meshes.primitives import torus

    ring = torus(major=1.0, minor=0.02, segments=96)
    out = []
    for aa, samples in (("msaa", 4), ("edge", 4), ("none", 0)):
        out.append(("wireframe teapot", base_scene(size=size, samples=samples, aa=aa, **{"style.shader": "wireframe"}),
                    None))
        for shader in ("penink", "basic"):
            out.append((f"{shader} torus minor 0.02",
                        base_scene(size=size, samples=samples, aa=aa, **{"style.shader": shader}), ring))
    return out


def thin_comparison(renderer, truths, edge_truths, *, size=512, frames: int = 5, log=None) -> list:
    """error, edge_error and time of the thin-feature cases (:func:`thin_cases`)."""
    cases = thin_cases(size=size)
    times = time_frames([gl_frame(renderer, s, mesh=m) for _, s, m in cases], frames=frames)
    rows = []
    for (case, scene, mesh), t in zip(cases, times):
        image = renderer.render(scene, mesh=mesh)
        truth = truths.image(scene, mesh=mesh)
        rows.append({"section": "thin", "case": case, "aa": aa_label(scene), "size": f"{size}x{size}", **t,
                     "total_ms": t["ms"] + (t["readback_ms"] or 0.0),
                     "error": image_error(image, truth, truths.mask(scene, mesh=mesh)),
                     "edge_error": image_error(image, truth, edge_truths.mask(scene, mesh=mesh))})
        if log:
            log(f"thin {case} {rows[-1]['aa']}: error {rows[-1]['error']:.4f} edge_error {rows[-1]['edge_error']:.4f}")
    return rows


def aa_notes(aa_rows, head_rows) -> list:
    """Done-when sentences: edge AA against MSAA 4 per shader, and pen-and-ink edge AA against pyrender."""
    notes = []
    for shader in dict.fromkeys(r["shader"] for r in aa_rows):
        msaa = next(r for r in aa_rows if r["shader"] == shader and r["aa"].startswith("msaa"))
        edge = next(r for r in aa_rows if r["shader"] == shader and r["aa"].startswith("edge"))
        notes.append(f"{shader} {edge['config'].split()[-1]}: edge AA {edge['total_ms']:.2f} ms with readback = "
                     f"{edge['total_ms'] / msaa['total_ms']:.2f}x MSAA 4 ({msaa['total_ms']:.2f} ms); error "
                     f"{edge['error']:.4f} vs {msaa['error']:.4f}; edge_error {edge['edge_error']:.4f} vs "
                     f"{msaa['edge_error']:.4f}")
    peer = [r for r in head_rows if r["config"].startswith("pyrender")]
    pen = [r for r in aa_rows if r["shader"] == "penink" and r["aa"].startswith("edge")]
    if peer and pen:
        notes.append(f"pyrender (msaa4, readback included) {peer[0]['ms']:.2f} ms / penink edge AA "
                     f"{pen[0]['total_ms']:.2f} ms = {peer[0]['ms'] / pen[0]['total_ms']:.2f}x")
    return notes
