"""Render benchmark costs: frame time against triangles and pixels, the cost of each effect, and the
headline figures (pen-and-ink against Phong, flat colour and pyrender). Timing rules as in
:mod:`renderer.bench.sweep`.
"""
from __future__ import annotations

import time

import numpy as np

from renderer.bench.sweep import base_scene, config_name, flat_draw
from renderer.bench.timing import gl_frame, time_frames
from renderer.scene.shaders import SHADER

__all__ = ["triangle_scaling", "pixel_scaling", "normal_split_scaling", "effect_scenes", "effect_cost", "headline",
           "peer_frame", "peer_ms"]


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
        renderer.forget(m)
    return rows


def normal_split_scaling(*, segments=(32, 100, 316, 1000), repeats=3) -> list:
    """One-off CPU cost of the crease-aware normals against triangle count (UV spheres of ``segments``).

    Per size, medians of ``repeats`` runs, in ms: ``ms`` (wall) and ``cpu_ms`` (process CPU time, steadier
    on a shared machine) of :func:`renderer.meshes.normals.crease_normals` alone; ``build_ms`` /
    ``build_cpu_ms`` = :func:`renderer.meshes.build_mesh` without normals (cleanup + split + box uv), against
    ``with_normals_ms`` / ``with_normals_cpu_ms`` = the same with the normals given (what a file with normals
    costs); ``view_ms`` = :func:`renderer.meshes.framing.default_view`. Config ``shared`` = indexed vertices,
    ``soup`` = every triangle on its own vertices (STL).
    """
    import statistics

    from renderer.meshes import build_mesh
    from renderer.meshes.framing import default_view
    from renderer.meshes.normals import crease_normals

    def medians(fn):
        wall, cpu = [], []
        for _ in range(repeats):
            t0, c0 = time.perf_counter(), time.process_time()
            fn()
            wall.append((time.perf_counter() - t0) * 1e3)
            cpu.append((time.process_time() - c0) * 1e3)
        return statistics.median(wall), statistics.median(cpu)

    warm = _sphere(8)   # imports (scipy.sparse.csgraph) and first-call costs outside the timings
    build_mesh(warm.positions, warm.faces)
    default_view(warm.positions, warm.faces, theta=1.2, phi=0.0)
    rows = []
    for s in segments:
        sphere = _sphere(s)
        for config in ("shared", "soup"):
            p, f = sphere.positions, sphere.faces
            n = sphere.normals
            if config == "soup":
                p, n, f = p[f].reshape(-1, 3), n[f].reshape(-1, 3), np.arange(3 * len(f)).reshape(-1, 3)
            row = {"section": "normal split", "x": int(len(f)), "config": config}
            row["ms"], row["cpu_ms"] = medians(lambda: crease_normals(p, f))
            row["build_ms"], row["build_cpu_ms"] = medians(lambda: build_mesh(p, f))
            row["with_normals_ms"], row["with_normals_cpu_ms"] = medians(lambda: build_mesh(p, f, normals=n))
            row["view_ms"] = medians(lambda: default_view(p, f, theta=1.2, phi=0.0))[0]
            rows.append(row)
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

    from renderer.scene.camera import clip_planes
    from renderer.gpu.pipeline import camera_setup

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
from renderer.bench.costs import peer_frame
from renderer.bench.sweep import base_scene
from renderer.bench.timing import time_frames
from renderer.meshes import load_mesh
scene = base_scene(size=(int(sys.argv[1]), int(sys.argv[2])), samples=4)
frame, release = peer_frame(scene, mesh=load_mesh(scene.mesh.source, tessellation=scene.mesh.tessellation))
t = time_frames([frame], frames=int(sys.argv[3]))[0]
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
                               ("phong (basic, fragment-lit)", pen.replace(**{"style.shader": SHADER.basic}), None),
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
