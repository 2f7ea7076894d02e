"""A frame's render targets: the colour framebuffers (MSAA draw + resolve), the float G-buffer, readback, release.

Targets are cached in a dict the :class:`~renderer.gpu.pipeline.Renderer` owns,
keyed ``("color", size, samples)`` -> ``(draw, resolve)`` (the same
framebuffer twice without MSAA) and ``("float", size)`` -> the G-buffer's framebuffer.
"""
from __future__ import annotations

import numpy as np

from hatchgen.errors import InputError

__all__ = ["check_samples", "color_targets", "gbuffer_target", "begin", "read_color", "read_planes",
           "release_framebuffers"]


def check_samples(ctx, samples: int) -> int:
    """The MSAA sample count to draw with (``[output].samples`` of 0 or 1: 0), within this GL's maximum."""
    samples = samples if samples > 1 else 0
    if samples > ctx.max_samples:
        raise InputError(f"[output].samples: {samples} exceeds this GL's maximum "
                         f"(allowed: 0..{ctx.max_samples})")
    return samples


def color_targets(ctx, cache: dict, size: tuple, samples: int) -> tuple:
    """``(draw, resolve)`` RGBA8 framebuffers of ``size``; with ``samples`` > 1 ``draw`` is multisampled."""
    key = ("color", size, samples)
    if key not in cache:
        if samples > 1:
            draw = ctx.framebuffer([ctx.renderbuffer(size, 4, samples=samples)],
                                   ctx.depth_renderbuffer(size, samples=samples))
            # colour only: resolving into a target with depth blits the depth too (2x the cost on llvmpipe)
            resolve = ctx.framebuffer([ctx.renderbuffer(size, 4)])
        else:
            draw = resolve = ctx.framebuffer([ctx.renderbuffer(size, 4)], ctx.depth_renderbuffer(size))
        cache[key] = (draw, resolve)
    return cache[key]


def gbuffer_target(ctx, cache: dict, size: tuple):
    """A framebuffer of three RGBA float32 textures and a depth buffer (no MSAA)."""
    key = ("float", size)
    if key not in cache:
        cache[key] = ctx.framebuffer([ctx.texture(size, 4, dtype="f4") for _ in range(3)],
                                     ctx.depth_renderbuffer(size))
    return cache[key]


def begin(ctx, fbo, size: tuple, clear: tuple) -> None:
    """Bind ``fbo`` over the whole ``size``, depth test on, no culling (two-sided), clear to ``clear`` and depth 1."""
    import moderngl

    fbo.use()
    ctx.viewport = (0, 0) + size
    ctx.enable(moderngl.DEPTH_TEST)
    ctx.disable(moderngl.CULL_FACE)
    fbo.clear(*clear, depth=1.0)


def read_color(fbo, size: tuple) -> np.ndarray:
    """The colour attachment as an (H, W, 3) uint8 array, row 0 at the top."""
    w, h = size
    data = fbo.read(viewport=(0, 0, w, h), components=3, alignment=1)
    return np.frombuffer(data, np.uint8).reshape(h, w, 3)[::-1].copy()


def read_planes(fbo, size: tuple, count: int) -> list:
    """The first ``count`` float attachments as (H, W, 4) float32 arrays (read-only views), row 0 at the top."""
    w, h = size
    return [np.frombuffer(fbo.read(components=4, attachment=i, dtype="f4"), np.float32).reshape(h, w, 4)[::-1]
            for i in range(count)]


def release_framebuffers(ctx, cache: dict, *, rebind_default: bool) -> None:
    """Release every framebuffer in ``cache`` and its attachments (each once, even if shared); the caller empties the dict.

    ``rebind_default``: bind the default framebuffer first (a context that outlives
    the renderer: releasing the bound framebuffer breaks moderngl's next ``use()``).
    """
    if cache and rebind_default:
        ctx.detect_framebuffer(0).use()
    fbos = {id(f): f for v in cache.values() for f in (v if isinstance(v, tuple) else (v,))}
    attachments = {id(a): a for fbo in fbos.values() for a in (*fbo.color_attachments, fbo.depth_attachment)
                   if a is not None}                        # an attachment may be shared (edge AA's nearest target)
    for fbo in fbos.values():
        fbo.release()
    for att in attachments.values():
        att.release()
