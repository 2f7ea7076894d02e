"""The one frame-timing helper of the benchmarks (``hatchrender bench``, ``bench/bench_shaders.py``).

``gl_frame(renderer, scene)`` is a callable that times one frame: ``Renderer.draw`` bounded by
``ctx.finish()``, then the RGB8 readback apart, and a GL timer query around the draw on a real GPU
(none on a CPU rasterizer, whose queries do not time its deferred rasterization).
``time_frames(callables, frames=...)`` warms each up, then interleaves rounds (each round times every
callable once in turn, so load drift hits them alike) and returns the medians.
"""
from __future__ import annotations

import statistics
import time

__all__ = ["gl_frame", "time_frames"]


def gl_frame(renderer, scene, *, mesh=None, draw=None):
    """A callable timing one frame: ``() -> (draw ms, readback ms, gpu ms or None)``.

    ``draw`` defaults to ``renderer.draw``; pass :func:`flat_draw` for the floor.
    """
    draw = draw or (lambda s, mesh=None: renderer.draw(s, mesh=mesh))
    ctx, state = renderer.ctx, {}
    if any(cpu in ctx.info["GL_RENDERER"].lower() for cpu in ("llvmpipe", "softpipe", "swrast")):
        state["query"] = None  # a CPU rasterizer's timer query does not time the deferred rasterization

    def frame():
        renderer.make_current()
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
