"""Render side of the accuracy-versus-time benchmark: sweep, scaling, effect cost, peer row.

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
    Seed-mode rows are compared with the array-mode truth: their error includes
    what the seed's 5-tile lookup changes.
ref_error
    Basic (Phong) rows only: the same mean against :func:`renderer.reference.shade_basic`
    in float64 from the GL G-buffer (pixels whose 3x3 neighbourhood is covered).
flicker
    :func:`renderer.turntable.excess_flicker` over a slow turntable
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

import statistics
import time

import numpy as np

__all__ = ["SUPERSAMPLE", "MAX_TRUTH_SIDE", "DEGREES_PER_FRAME", "COLUMNS", "base_scene", "config_name",
           "truth_scene", "truth_factor", "area_downsample", "coverage", "image_error", "reference_error",
           "Truths", "gl_frame", "flat_draw", "time_frames", "sweep_scenes", "run_sweep", "triangle_scaling",
           "pixel_scaling", "effect_scenes", "effect_cost", "headline", "peer_frame", "peer_ms"]

SUPERSAMPLE = 4
MAX_TRUTH_SIDE = 8192
DEGREES_PER_FRAME = 2.0
WINDOW = 8
COLUMNS = ("stage", "shader", "config", "error", "ms", "pareto", "renderer", "readback_ms", "gpu_ms", "flicker",
           "ref_error", "size", "samples", "filter", "mode", "lighting", "blend", "cpu", "gpu", "date")


def base_scene(*, size=512, samples=4, atlas_size=512, **changes):
    """The benchmark's teapot: camera at r = 3.2, uv scale 2, pen-and-ink array mode (defaults otherwise).

    Examples
    --------
    >>> s = base_scene(size=64, **{"style.shader": "basic"})
    >>> s.output.size, s.style.shader, s.camera.r
    ((64, 64), 'basic', 3.2)
    """
    from renderer.scene import parse_scene

    w, h = (size, size) if np.isscalar(size) else size
    scene = parse_scene({"camera": {"r": 3.2}, "style": {"uv_scale": 2.0, "atlas_size": atlas_size},
                         "output": {"size": [int(w), int(h)], "samples": samples}})
    return scene.replace(**changes) if changes else scene


def config_name(scene) -> str:
    """A readable string of the swept knobs.

    Examples
    --------
    >>> config_name(base_scene(size=256))
    'penink array trilinear blend fragment-lit msaa4 256x256'
    >>> config_name(base_scene(size=64, samples=0, **{"style.shader": "basic", "style.lighting": "vertex"}))
    'basic vertex-lit msaa0 64x64'
    """
    st, out = scene.style, scene.output
    parts = [st.shader]
    if st.shader == "penink":
        parts += [st.mode, st.filter] + (["blend" if st.blend else "no-blend"] if st.mode == "array" else [])
    if st.shader in ("basic", "toon", "penink"):
        parts.append(f"{st.lighting}-lit")
    parts += [f"msaa{out.samples}", f"{out.size[0]}x{out.size[1]}"]
    return " ".join(parts)


def truth_factor(scene, *, supersample=SUPERSAMPLE, max_side=MAX_TRUTH_SIDE) -> int:
    """Supersampling factor of the ground truth: ``supersample``, less if a side would pass ``max_side``.

    >>> truth_factor(base_scene(size=512)), truth_factor(base_scene(size=4096))
    (4, 2)
    """
    return max(1, min(int(supersample), int(max_side) // max(scene.output.size)))


def truth_scene(scene, *, factor=None):
    """The scene with ideal knobs (array, blend, aniso16, per-fragment lighting), ``factor`` x larger, no MSAA."""
    factor = truth_factor(scene) if factor is None else factor
    w, h = scene.output.size
    changes = {"output.size": [w * factor, h * factor], "output.samples": 0, "style.lighting": "fragment",
               "style.filter": "aniso16"}
    if scene.style.shader == "penink":
        changes.update({"style.mode": "array", "style.blend": True})
    return scene.replace(**changes)


def area_downsample(image, factor: int) -> np.ndarray:
    """Box mean over ``factor`` x ``factor`` blocks of an (H, W, C) uint8 image: float32 in [0, 1]."""
    a = np.asarray(image)
    h, w = a.shape[0] // factor, a.shape[1] // factor
    blocks = a[:h * factor, :w * factor].reshape(h, factor, w, factor, -1)
    return (blocks.sum(axis=(1, 3), dtype=np.uint32) / np.float32(255 * factor * factor)).astype(np.float32)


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
    from renderer import reference as ref

    g = renderer.gbuffer(scene, mesh=mesh)
    m, li = scene.material, scene.light
    color = ref.shade_basic(g["position"].astype(np.float64), g["normal"].astype(np.float64), eye=g["eye"],
                            light=g["light"][:3], light_w=g["light"][3], light_color=li.color,
                            global_ambient=li.ambient,
                            material=ref.Material(m.emissive, m.ambient, m.diffuse, m.specular, m.shininess))
    return image_error(image, color, coverage(g["mask"], dilate=-1))


class Truths:
    """Ground-truth images, turntables and coverage masks, computed once per scene and mesh."""

    def __init__(self, renderer, *, supersample=SUPERSAMPLE):
        self.renderer, self.supersample, self._cache = renderer, supersample, {}

    def _key(self, kind, scene, mesh, *extra):
        return (kind, repr(scene.to_dict()), id(mesh)) + extra

    def image(self, scene, *, mesh=None) -> np.ndarray:
        t = truth_scene(scene, factor=truth_factor(scene, supersample=self.supersample))
        key = self._key("image", t, mesh)
        if key not in self._cache:
            f = t.output.size[0] // scene.output.size[0]
            self._cache[key] = area_downsample(self.renderer.render(t, mesh=mesh), f)
        return self._cache[key]

    def turntable(self, scene, *, frames: int, degrees: float, mesh=None) -> list:
        from renderer.turntable import render_turntable

        t = truth_scene(scene, factor=truth_factor(scene, supersample=self.supersample))
        key = self._key("turntable", t, mesh, frames, degrees)
        if key not in self._cache:
            f = t.output.size[0] // scene.output.size[0]
            self._cache[key] = render_turntable(self.renderer, t, frames=frames, degrees=degrees, mesh=mesh,
                                                transform=lambda im: area_downsample(im, f))
        return self._cache[key]

    def mask(self, scene, *, mesh=None) -> np.ndarray:
        key = ("mask", scene.output.size, repr(scene.camera), scene.mesh, id(mesh))
        if key not in self._cache:
            self._cache[key] = coverage(self.renderer.gbuffer(scene, mesh=mesh)["mask"], dilate=1)
        return self._cache[key]


def flat_draw(renderer, scene, *, mesh=None):
    """Draw ``scene`` with ``shader = "flat"`` (the ink colour per fragment): the fill-rate floor.

    Same vertex stage, framebuffer, depth test and MSAA as the scene itself; returns the
    resolved framebuffer.
    """
    return renderer.draw(_flat_scene(scene), mesh=mesh)


@functools.lru_cache(maxsize=64)
def _flat_scene(scene):
    """The flat-colour twin of ``scene`` (cached: timing loops must not pay for scene validation)."""
    return scene.replace(**{"style.shader": "flat"})


def gl_frame(renderer, scene, *, mesh=None, draw=None):
    """A callable timing one frame: ``() -> (draw ms, readback ms, gpu ms or None)``.

    ``draw`` defaults to ``renderer.draw``; pass :func:`flat_draw` for the floor.
    """
    from renderer.pipeline import _make_current

    draw = draw or (lambda s, mesh=None: renderer.draw(s, mesh=mesh))
    ctx, state = renderer.ctx, {}
    if any(cpu in ctx.info["GL_RENDERER"].lower() for cpu in ("llvmpipe", "softpipe", "swrast")):
        state["query"] = None  # a CPU rasterizer's timer query does not time the deferred rasterization

    def frame():
        _make_current(ctx)
        if "query" not in state:
            try:
                state["query"] = ctx.query(time=True)
            except Exception:  # noqa: BLE001 - a driver without timer queries
                state["query"] = None
        q = state["query"]
        t0 = time.perf_counter()
        if q is not None:
            with q:
                fbo = draw(scene, mesh=mesh)
        else:
            fbo = draw(scene, mesh=mesh)
        ctx.finish()
        t1 = time.perf_counter()
        fbo.read(viewport=(0, 0) + tuple(scene.output.size), components=3, alignment=1)
        t2 = time.perf_counter()
        gpu = q.elapsed / 1e6 if q is not None else None
        return (t1 - t0) * 1e3, (t2 - t1) * 1e3, gpu

    return frame


def time_frames(frame_fns, *, frames: int, warmup: int = 2) -> list:
    """Medians ``{"ms", "readback_ms", "gpu_ms"}`` per callable; each round times every callable once in turn."""
    for fn in frame_fns:
        for _ in range(warmup):
            fn()
    samples = [[] for _ in frame_fns]
    for _ in range(frames):
        for i, fn in enumerate(frame_fns):
            samples[i].append(fn())
    out = []
    for s in samples:
        cols = list(zip(*s))
        out.append({k: None if any(x is None for x in v) else statistics.median(v)
                    for k, v in zip(("ms", "readback_ms", "gpu_ms"), cols)})
    return out


def sweep_scenes(*, quick: bool, size=None) -> list:
    """The swept configurations: filters x MSAA, lighting, blending, seed mode, Phong, toon, render sizes."""
    from renderer.scene import FILTERS

    size = size or (256 if quick else 512)
    scenes = []
    for samples in (0, 4):
        b = base_scene(size=size, samples=samples)
        scenes += [b.replace(**{"style.filter": f}) for f in FILTERS]
        scenes += [b.replace(**{"style.lighting": "vertex"}), b.replace(**{"style.blend": False}),
                   b.replace(**{"style.mode": "seed"}),
                   b.replace(**{"style.shader": "basic"}),
                   b.replace(**{"style.shader": "basic", "style.lighting": "vertex"})]
        if not quick:
            scenes.append(b.replace(**{"style.shader": "toon"}))
    sizes = (512,) if quick else (256, 1024, 2048)
    scenes += [base_scene(size=s, samples=4) for s in sizes if s != size]
    return scenes


def run_sweep(renderer, scenes, *, frames=5, turntable_frames=4, degrees_per_frame=DEGREES_PER_FRAME, mesh=None,
              info=None, log=None) -> list:
    """One row per scene: error, ref_error, flicker (accuracy) and ms, readback_ms, gpu_ms (time)."""
    from hatchgen.benchkit import mark_pareto
    from renderer.turntable import excess_flicker, render_turntable

    info = info or {}
    truths = Truths(renderer)
    times = time_frames([gl_frame(renderer, s, mesh=mesh) for s in scenes], frames=frames)
    rows = []
    for k, (scene, t) in enumerate(zip(scenes, times)):
        image = renderer.render(scene, mesh=mesh)
        error = image_error(image, truths.image(scene, mesh=mesh), truths.mask(scene, mesh=mesh))
        ref = reference_error(renderer, scene, image, mesh=mesh) if scene.style.shader == "basic" else None
        flick = None
        if turntable_frames >= 2:
            degrees = degrees_per_frame * turntable_frames
            test = render_turntable(renderer, scene, frames=turntable_frames, degrees=degrees, mesh=mesh)
            truth = truths.turntable(scene, frames=turntable_frames, degrees=degrees, mesh=mesh)
            flick = excess_flicker(test, truth, window=WINDOW)
        st = scene.style
        rows.append({"stage": "render", "shader": st.shader, "config": config_name(scene), "error": error,
                     "ref_error": ref, "flicker": flick, **t, "size": "x".join(map(str, scene.output.size)),
                     "samples": scene.output.samples, "filter": st.filter, "mode": st.mode, "lighting": st.lighting,
                     "blend": int(st.blend), **{c: info.get(c) for c in ("renderer", "cpu", "gpu", "date")}})
        if log:
            log(f"[{k + 1}/{len(scenes)}] {rows[-1]['config']}: error {error:.4f} ms {t['ms']:.2f}")
    return mark_pareto(rows, group_key="shader")


def _sphere(segments):
    from renderer.meshes.primitives import sphere

    return sphere(int(segments))


def triangle_scaling(renderer, scene, *, segments=(32, 56, 100, 178, 316, 562, 1000), frames=3) -> list:
    """Frame time of ``scene`` against triangle count: UV spheres of ``segments`` (about segments² faces)."""
    meshes = [_sphere(s) for s in segments]
    times = time_frames([gl_frame(renderer, scene, mesh=m) for m in meshes], frames=frames, warmup=1)
    rows = [{"section": "triangles", "x": int(m.faces.shape[0]), "config": config_name(scene), **t}
            for m, t in zip(meshes, times)]
    for m in meshes:  # drop the big buffers now
        key = id(m)
        if key in renderer._buffers:
            _, vbo, ibo, _ = renderer._buffers.pop(key)
            for vk in [k for k in renderer._vaos if k[0] == key]:
                renderer._vaos.pop(vk).release()
            vbo.release()
            ibo.release()
    return rows


def pixel_scaling(renderer, scene, *, sides=(256, 512, 1024, 2048, 4096), frames=3) -> list:
    """Frame time of ``scene`` against pixel count (square frames of ``sides``)."""
    scenes = [scene.replace(**{"output.size": [s, s]}) for s in sides]
    times = time_frames([gl_frame(renderer, s) for s in scenes], frames=frames, warmup=1)
    return [{"section": "pixels", "x": s * s, "config": config_name(sc), **t} for s, sc, t in zip(sides, scenes, times)]


def effect_scenes(scene) -> list:
    """(label, scene) pairs: everything on, then one effect off at a time, then all off."""
    off = [("highlights", {"style.highlights": False}), ("silhouettes", {"style.silhouettes": False}),
           ("blend", {"style.blend": False}), ("mipmap (bilinear)", {"style.filter": "bilinear"}),
           ("msaa", {"output.samples": 0}), ("fragment lighting (vertex)", {"style.lighting": "vertex"})]
    out = [("all on", scene)] + [(f"- {label}", scene.replace(**ch)) for label, ch in off]
    every = {}
    for _, ch in off:
        every.update(ch)
    return out + [("all off", scene.replace(**every))]


def effect_cost(renderer, scene, *, frames=5) -> list:
    """Rows: label, effects built, ms, readback_ms, x all-on; plus the flat-colour floor of the same mesh."""
    from renderer.scene import effects

    pairs = effect_scenes(scene)
    fns = [gl_frame(renderer, s) for _, s in pairs] + [gl_frame(renderer, scene, draw=lambda s, mesh=None:
                                                                 flat_draw(renderer, s, mesh=mesh))]
    times = time_frames(fns, frames=frames)
    rows = [{"section": "effects", "config": label, "effects": " ".join(sorted(effects(s))), **t}
            for (label, s), t in zip(pairs, times)]
    rows.append({"section": "effects", "config": "flat colour (fill-rate floor)", "effects": "-", **times[-1]})
    for r in rows:
        r["vs_all_on"] = r["ms"] / rows[0]["ms"]
    return rows


def peer_frame(scene, *, mesh):
    """pyrender (offscreen EGL) drawing ``mesh`` as ``scene`` frames it: ``(frame callable, release)``.

    pyrender always renders with 4x MSAA and reads colour and depth back, so its
    ``ms`` includes readback. Its ``release`` calls ``eglTerminate`` on the shared
    EGL display, which destroys every other context of the process: use it only
    in a process of its own (:func:`peer_ms`).
    """
    import os

    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    import pyrender
    import trimesh

    from renderer.camera import clip_planes
    from renderer.pipeline import camera_setup

    setup = camera_setup(scene)
    w, h = scene.output.size
    tm = trimesh.Trimesh(np.asarray(mesh.positions), np.asarray(mesh.faces), vertex_normals=np.asarray(mesh.normals),
                         process=False)
    world = pyrender.Scene(ambient_light=np.array([0.1, 0.1, 0.1]), bg_color=np.array([1.0, 1.0, 1.0, 1.0]))
    world.add(pyrender.Mesh.from_trimesh(tm, smooth=True))
    near, far = clip_planes(float(np.linalg.norm(setup["eye"])))
    world.add(pyrender.PerspectiveCamera(yfov=np.radians(scene.camera.fov), aspectRatio=w / h, znear=near, zfar=far),
              pose=np.linalg.inv(setup["view"]))
    pose = np.eye(4)
    pose[:3, 3] = setup["light"][:3]
    world.add(pyrender.PointLight(intensity=60.0), pose=pose)
    offscreen = pyrender.OffscreenRenderer(w, h)

    def frame():
        t0 = time.perf_counter()
        offscreen.render(world)
        return (time.perf_counter() - t0) * 1e3, None, None

    return frame, offscreen.delete


_PEER_SCRIPT = """
import json, sys
from renderer import bench as rb
from renderer.meshes import load_mesh
scene = rb.base_scene(size=(int(sys.argv[1]), int(sys.argv[2])), samples=4)
frame, release = rb.peer_frame(scene, mesh=load_mesh(scene.mesh.source, tessellation=scene.mesh.tessellation))
t = rb.time_frames([frame], frames=int(sys.argv[3]))[0]
import pyrender
print(json.dumps({"ms": t["ms"], "version": getattr(pyrender, "__version__", "?")}))
release()
"""


def peer_ms(*, size, frames: int, timeout: float = 300.0) -> dict:
    """Median pyrender frame ms (readback included) at ``size``, MSAA 4, timed in a subprocess.

    Returns ``{"ms", "version"}``; raises RuntimeError with the reason when pyrender cannot run.
    """
    import json
    import os
    import subprocess
    import sys

    env = dict(os.environ, PYOPENGL_PLATFORM="egl")
    try:
        res = subprocess.run([sys.executable, "-c", _PEER_SCRIPT, str(size[0]), str(size[1]), str(frames)],
                             capture_output=True, text=True, timeout=timeout, env=env, check=False)
    except subprocess.TimeoutExpired:
        raise RuntimeError(f"timed out after {timeout:g} s") from None
    lines = [ln for ln in res.stdout.splitlines() if ln.startswith("{")]
    if res.returncode != 0 or not lines:
        err = [ln for ln in res.stderr.strip().splitlines() if ln.strip()]
        raise RuntimeError(err[-1] if err else f"exit status {res.returncode}")
    return json.loads(lines[-1])


def headline(renderer, *, size=(1024, 1024), frames=7, peer=True, log=None) -> tuple:
    """Done-when figures at ``size``: pen-and-ink vs per-fragment Phong vs flat colour (MSAA 0 and 4) and pyrender.

    Returns ``(rows, notes)``; ``notes`` are the ratio sentences.
    """
    rows, fns, notes = [], [], []
    for samples in (4, 0):
        pen = base_scene(size=size, samples=samples)
        for label, s, draw in (("penink array trilinear blend silhouettes highlights", pen, None),
                               ("phong (basic, fragment-lit)", pen.replace(**{"style.shader": "basic"}), None),
                               ("flat colour", pen, lambda s, mesh=None: flat_draw(renderer, s, mesh=mesh))):
            rows.append({"section": "headline", "config": f"{label} msaa{samples}", "samples": samples})
            fns.append(gl_frame(renderer, s, draw=draw))
    for r, t in zip(rows, time_frames(fns, frames=frames)):
        r.update(t)
    peer_note = "pyrender: not run (--no-peer)"
    if peer:
        try:
            p = peer_ms(size=size, frames=frames)
            rows.append({"section": "headline", "samples": 4, "ms": p["ms"], "readback_ms": None, "gpu_ms": None,
                         "config": f"pyrender {p['version']} (PBR, msaa4, readback incl., own process)"})
            peer_note = None
        except Exception as exc:  # noqa: BLE001 - the peer row is optional
            peer_note = f"pyrender: not available here ({type(exc).__name__}: {exc})"
    for r in rows:
        total = r["ms"] + (r["readback_ms"] or 0.0)
        r["total_ms"], r["fps"] = total, 1e3 / r["ms"]
    w, h = size
    for samples in (4, 0):
        pen, phong, flat = [r for r in rows if r.get("samples") == samples and not r["config"].startswith("pyrender")]
        label = f"teapot penink {w}x{h}" + ("" if samples == 4 else f" msaa{samples}")
        notes.append(f"{label}: {pen['ms']:.2f} ms ({pen['fps']:.1f} fps) vs flat {flat['ms']:.2f} ms: ratio "
                     f"{pen['ms'] / flat['ms']:.2f} (msaa{samples}, wall time per frame); vs phong "
                     f"{phong['ms']:.2f} ms: ratio {pen['ms'] / phong['ms']:.2f}")
        if pen["gpu_ms"] is not None and flat["gpu_ms"] is not None and flat["gpu_ms"] > 0:
            notes[-1] += (f"; GPU timer: penink {pen['gpu_ms']:.3f} ms, flat {flat['gpu_ms']:.3f} ms, "
                          f"ratio {pen['gpu_ms'] / flat['gpu_ms']:.2f}")
    peer_rows = [r for r in rows if r["config"].startswith("pyrender")]
    if peer_rows:
        pen = next(r for r in rows if r.get("samples") == 4)
        notes.append(f"pyrender {w}x{h} msaa4 (readback included): {peer_rows[0]['ms']:.2f} ms vs penink "
                     f"{pen['total_ms']:.2f} ms incl. readback: pyrender / penink = "
                     f"{peer_rows[0]['ms'] / pen['total_ms']:.2f}")
    else:
        notes.append(peer_note)
    if log:
        for n in notes:
            log(n)
    return rows, notes
