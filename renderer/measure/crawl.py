"""Motion-compensated turntable flicker: how much the strokes crawl on the surface (numpy, no GL).

The plain flicker (:func:`renderer.measure.turntable.flicker`) compares consecutive frames pixel block
by pixel block, so it counts the object's own motion on screen (silhouettes and shading moving
across the blocks) as flicker, whatever the strokes do. Here frame ``k`` is first **warped onto frame
k+1** with the exact geometry: every covered pixel of frame k+1 knows its object-space position (the
G-buffer, :meth:`renderer.gpu.pipeline.Renderer.gbuffer`), which frame k's view-projection matrix maps
to the sub-pixel point where frame k saw the same surface point; frame k's brightness is sampled
there (bilinearly). Only pixels **visible in both** frames count: covered in k+1, and frame k's
nearest pixel there sees the same surface point (its position within ``tolerance`` pixel footprints)
and so do its four bilinear neighbours. What is left of the difference is what moved *on the
surface*: strokes crawling or popping, plus the view-dependent shading (highlight, edge ramp), which
a stroke-free Phong render of the same turntable shows alone.

Definitions
-----------
warp
    For pixel p of frame b with object position X: clip = VP_a [X, 1]; the point of frame a is
    ``x = (clip.x / clip.w + 1) W / 2 - 1/2``, ``y = (1 - clip.y / clip.w) H / 2 - 1/2`` (row 0 at top).
compensated flicker of a pair
    Over the ``window`` x ``window`` blocks of frame b whose pixels are all visible in both frames, the
    mean ``|block mean of frame b - block mean of warped frame a|`` (the plain flicker's blocks, with the
    motion taken out).
compensated flicker of a turntable
    The mean over consecutive pairs (block counts as weights).

Examples
--------
A frame compared with itself through the identity view: nothing moved, nothing crawled.

>>> h = w = 16
>>> ys, xs = np.mgrid[0:h, 0:w]
>>> vp = np.eye(4)
>>> pos = np.stack([(xs + 0.5) / w * 2 - 1, 1 - (ys + 0.5) / h * 2, np.zeros((h, w))], -1)
>>> img = (xs % 4 < 2).astype(float)
>>> mask = np.ones((h, w), bool)
>>> pair_difference(img, img, pos, mask, pos, mask, vp, window=4)["difference"]
0.0
"""
from __future__ import annotations

import numpy as np

from hatchgen.pixels import block_sum, brightness

__all__ = ["project", "visible_in_both", "warp", "pair_residuals", "pair_difference", "compensated_flicker",
           "compensated_excess", "turntable_geometry"]


def project(position, view_projection, size) -> np.ndarray:
    """Pixel coordinates (..., 2) as (x, y), row 0 at the top, of object positions (..., 3) seen through
    ``view_projection`` (4 x 4, clip = M [X, 1]) in a frame of ``size`` (W, H)."""
    p = np.asarray(position, np.float64)
    m = np.asarray(view_projection, np.float64)
    clip = p @ m[:3, :3].T + m[:3, 3]
    wclip = p @ m[3, :3] + m[3, 3]
    wclip = np.where(np.abs(wclip) > 1e-12, wclip, 1e-12)
    w, h = size
    x = (clip[..., 0] / wclip + 1.0) * (w / 2.0) - 0.5
    y = (1.0 - clip[..., 1] / wclip) * (h / 2.0) - 0.5
    return np.stack([x, y], -1)


def _footprint(position, mask) -> float:
    """Median object-space distance between horizontally neighbouring covered pixels."""
    p = np.asarray(position, np.float64)
    both = mask[:, 1:] & mask[:, :-1]
    if not both.any():
        return 0.0
    return float(np.median(np.linalg.norm(p[:, 1:] - p[:, :-1], axis=-1)[both]))


def visible_in_both(coords, position_b, mask_b, position_a, mask_a, *, tolerance=3.0) -> np.ndarray:
    """(H, W) bool: pixels of frame b whose surface point frame a also sees, at ``coords`` (from
    :func:`project`), checked at the four pixels around it (so the bilinear sample sees only that surface)."""
    ha, wa = mask_a.shape
    limit = tolerance * max(_footprint(position_a, mask_a), 1e-12)
    x, y = coords[..., 0], coords[..., 1]
    ok = np.asarray(mask_b, bool) & (x >= 0) & (y >= 0) & (x <= wa - 1) & (y <= ha - 1)
    x0 = np.clip(np.floor(x).astype(np.int64), 0, wa - 1)
    y0 = np.clip(np.floor(y).astype(np.int64), 0, ha - 1)
    pb = np.asarray(position_b, np.float64)
    for ys in (y0, np.minimum(y0 + 1, ha - 1)):
        for xs in (x0, np.minimum(x0 + 1, wa - 1)):
            ok &= mask_a[ys, xs]
            ok &= np.linalg.norm(position_a[ys, xs] - pb, axis=-1) <= limit
    return ok


def warp(image_a, coords) -> np.ndarray:
    """``image_a`` (H, W) sampled bilinearly at ``coords`` (..., 2) = (x, y) (clamped to the frame)."""
    a = np.asarray(image_a, np.float64)
    h, w = a.shape
    x = np.clip(coords[..., 0], 0.0, w - 1.0)
    y = np.clip(coords[..., 1], 0.0, h - 1.0)
    x0 = np.minimum(np.floor(x).astype(np.int64), w - 1)
    y0 = np.minimum(np.floor(y).astype(np.int64), h - 1)
    x1, y1 = np.minimum(x0 + 1, w - 1), np.minimum(y0 + 1, h - 1)
    fx, fy = x - x0, y - y0
    top = a[y0, x0] * (1 - fx) + a[y0, x1] * fx
    bottom = a[y1, x0] * (1 - fx) + a[y1, x1] * fx
    return top * (1 - fy) + bottom * fy


def pair_residuals(image_pairs, position_a, mask_a, position_b, mask_b, view_projection_a, *, window=8,
                   tolerance=3.0) -> tuple:
    """Block residuals of frame pairs that share one geometry: ``([residual, ...], full)``, each
    (H // window, W // window).

    ``image_pairs`` is a sequence of ``(image_a, image_b)`` seen through the same two frames (e.g. a
    render and its ground truth); the warp and the visibility test (module docstring) are computed once.
    ``residual`` is the block mean of ``image b - warped image a`` (0 where not visible in both), ``full``
    marks the blocks whose pixels are all visible in both frames; only those count. Images are (H, W)
    brightness in [0, 1] (or frames :func:`hatchgen.pixels.brightness` accepts).
    """
    ha, wa = np.asarray(mask_a).shape
    h, w = np.asarray(mask_b).shape
    coords = project(position_b, view_projection_a, (wa, ha))
    valid = visible_in_both(coords, position_b, mask_b, position_a, mask_a, tolerance=tolerance)
    hb, wb = h // window * window, w // window * window
    full = block_sum(valid[:hb, :wb].astype(np.float64), window) == window * window
    residuals = []
    for image_a, image_b in image_pairs:
        warped = np.where(valid, warp(brightness(image_a), coords), 0.0)
        b = np.where(valid, brightness(image_b), 0.0)
        residuals.append(block_sum(b[:hb, :wb] - warped[:hb, :wb], window) / (window * window))
    return residuals, full


def pair_difference(image_a, image_b, position_a, mask_a, position_b, mask_b, view_projection_a, *,
                    window=8, tolerance=3.0) -> dict:
    """Compensated flicker of one frame pair (module docstring): ``difference`` and ``blocks`` (the count).

    Images are (H, W) brightness in [0, 1] (or frames :func:`hatchgen.pixels.brightness` accepts).
    """
    (residual,), full = pair_residuals([(image_a, image_b)], position_a, mask_a, position_b, mask_b,
                                       view_projection_a, window=window, tolerance=tolerance)
    if not full.any():
        return {"difference": 0.0, "blocks": 0}
    return {"difference": float(np.abs(residual[full]).mean()), "blocks": int(full.sum())}


def compensated_flicker(frames, positions, masks, view_projections, *, window=8, tolerance=3.0) -> float:
    """Mean compensated flicker over consecutive pairs of a turntable (block counts as weights).

    ``frames`` (H, W, 3) uint8 or (H, W) brightness; ``positions`` (H, W, 3) object positions, ``masks``
    (H, W) bool and ``view_projections`` (4, 4) per frame (from :meth:`Renderer.gbuffer`). 0 for < 2 frames.
    """
    total, blocks = 0.0, 0
    for k in range(len(frames) - 1):
        d = pair_difference(frames[k], frames[k + 1], positions[k], masks[k], positions[k + 1], masks[k + 1],
                            view_projections[k], window=window, tolerance=tolerance)
        total += d["difference"] * d["blocks"]
        blocks += d["blocks"]
    return total / blocks if blocks else 0.0


def compensated_excess(frames, truth_frames, positions, masks, view_projections, *, window=8,
                       tolerance=3.0) -> float:
    """Mean ``|residual of frames - residual of truth_frames|`` over the blocks visible in both frames of
    each consecutive pair (block counts as weights): what the rendering adds *on the surface* beyond the
    truth's own change there (its highlight and edge ramp moving, its shading turning with the light).

    ``truth_frames`` are the same turntable rendered ideally (e.g. supersampled, area-downsampled to the
    frames' size); both share one geometry (``positions``, ``masks``, ``view_projections`` per frame, from
    :meth:`Renderer.gbuffer`). A rendering that differs from the truth by a pattern fixed on the surface
    (another stroke drawing, a steady tone offset) scores 0; strokes that crawl, pop or shimmer do not.
    0 for < 2 frames.

    Examples
    --------
    A steady offset from the truth is not flicker; a pattern that moves with the screen is:

    >>> h = w = 16
    >>> ys, xs = np.mgrid[0:h, 0:w]
    >>> pos = np.stack([(xs + 0.5) / w * 2 - 1, 1 - (ys + 0.5) / h * 2, np.zeros((h, w))], -1)
    >>> truth = [np.full((h, w), 0.5)] * 2
    >>> geometry = ([pos] * 2, [np.ones((h, w), bool)] * 2, [np.eye(4)] * 2)
    >>> compensated_excess([np.full((h, w), 0.7)] * 2, truth, *geometry, window=4)
    0.0
    >>> moving = [(xs // 4 % 2).astype(float), ((xs + 4) // 4 % 2).astype(float)]
    >>> compensated_excess(moving, truth, *geometry, window=4)
    1.0
    """
    if len(frames) != len(truth_frames):
        raise ValueError(f"frames and truth_frames differ in length: {len(frames)} vs {len(truth_frames)}")
    total, blocks = 0.0, 0
    for k in range(len(frames) - 1):
        (residual, truth), full = pair_residuals(
            [(frames[k], frames[k + 1]), (truth_frames[k], truth_frames[k + 1])], positions[k], masks[k],
            positions[k + 1], masks[k + 1], view_projections[k], window=window, tolerance=tolerance)
        total += float(np.abs(residual[full] - truth[full]).sum())
        blocks += int(full.sum())
    return total / blocks if blocks else 0.0


def turntable_geometry(renderer, scene, *, frames: int, degrees: float = 360.0, mesh=None):
    """Yield ``(frame, position, mask, view_projection)`` per turntable frame of ``scene`` (the frames of
    :func:`renderer.measure.turntable.iter_turntable`, each with its G-buffer's geometry)."""
    from renderer.measure.turntable import turntable_scenes

    for s in turntable_scenes(scene, frames=frames, degrees=degrees):
        g = renderer.gbuffer(s, mesh=mesh)
        yield renderer.render(s, mesh=mesh), g["position"], g["mask"], g["view_projection"]
