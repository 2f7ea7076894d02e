"""Geometric edges of a scene for the render benchmark: where ``edge_error`` is measured, and the ``aa`` label.

Definitions:

geometric edge
    Found in the G-buffer of the scene rendered ``edge_factor`` times larger (4, less
    so that a side stays within 2048 px), between 4-neighbouring pixels: a coverage
    change or a jump of the eye distance above 2 % (depth discontinuity), unit normals
    more than ``[style].crease_angle`` apart, or two different mesh groups (part
    boundary). A frame pixel is an edge pixel when its block holds one.
edge_error
    Mean |frame − ground truth| (as ``error`` in :mod:`renderer.bench.sweep`) over the
    pixels within 2 px (8-neighbourhood) of an edge pixel, background included.

Examples
--------
>>> from renderer.scene import parse_scene
>>> aa_label(parse_scene({"output": {"aa": "msaa"}})), aa_label(parse_scene({})), aa_label(parse_scene({"output": {"samples": 0, "aa": "msaa"}}))
('msaa samples=4', 'edge crease=60', 'none')
"""
from __future__ import annotations

import math

import numpy as np

from renderer.scene.shaders import SHADER

__all__ = ["EDGE_SIDE", "EDGE_RADIUS", "DEPTH_JUMP", "aa_label", "edge_factor", "edge_pixels", "geometric_edges",
           "EdgeTruths"]

EDGE_SIDE = 2048
EDGE_RADIUS = 2
DEPTH_JUMP = 0.02


def _dilate(mask, radius: int) -> np.ndarray:
    """``mask`` grown by ``radius`` pixels in the 8-neighbourhood."""
    m = np.asarray(mask, bool)
    for _ in range(int(radius)):
        p = np.pad(m, 1)
        m = np.logical_or.reduce([p[1 + dy:p.shape[0] - 1 + dy, 1 + dx:p.shape[1] - 1 + dx]
                                  for dy in (-1, 0, 1) for dx in (-1, 0, 1)])
    return m


def aa_label(scene) -> str:
    """The ``aa`` column: the method the scene is drawn with and its parameters."""
    from renderer.scene.effects import aa_method

    aa = aa_method(scene)
    if aa == "msaa":
        return f"msaa samples={scene.output.samples}"
    if aa == "edge":
        return f"edge crease={scene.style.crease_angle:g}"
    return "none"


def edge_factor(scene, *, max_side: int = EDGE_SIDE) -> int:
    """Magnification of the G-buffer the edges are found in: 4, less to keep a side within ``max_side``.

    >>> from renderer.scene import parse_scene
    >>> [edge_factor(parse_scene({"output": {"size": [s, s]}})) for s in (512, 1024, 4096)]
    [4, 2, 1]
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
    data["style"] = {**data["style"], "shader": SHADER.flat, "paper_texture": "none"}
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
    return _dilate(block, radius)


class EdgeTruths:
    """Edge masks per (size, camera, mesh, crease angle), computed once."""

    def __init__(self, renderer):
        from renderer.gpu.cache import PerObject

        self.renderer, self._per_mesh = renderer, PerObject()   # mesh object -> {key: mask}

    def mask(self, scene, *, mesh=None) -> np.ndarray:
        cache = self._per_mesh.get(mesh, dict)
        key = (scene.output.size, repr(scene.camera), scene.mesh, scene.style.crease_angle)
        if key not in cache:
            cache[key] = geometric_edges(self.renderer, scene, mesh=mesh)
        return cache[key]
