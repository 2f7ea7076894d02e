"""Turntable frames (the camera orbits the mesh about the Y axis) and a temporal flicker metric.

Flicker is measured on *windowed brightness*: :func:`hatchgen.pixels.brightness`
(Rec. 601 luma, in [0, 1]) averaged over ``window`` x ``window`` pixel blocks, so that hatching
strokes moving smoothly across a block do not count, while tones that pop,
crawl or shimmer between frames do.

- :func:`flicker` of a frame sequence = mean over consecutive frame pairs of the
  mean ``|Δ windowed brightness|``: 0 for a static scene, > 0 when anything moves.
- :func:`excess_flicker` of a sequence against a ground-truth sequence of the
  same turntable = mean ``|Δ_test − Δ_truth|``: the frame-to-frame change that the
  true motion does not explain (0 when the sequence changes exactly as the
  truth does). The render benchmark reports this as its ``flicker`` column.

Examples
--------
>>> import numpy as np
>>> still = [np.full((16, 16, 3), 128, np.uint8)] * 3
>>> flicker(still)
0.0
>>> moving = [np.full((16, 16, 3), v, np.uint8) for v in (0, 51, 102)]
>>> round(flicker(moving), 6)
0.2
>>> round(excess_flicker(moving, moving), 6)
0.0
"""
from __future__ import annotations

import math

import numpy as np

from hatchgen.pixels import block_mean, brightness

__all__ = ["turntable_scenes", "render_turntable", "windowed_brightness", "flicker", "excess_flicker",
           "frame_differences"]


def turntable_scenes(scene, *, frames: int, degrees: float = 360.0) -> list:
    """``frames`` copies of ``scene`` with the camera azimuth advanced by ``degrees / frames`` each.

    A full turn (360°) loops seamlessly: the frame after the last is the first.

    Examples
    --------
    >>> from renderer.scene import parse_scene
    >>> [round(s.camera.phi, 4) for s in turntable_scenes(parse_scene({}), frames=4)]
    [0.0, 1.5708, 3.1416, 4.7124]
    """
    from hatchgen.errors import InputError

    if not isinstance(frames, int) or frames < 1:
        raise InputError(f"{frames!r} is not a positive integer (allowed: 1, 2, ...)", keyword="frames")
    step = math.radians(float(degrees)) / frames
    phi0 = scene.camera.phi
    return [scene.replace(**{"camera.phi": phi0 + k * step}) for k in range(frames)]


def render_turntable(renderer, scene, *, frames: int, degrees: float = 360.0, mesh=None, progress=None,
                     transform=None) -> list:
    """Render the turntable of ``scene`` with ``renderer``: a list of (H, W, 3) uint8 frames.

    ``mesh`` replaces the scene's mesh; ``progress`` is an optional callable run once per
    frame (e.g. a tqdm ``update``); ``transform`` maps each frame before it is kept
    (e.g. an area downsample of a supersampled frame).
    """
    images = []
    for s in turntable_scenes(scene, frames=frames, degrees=degrees):
        image = renderer.render(s, mesh=mesh)
        images.append(transform(image) if transform is not None else image)
        if progress is not None:
            progress()
    return images


def windowed_brightness(frame, *, window: int = 8) -> np.ndarray:
    """Luminance in [0, 1] averaged over ``window`` x ``window`` blocks (edge pixels beyond whole blocks dropped).

    ``frame`` is (H, W, 3) uint8 or float in [0, 1], or (H, W) luminance.

    Examples
    --------
    >>> f = np.zeros((4, 4, 3), np.uint8); f[:2, :2] = 255
    >>> windowed_brightness(f, window=2).round(6).tolist()
    [[1.0, 0.0], [0.0, 0.0]]
    """
    a = brightness(frame)
    w = max(1, min(int(window), a.shape[0], a.shape[1]))
    return block_mean(a, w)


def frame_differences(frames, *, window: int = 8) -> np.ndarray:
    """Consecutive differences of windowed brightness: (F-1, h, w) float64 (empty for < 2 frames)."""
    b = np.stack([windowed_brightness(f, window=window) for f in frames]) if len(frames) else np.zeros((0, 1, 1))
    return np.diff(b, axis=0)


def flicker(frames, *, window: int = 8) -> float:
    """Mean ``|Δ windowed brightness|`` between consecutive frames, in [0, 1] (0 for < 2 frames)."""
    d = frame_differences(frames, window=window)
    return float(np.abs(d).mean()) if d.size else 0.0


def excess_flicker(frames, truth_frames, *, window: int = 8) -> float:
    """Mean ``|Δ_frames − Δ_truth|``: frame-to-frame change not explained by the true motion.

    ``truth_frames`` are frames of the same turntable at the same size (e.g.
    supersampled renders area-downsampled to that size).

    Examples
    --------
    >>> a = [np.full((8, 8, 3), v, np.uint8) for v in (0, 255, 0)]
    >>> b = [np.full((8, 8, 3), 0, np.uint8)] * 3
    >>> excess_flicker(a, b, window=4), excess_flicker(b, b, window=4)
    (1.0, 0.0)
    """
    if len(frames) != len(truth_frames):
        raise ValueError(f"frames and truth_frames differ in length: {len(frames)} vs {len(truth_frames)}")
    d = frame_differences(frames, window=window)
    t = frame_differences(truth_frames, window=window)
    if d.shape != t.shape:
        raise ValueError(f"frame sizes differ: {d.shape} vs {t.shape}")
    return float(np.abs(d - t).mean()) if d.size else 0.0
