"""Render side of the accuracy-versus-time benchmark: the knob sweep (scaling, effect cost and the
peer row are in :mod:`renderer.bench.costs`).

Definitions (every number in the files follows these):

ground truth
    The same scene with every swept knob at its ideal setting: array mode, tone
    blending on, anisotropic 16 filtering, per-fragment lighting, rendered at
    ``SUPERSAMPLE`` (4) times the width and height without MSAA and
    area-downsampled (box mean of 4x4 pixels) to the frame size. The factor drops
    to keep the truth within ``MAX_TRUTH_SIDE`` (8192) pixels a side.
error
    Mean absolute difference, in [0, 1], between the frame (RGB8 / 255) and the
    ground truth, averaged over colour channels and over the covered pixels (the
    G-buffer's coverage, dilated by one pixel so anti-aliased silhouettes count).
edge_error, aa
    The same mean over the pixels within 2 px of a geometric edge of the scene, and
    the anti-aliasing method with its parameters (:mod:`renderer.bench.edges`).
    Seed-mode rows are compared with the array-mode truth: their error includes
    what the seed's 5-tile lookup changes.
ref_error
    Basic (Phong) rows only: the same mean against :func:`renderer.measure.reference.shade_basic`
    in float64 from the GL G-buffer (pixels whose 3x3 neighbourhood is covered).
flicker
    :func:`renderer.measure.turntable.excess_flicker` over a slow turntable
    (``DEGREES_PER_FRAME`` = 2° a frame) against the ground-truth turntable:
    frame-to-frame change of 8x8-windowed brightness not explained by the motion.
ms
    Median wall time of one frame (``Renderer.draw`` bounded by ``ctx.finish()``)
    after warm-up; rounds interleave all configurations (each round times one frame
    of every configuration in turn) so load drift hits them alike.
    ``readback_ms``: the median of the RGB8 ``glReadPixels`` that follows, timed
    apart. ``gpu_ms``: a GL timer query around the draw, on a real GPU only (left
    empty on llvmpipe, whose queries do not time its deferred rasterization).

Examples
--------
>>> import numpy as np
>>> area_downsample(np.full((8, 8, 3), 255, np.uint8), 4).shape
(2, 2, 3)
>>> image_error(np.zeros((2, 2, 3), np.uint8), np.ones((2, 2, 3)), np.array([[True, False], [False, False]]))
1.0
"""
from __future__ import annotations

import functools

import numpy as np

from renderer.bench.timing import gl_frame, time_frames
from renderer.scene.shaders import REGISTRY, SHADER

__all__ = ["SUPERSAMPLE", "MAX_TRUTH_SIDE", "DEGREES_PER_FRAME", "COLUMNS", "base_scene", "config_name",
           "truth_scene", "truth_factor", "area_downsample", "coverage", "image_error", "reference_error",
           "Truths", "flat_draw", "sweep_scenes", "run_sweep"]

SUPERSAMPLE = 4
MAX_TRUTH_SIDE = 8192
DEGREES_PER_FRAME = 2.0
WINDOW = 8
COLUMNS = ("stage", "shader", "config", "error", "ms", "pareto", "renderer", "aa", "edge_error", "readback_ms", "gpu_ms",
           "flicker", "ref_error", "size", "samples", "filter", "mode", "lighting", "blend", "cpu", "gpu", "date")


def base_scene(*, size=512, samples=4, aa="msaa", atlas_size=512, **changes):
    """The benchmark's teapot: camera at r = 3.2, uv scale 2, pen-and-ink array mode, ``[output].aa = aa``.

    Examples
    --------
    >>> s = base_scene(size=64, **{"style.shader": "basic"})
    >>> s.output.size, s.style.shader, s.camera.r
    ((64, 64), 'basic', 3.2)
    """
    from renderer.scene import parse_scene

    w, h = (size, size) if np.isscalar(size) else size
    scene = parse_scene({"camera": {"r": 3.2}, "style": {"uv_scale": 2.0, "atlas_size": atlas_size},
                         "output": {"size": [int(w), int(h)], "samples": samples, "aa": aa}})
    return scene.replace(**changes) if changes else scene


def config_name(scene) -> str:
    """A readable string of the swept knobs.

    Examples
    --------
    >>> config_name(base_scene(size=256))
    'penink array trilinear blend fragment-lit msaa4 256x256'
    >>> config_name(base_scene(size=64, samples=0, **{"style.shader": "basic", "style.lighting": "vertex"}))
    'basic vertex-lit msaa0 64x64'
    >>> config_name(base_scene(size=64, aa="edge", **{"style.shader": "toon"}))
    'toon fragment-lit edge-aa 64x64'
    """
    from renderer.scene.effects import aa_method

    st, out = scene.style, scene.output
    parts = [st.shader]
    shader = REGISTRY[st.shader]
    if shader.can("ATLAS_MODES"):
        parts += [st.mode, st.filter] + (["blend" if st.blend else "no-blend"] if st.mode == "array" else [])
    if shader.lit and not shader.per_fragment:  # the lighting knob matters
        parts.append(f"{st.lighting}-lit")
    aa = aa_method(scene)
    parts += ["edge-aa" if aa == "edge" else f"msaa{out.samples if aa == 'msaa' else 0}", f"{out.size[0]}x{out.size[1]}"]
    return " ".join(parts)


def truth_factor(scene, *, supersample=SUPERSAMPLE, max_side=MAX_TRUTH_SIDE) -> int:
    """Supersampling factor of the ground truth: ``supersample``, less if a side would pass ``max_side``.

    >>> truth_factor(base_scene(size=512)), truth_factor(base_scene(size=4096))
    (4, 2)
    """
    return max(1, min(int(supersample), int(max_side) // max(scene.output.size)))


def truth_scene(scene, *, factor=None):
    """The scene with ideal knobs (array, blend, aniso16, per-fragment lighting), ``factor`` x larger, no anti-aliasing.

    The same for every ``[output].aa``: each anti-aliasing method is measured against one truth.
    """
    factor = truth_factor(scene) if factor is None else factor
    w, h = scene.output.size
    changes = {"output.size": [w * factor, h * factor], "output.samples": 0, "output.aa": "none",
               "style.lighting": "fragment", "style.filter": "aniso16"}
    if REGISTRY[scene.style.shader].can("ATLAS_MODES"):
        changes.update({"style.mode": "array", "style.blend": True})
    return scene.replace(**changes)


def area_downsample(image, factor: int) -> np.ndarray:
    """Box mean over ``factor`` x ``factor`` blocks of an (H, W, C) uint8 image: float32 in [0, 1]."""
    from hatchgen.pixels import block_sum

    sums = block_sum(image, factor, dtype=np.uint32)
    return (sums / np.float32(255 * factor * factor)).astype(np.float32)


def coverage(mask, *, dilate: int = 1) -> np.ndarray:
    """``mask`` grown by ``dilate`` pixels (8-neighbourhood), or shrunk when ``dilate`` < 0.

    >>> m = np.zeros((5, 5), bool); m[2, 2] = True
    >>> int(coverage(m).sum()), int(coverage(coverage(m), dilate=-1).sum())
    (9, 1)
    """
    m = np.asarray(mask, bool)
    grow = dilate > 0
    for _ in range(abs(int(dilate))):
        p = np.pad(m, 1, constant_values=not grow)
        stack = [p[1 + dy:p.shape[0] - 1 + dy, 1 + dx:p.shape[1] - 1 + dx] for dy in (-1, 0, 1) for dx in (-1, 0, 1)]
        m = np.logical_or.reduce(stack) if grow else np.logical_and.reduce(stack)
    return m


def image_error(image, truth, mask) -> float:
    """Mean |image/255 − truth| over channels and the pixels of ``mask`` (``image`` uint8, ``truth`` in [0, 1])."""
    a = np.asarray(image, np.float32) / 255.0 if np.asarray(image).dtype == np.uint8 else np.asarray(image, np.float32)
    m = np.asarray(mask, bool)
    if not m.any():
        return float("nan")
    return float(np.abs(a[m] - np.asarray(truth, np.float32)[m]).mean())


def reference_error(renderer, scene, image, *, mesh=None) -> float:
    """Basic shader: mean |image − float64 reference shading| over pixels whose 3x3 neighbourhood is covered."""
    from renderer.measure import reference as ref

    g = renderer.gbuffer(scene, mesh=mesh)
    m, li = scene.material, scene.light
    color = ref.shade_basic(g["position"].astype(np.float64), g["normal"].astype(np.float64), eye=g["eye"],
                            light=g["light"][:3], light_w=g["light"][3], light_color=li.color,
                            global_ambient=li.ambient,
                            material=ref.Material(m.emissive, m.ambient, m.diffuse, m.specular, m.shininess))
    return image_error(image, color, coverage(g["mask"], dilate=-1))


class Truths:
    """Ground-truth images, turntables and coverage masks, computed once per scene and mesh (the mesh object
    itself: a cache per mesh, renderer.gpu.cache.PerObject)."""

    def __init__(self, renderer, *, supersample=SUPERSAMPLE):
        from renderer.gpu.cache import PerObject

        self.renderer, self.supersample, self._per_mesh = renderer, supersample, PerObject()

    def _entry(self, mesh, key, make):
        cache = self._per_mesh.get(mesh, dict)
        if key not in cache:
            cache[key] = make()
        return cache[key]

    def image(self, scene, *, mesh=None) -> np.ndarray:
        t = truth_scene(scene, factor=truth_factor(scene, supersample=self.supersample))
        f = t.output.size[0] // scene.output.size[0]
        return self._entry(mesh, ("image", repr(t.to_dict())),
                           lambda: area_downsample(self.renderer.render(t, mesh=mesh), f))

    def turntable(self, scene, *, frames: int, degrees: float, mesh=None) -> list:
        from renderer.measure.turntable import render_turntable

        t = truth_scene(scene, factor=truth_factor(scene, supersample=self.supersample))
        f = t.output.size[0] // scene.output.size[0]
        return self._entry(mesh, ("turntable", repr(t.to_dict()), frames, degrees),
                           lambda: render_turntable(self.renderer, t, frames=frames, degrees=degrees, mesh=mesh,
                                                    transform=lambda im: area_downsample(im, f)))

    def mask(self, scene, *, mesh=None) -> np.ndarray:
        return self._entry(mesh, ("mask", scene.output.size, repr(scene.camera), scene.mesh),
                           lambda: coverage(self.renderer.gbuffer(scene, mesh=mesh)["mask"], dilate=1))


def flat_draw(renderer, scene, *, mesh=None):
    """Draw ``scene`` with ``shader = "flat"`` (the ink colour per fragment): the fill-rate floor.

    Same vertex stage, framebuffer, depth test and MSAA as the scene itself; returns the
    resolved framebuffer.
    """
    return renderer.draw(_flat_scene(scene), mesh=mesh)


@functools.lru_cache(maxsize=64)
def _flat_scene(scene):
    """The flat-colour twin of ``scene`` (cached: timing loops must not pay for scene validation)."""
    return scene.replace(**{"style.shader": SHADER.flat})


def sweep_scenes(*, quick: bool, size=None) -> list:
    """The swept configurations: filters x MSAA, lighting, blending, seed mode, Phong, toon, edge AA, render sizes."""
    from renderer.scene import FILTERS

    size = size or (256 if quick else 512)
    scenes = []
    for samples in (0, 4):
        b = base_scene(size=size, samples=samples)
        scenes += [b.replace(**{"style.filter": f}) for f in FILTERS]
        scenes += [b.replace(**{"style.lighting": "vertex"}), b.replace(**{"style.blend": False}),
                   b.replace(**{"style.mode": "seed"}),
                   b.replace(**{"style.shader": SHADER.basic}),
                   b.replace(**{"style.shader": SHADER.basic, "style.lighting": "vertex"})]
        scenes.append(b.replace(**{"style.shader": SHADER.toon}))
    edge = base_scene(size=size, aa="edge")        # edge anti-aliasing: shaded once, feature edges resolved
    scenes += [edge, edge.replace(**{"style.filter": "aniso4"}), edge.replace(**{"style.shader": SHADER.basic}),
               edge.replace(**{"style.shader": SHADER.toon})]
    sizes = (512,) if quick else (256, 1024, 2048)
    scenes += [base_scene(size=s, samples=4) for s in sizes if s != size]
    return scenes


def run_sweep(renderer, scenes, *, frames=5, turntable_frames=4, degrees_per_frame=DEGREES_PER_FRAME, mesh=None,
              info=None, log=None) -> list:
    """One row per scene: error, edge_error, ref_error, flicker (accuracy) and ms, readback_ms, gpu_ms (time)."""
    from hatchgen.benchkit import mark_pareto
    from renderer.bench.edges import EdgeTruths, aa_label
    from renderer.measure.turntable import excess_flicker, render_turntable

    info = info or {}
    truths, edges = Truths(renderer), EdgeTruths(renderer)
    times = time_frames([gl_frame(renderer, s, mesh=mesh) for s in scenes], frames=frames)
    rows = []
    for k, (scene, t) in enumerate(zip(scenes, times)):
        image = renderer.render(scene, mesh=mesh)
        truth = truths.image(scene, mesh=mesh)
        error = image_error(image, truth, truths.mask(scene, mesh=mesh))
        edge_error = image_error(image, truth, edges.mask(scene, mesh=mesh))
        ref = reference_error(renderer, scene, image, mesh=mesh) if scene.style.shader == SHADER.basic else None
        flick = None
        if turntable_frames >= 2:
            degrees = degrees_per_frame * turntable_frames
            test = render_turntable(renderer, scene, frames=turntable_frames, degrees=degrees, mesh=mesh)
            truth = truths.turntable(scene, frames=turntable_frames, degrees=degrees, mesh=mesh)
            flick = excess_flicker(test, truth, window=WINDOW)
        st = scene.style
        rows.append({"stage": "render", "shader": st.shader, "config": config_name(scene), "error": error,
                     "aa": aa_label(scene), "edge_error": edge_error, "ref_error": ref, "flicker": flick, **t, "size": "x".join(map(str, scene.output.size)),
                     "samples": scene.output.samples, "filter": st.filter, "mode": st.mode, "lighting": st.lighting,
                     "blend": int(st.blend), **{c: info.get(c) for c in ("renderer", "cpu", "gpu", "date")}})
        if log:
            log(f"[{k + 1}/{len(scenes)}] {rows[-1]['config']}: error {error:.4f} edge_error {edge_error:.4f} "
                f"ms {t['ms']:.2f}")
    return mark_pareto(rows, group_key="shader")
