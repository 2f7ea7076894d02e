"""Stroke primitives and their rasterization: anti-aliased, supersampled, toroidal.

A :class:`Strokes` set is an *ordered* list of pen strokes in tile units
(the tile is the unit square, coordinates wrap modulo 1). Two kinds exist:

- lines: a centre polyline of ``M`` points with a width at each point (taper
  and width variation are part of the width profile);
- dots: a disc; ``points[i, 0]`` is its centre and ``widths[i, 0]`` its diameter.

Rasterization turns every stroke into one polygon of ``2 M`` vertices at a
given tile side (in texels), with widths clamped to at least ``min_width``
texels so that strokes stay visible at coarse mip levels, copies the polygons
that cross the tile border by ±side (the tile wraps seamlessly), and fills
them with OpenCV at 8 bits of sub-pixel precision with ``cv2.LINE_AA``.
Ink composes multiplicatively (each anti-aliased edge scales the paper by
``1 - coverage``), so a pixel never gets lighter when a stroke is added: tone
prefixes are nested by construction.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Strokes", "LINE", "DOT", "concat", "outlines", "Raster", "render", "downsample"]

LINE = 0
DOT = 1
_SHIFT = 8  # fractional bits of the fixed-point vertices handed to OpenCV
_PAD = 4  # canvas pad in pixels (see Raster.inner)
# OpenCV's anti-aliased fill inks about 1.4 px more than a polygon's width (measured:
# tests/test_strokes.py); outlines are moved in by half of that on each side.
_INFLATE = 1.4


@dataclass(frozen=True, eq=False)
class Strokes:
    """An ordered set of strokes in tile units (priority order: first drawn first).

    Parameters
    ----------
    points : ndarray, shape (N, M, 2), float64
        Centre polyline of each line (x right, y down, tile units); for a dot
        only ``points[:, 0]`` (its centre) is used.
    widths : ndarray, shape (N, M), float64
        Width at each point in tile units; for a dot ``widths[:, 0]`` is its diameter.
    kind : ndarray, shape (N,), int8
        :data:`LINE` or :data:`DOT`.

    Examples
    --------
    >>> import numpy as np
    >>> s = Strokes(points=np.zeros((2, 4, 2)), widths=np.full((2, 4), 0.01), kind=np.array([0, 1]))
    >>> len(s), s[1:].kind.tolist()
    (2, [1])
    """

    points: np.ndarray
    widths: np.ndarray
    kind: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "points", np.asarray(self.points, dtype=np.float64))
        object.__setattr__(self, "widths", np.asarray(self.widths, dtype=np.float64))
        object.__setattr__(self, "kind", np.asarray(self.kind, dtype=np.int8))
        n, m = self.widths.shape
        if self.points.shape != (n, m, 2) or self.kind.shape != (n,):
            raise ValueError(f"Strokes: inconsistent shapes {self.points.shape}, {self.widths.shape}, {self.kind.shape}")

    def __len__(self) -> int:
        return self.widths.shape[0]

    def __getitem__(self, index) -> "Strokes":
        if isinstance(index, (int, np.integer)):
            index = slice(index, index + 1 if index != -1 else None)
        return Strokes(points=self.points[index], widths=self.widths[index], kind=self.kind[index])

    def nominal_area(self) -> np.ndarray:
        """Ink area of each stroke in tile units (length × mean width, or the disc area).

        Examples
        --------
        >>> import numpy as np
        >>> s = Strokes(points=[[[0, 0], [0.5, 0]]], widths=[[0.02, 0.02]], kind=[0])
        >>> s.nominal_area().round(4).tolist()
        [0.01]
        """
        seg = np.linalg.norm(np.diff(self.points, axis=1), axis=2)
        wmid = 0.5 * (self.widths[:, 1:] + self.widths[:, :-1])
        line = (seg * wmid).sum(axis=1)
        dot = np.pi / 4 * self.widths[:, 0] ** 2
        return np.where(self.kind == DOT, dot, line)


def concat(parts) -> Strokes:
    """Concatenate stroke sets in order (all must have the same points per stroke).

    Examples
    --------
    >>> import numpy as np
    >>> a = Strokes(points=np.zeros((1, 3, 2)), widths=np.ones((1, 3)), kind=[0])
    >>> len(concat([a, a, a]))
    3
    """
    parts = [p for p in parts if len(p)]
    if not parts:
        return Strokes(points=np.zeros((0, 2, 2)), widths=np.zeros((0, 2)), kind=np.zeros(0, np.int8))
    return Strokes(
        points=np.concatenate([p.points for p in parts]),
        widths=np.concatenate([p.widths for p in parts]),
        kind=np.concatenate([p.kind for p in parts]),
    )


def outlines(strokes: Strokes, side: float, *, min_width: float = 1.0, shrink: float = 0.0) -> np.ndarray:
    """Polygon outline of every stroke in pixel units of a tile of ``side`` pixels.

    Each stroke is first moved by whole tiles so that its first point lies in
    the tile (this does not change the wrapped picture). Widths are clamped to
    at least ``min_width`` pixels, then each side is moved in by ``shrink``
    pixels (keeping at least 0.1 px), to undo a filler's inflation.

    Returns
    -------
    ndarray, shape (N, 2 M, 2), float64

    Examples
    --------
    >>> import numpy as np
    >>> s = Strokes(points=[[[0.25, 0.5], [0.75, 0.5]]], widths=[[0.1, 0.1]], kind=[0])
    >>> outlines(s, 8).round(2).tolist()  # 0.8 px wide, clamped to min_width 1 px
    [[[2.0, 4.5], [6.0, 4.5], [6.0, 3.5], [2.0, 3.5]]]
    """
    pts = strokes.points - np.floor(strokes.points[:, :1, :])
    pts = pts * side
    hw = np.maximum(0.5 * np.maximum(strokes.widths * side, min_width) - shrink, 0.1)
    n, m, _ = pts.shape
    if n == 0:
        return np.zeros((0, 2 * m, 2))
    # Lines: offset the centre line along its normal by ± half the width.
    tangent = np.gradient(pts, axis=1) if m > 1 else np.zeros_like(pts)
    length = np.linalg.norm(tangent, axis=2, keepdims=True)
    tangent = np.where(length > 1e-12, tangent / np.maximum(length, 1e-12), np.array([1.0, 0.0]))
    normal = np.stack([-tangent[..., 1], tangent[..., 0]], axis=2)
    left = pts + normal * hw[..., None]
    right = pts - normal * hw[..., None]
    poly = np.concatenate([left, right[:, ::-1]], axis=1)
    dots = strokes.kind == DOT
    if dots.any():
        ang = np.linspace(0.0, 2 * np.pi, 2 * m, endpoint=False)
        ring = np.stack([np.cos(ang), np.sin(ang)], axis=1)
        poly[dots] = pts[dots, :1, :] + hw[dots, :1, None] * ring[None]
    return poly


class Raster:
    """Fixed-point wrapped polygons of one stroke set at one canvas size, ready to fill.

    Parameters
    ----------
    strokes : Strokes
    side : int
        Tile side of the level in texels.
    supersample : int
        Canvas side is ``side * supersample``.
    min_width : float
        Smallest stroke width in *level* texels.

    Examples
    --------
    >>> import numpy as np
    >>> s = Strokes(points=[[[0.9, 0.5], [1.1, 0.5]]], widths=[[0.1, 0.1]], kind=[0])
    >>> r = Raster(s, 16, supersample=1)
    >>> canvas = r.blank(); r.draw(canvas, 0, 1); tile = r.inner(canvas)
    >>> bool(tile[8, 0] < 128 and tile[8, 15] < 128 and tile[8, 8] == 255)
    True
    """

    def __init__(self, strokes: Strokes, side: int, *, supersample: int = 1, min_width: float = 1.0):
        self.side = int(side) * int(supersample)
        poly = outlines(strokes, self.side, min_width=min_width * supersample, shrink=_INFLATE / 2)
        n = poly.shape[0]
        s = float(self.side)
        lo = poly.min(axis=1)
        hi = poly.max(axis=1)
        reach = _PAD + 2  # copies that reach into the pad too, so its anti-aliasing is complete
        copies, owner = [], []
        for dy in (-1, 0, 1):
            for dx in (-1, 0, 1):
                shift = np.array([dx * s, dy * s])
                hit = np.all(lo + shift < s + reach, axis=1) & np.all(hi + shift > -reach, axis=1)
                idx = np.nonzero(hit)[0]
                copies.append(poly[idx] + shift)
                owner.append(idx)
        owner = np.concatenate(owner)
        order = np.argsort(owner, kind="stable")
        allp = np.concatenate(copies)[order] if n else poly
        # OpenCV puts pixel centres on integer coordinates; the canvas has a pad.
        self.fixed = np.rint((allp + (_PAD - 0.5)) * (1 << _SHIFT)).astype(np.int32)
        self.starts = np.searchsorted(owner[order], np.arange(n + 1))
        self.count = n

    def blank(self) -> np.ndarray:
        """A paper-white canvas: the tile plus a pad on each side (see :meth:`inner`)."""
        return np.full((self.side + 2 * _PAD, self.side + 2 * _PAD), 255, np.uint8)

    @staticmethod
    def inner(canvas: np.ndarray) -> np.ndarray:
        """The tile part of a padded canvas (a view).

        OpenCV's anti-aliased fill is wrong within a pixel or two of where it
        clips a polygon at the image border, so polygons are filled into a
        canvas with a pad and only the tile inside it is kept.
        """
        return canvas[_PAD:-_PAD, _PAD:-_PAD]

    def draw(self, canvas: np.ndarray, start: int, stop: int) -> None:
        """Ink strokes ``start .. stop-1`` (with their wrapped copies) onto ``canvas`` in place."""
        import cv2

        a, b = self.starts[start], self.starts[stop]
        fill = cv2.fillPoly
        for p in self.fixed[a:b]:
            fill(canvas, (p,), 0, cv2.LINE_AA, _SHIFT)


def downsample(canvas: np.ndarray, side: int) -> np.ndarray:
    """Area-average a square uint8 canvas to ``side`` × ``side`` (exact box filter).

    Examples
    --------
    >>> import numpy as np
    >>> downsample(np.array([[0, 255], [255, 255]], np.uint8), 1).tolist()
    [[191]]
    """
    if canvas.shape[0] == side:
        return canvas
    import cv2

    return cv2.resize(canvas, (side, side), interpolation=cv2.INTER_AREA)


def render(strokes: Strokes, side: int, *, supersample: int = 2, min_width: float = 1.0) -> np.ndarray:
    """Render all strokes into one wrapped ``side`` × ``side`` uint8 tile (255 = paper).

    Examples
    --------
    >>> import numpy as np
    >>> s = Strokes(points=[[[0.5, 0.5]] * 2], widths=[[0.5, 0.5]], kind=[DOT])
    >>> tile = render(s, 16)
    >>> tile.shape, bool(tile[8, 8] == 0), bool(tile[0, 0] == 255)
    ((16, 16), True, True)
    """
    r = Raster(strokes, side, supersample=supersample, min_width=min_width)
    canvas = r.blank()
    r.draw(canvas, 0, len(strokes))
    return downsample(r.inner(canvas), side)
