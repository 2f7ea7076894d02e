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

__all__ = ["turntable_scenes", "iter_turntable", "render_turntable", "windowed_brightness", "flicker",
           "FlickerMeter", "excess_flicker", "frame_differences"]


def _check_frames(frames) -> None:
    from hatchgen.errors import InputError

    if not isinstance(frames, int) or frames < 1:
        raise InputError(f"{frames!r} is not a positive integer (allowed: 1, 2, ...)", keyword="frames")


def turntable_scenes(scene, *, frames: int, degrees: float = 360.0) -> list:
    """``frames`` copies of ``scene`` with the camera azimuth advanced by ``degrees / frames`` each.

    A full turn (360°) loops seamlessly: the frame after the last is the first.

    Examples
    --------
    >>> from renderer.scene import parse_scene
    >>> [round(s.camera.phi, 4) for s in turntable_scenes(parse_scene({}), frames=4)]
    [0.0, 1.5708, 3.1416, 4.7124]
    """
    _check_frames(frames)
    step = math.radians(float(degrees)) / frames
    phi0 = scene.camera.phi
    return [scene.replace(**{"camera.phi": phi0 + k * step}) for k in range(frames)]


def iter_turntable(renderer, scene, *, frames: int, degrees: float = 360.0, mesh=None, progress=None,
                   transform=None):
    """Render the turntable of ``scene`` with ``renderer``, yielding one (H, W, 3) uint8 frame at a time.

    Only the frame being handed over is alive: a caller that streams the frames (to a file and a
    :class:`FlickerMeter`) uses the same memory for 10 frames as for 10000. ``mesh`` replaces the
    scene's mesh; ``progress`` is an optional callable run once per frame (e.g. a tqdm ``update``);
    ``transform`` maps each frame before it is yielded (e.g. an area downsample of a supersampled frame).
    """
    _check_frames(frames)
    step = math.radians(float(degrees)) / frames
    phi0 = scene.camera.phi
    for k in range(frames):
        image = renderer.render(scene.replace(**{"camera.phi": phi0 + k * step}), mesh=mesh)
        yield transform(image) if transform is not None else image
        if progress is not None:
            progress()


def render_turntable(renderer, scene, *, frames: int, degrees: float = 360.0, mesh=None, progress=None,
                     transform=None) -> list:
    """Every frame of :func:`iter_turntable` in a list (for short sequences that are compared as a whole)."""
    return list(iter_turntable(renderer, scene, frames=frames, degrees=degrees, mesh=mesh, progress=progress,
                               transform=transform))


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


def _pairwise_sum(n: int, leaf: int):
    """Coroutine summing ``n`` values in numpy's pairwise order: it yields how many values it needs next,
    is sent them (a 1-D float64 array), and returns the sum numpy's ``add.reduce`` gives for all ``n``.

    numpy splits a run of more than 128 values at ``n2 = n // 2 - (n // 2) % 8`` and sums each half the
    same way; a run of at most ``leaf`` values is handed to ``np.add.reduce`` whole (same splits inside).
    """
    if n <= leaf:
        values = yield n
        return np.add.reduce(values)
    n2 = n // 2
    n2 -= n2 % 8
    left = yield from _pairwise_sum(n2, leaf)
    right = yield from _pairwise_sum(n - n2, leaf)
    return left + right


class FlickerMeter:
    """:func:`flicker` computed as frames arrive, equal to it bit for bit, keeping one frame's brightness.

    The mean of ``|Δ windowed brightness|`` over all frame pairs is summed in exactly the order numpy sums
    the (frames-1, h, w) difference array of :func:`flicker` (pairwise, see :func:`_pairwise_sum`), which
    needs the number of frames up front.

    Parameters
    ----------
    frames : int
        How many frames :meth:`add` will be given.
    window : int
        Block size of the windowed brightness.

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> seq = [rng.integers(0, 256, (40, 48, 3), dtype=np.uint8) for _ in range(5)]
    >>> meter = FlickerMeter(5, window=4)
    >>> for f in seq:
    ...     meter.add(f)
    >>> meter.value == flicker(seq, window=4)
    True
    """

    LEAF = 4096

    def __init__(self, frames: int, *, window: int = 8):
        self.frames, self.window = int(frames), int(window)
        self.count = 0
        self._previous = None
        self._pending: list = []
        self._pending_size = 0
        self._sum = None
        self._need = 0
        self._total = None
        self._n = 0

    def add(self, frame) -> None:
        """Take the next frame ((H, W, 3) uint8, like :func:`flicker`'s frames)."""
        if self.count >= self.frames:
            raise ValueError(f"FlickerMeter was told {self.frames} frames; frame {self.count + 1} is one too many")
        b = windowed_brightness(frame, window=self.window)
        if self._previous is not None:
            if self._sum is None:
                self._n = (self.frames - 1) * b.size
                self._sum = _pairwise_sum(self._n, self.LEAF)
                self._need = next(self._sum)
            self._feed(np.abs(b - self._previous).ravel())
        self._previous = b
        self.count += 1

    def _feed(self, values: np.ndarray) -> None:
        self._pending.append(values)
        self._pending_size += values.size
        while self._total is None and self._pending_size >= self._need:
            data = np.concatenate(self._pending) if len(self._pending) > 1 else self._pending[0]
            chunk, rest = data[:self._need], data[self._need:]
            self._pending, self._pending_size = ([rest] if rest.size else []), rest.size
            try:
                self._need = self._sum.send(np.ascontiguousarray(chunk))
            except StopIteration as done:
                self._total = done.value

    @property
    def value(self) -> float:
        """The flicker of the frames so far (all :attr:`frames` of them must have been added; 0 for < 2)."""
        if self.frames < 2:
            return 0.0
        if self.count != self.frames or self._total is None:
            raise ValueError(f"FlickerMeter has {self.count} of its {self.frames} frames")
        return float(self._total / self._n)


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
