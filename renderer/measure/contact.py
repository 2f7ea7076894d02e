"""Contact sheets: frames in a grid, each with lines of text under it (Pillow, default font).

Deterministic: the same frames and labels give the same pixels (Pillow's
built-in default font, no anti-aliasing choices left to the platform beyond
Pillow itself; no timestamps).

Examples
--------
>>> import numpy as np
>>> frames = [np.full((20, 30, 3), v, np.uint8) for v in (0, 128, 255)]
>>> sheet = contact_sheet(frames, [["a"], ["b"], ["c"]], columns=2, pad=4)
>>> sheet.shape, sheet.dtype.name  # 4 + 2 rows x (20 + label 16 + 4); 4 + 2 x (30 + 4)
((84, 72, 3), 'uint8')
>>> bool((sheet[4:24, 4:34] == 0).all())
True
"""
from __future__ import annotations

import numpy as np

__all__ = ["contact_sheet", "label_height", "fit_text", "LINE_HEIGHT"]

LINE_HEIGHT = 14  # pixels per label line (the default font is about 11 px tall)


def _font():
    from PIL import ImageFont

    return ImageFont.load_default()


def fit_text(text: str, width: int, font=None) -> str:
    """``text`` cut (ending in ``..``) so it fits ``width`` pixels in ``font`` (default font).

    Examples
    --------
    >>> fit_text("a short label", 1000)
    'a short label'
    >>> fit_text("a rather long label that cannot fit", 60).endswith("..")
    True
    """
    font = font or _font()
    if font.getlength(text) <= width:
        return text
    while text and font.getlength(text + "..") > width:
        text = text[:-1]
    return text + ".." if text else ""


def label_height(lines: int) -> int:
    """Height in pixels of a label block of ``lines`` lines (0 lines: 0).

    Examples
    --------
    >>> label_height(0), label_height(2)
    (0, 30)
    """
    return 0 if lines <= 0 else lines * LINE_HEIGHT + 2


def contact_sheet(frames, labels=None, *, columns: int, pad: int = 8, background: int = 255,
                  ink: int = 0, title: str | None = None) -> np.ndarray:
    """Lay ``frames`` out row by row, ``columns`` per row, each with its label lines below.

    Parameters
    ----------
    frames : sequence of (H, W, 3) or (H, W) uint8 arrays
        Cells take the largest frame's size; smaller frames sit at the cell's top left.
    labels : sequence of (str or sequence of str), optional
        One entry per frame; a string is one line.
    columns : int
        Cells per row (at least 1).
    pad : int
        Gap between cells and around the sheet, in pixels.
    background, ink : int
        Gray values of the sheet and of the text.
    title : str, optional
        One line above the grid.

    Label lines wider than a cell are cut to fit it (ending in ``..``).

    Returns
    -------
    (H, W, 3) uint8
    """
    from PIL import Image, ImageDraw

    frames = [np.asarray(f) for f in frames]
    if not frames:
        raise ValueError("contact_sheet needs at least one frame")
    if columns < 1:
        raise ValueError(f"columns must be at least 1, got {columns}")
    frames = [np.repeat(f[..., None], 3, axis=2) if f.ndim == 2 else f[..., :3] for f in frames]
    labels = [[] for _ in frames] if labels is None else [[x] if isinstance(x, str) else list(x) for x in labels]
    if len(labels) != len(frames):
        raise ValueError(f"{len(frames)} frames but {len(labels)} labels")
    cell_h = max(f.shape[0] for f in frames)
    cell_w = max(f.shape[1] for f in frames)
    text_h = label_height(max(len(x) for x in labels))
    title_h = label_height(1) if title else 0
    rows = -(-len(frames) // columns)
    width = pad + columns * (cell_w + pad)
    height = pad + title_h + rows * (cell_h + text_h + pad)
    sheet = Image.new("RGB", (width, height), (background,) * 3)
    draw = ImageDraw.Draw(sheet)
    font = _font()
    if title:
        draw.text((pad, pad), fit_text(title, width - 2 * pad, font), fill=(ink,) * 3, font=font)
    for k, (frame, lines) in enumerate(zip(frames, labels)):
        r, c = divmod(k, columns)
        x = pad + c * (cell_w + pad)
        y = pad + title_h + r * (cell_h + text_h + pad)
        sheet.paste(Image.fromarray(np.ascontiguousarray(frame, np.uint8)), (x, y))
        for i, line in enumerate(lines):
            draw.text((x, y + cell_h + 2 + i * LINE_HEIGHT), fit_text(str(line), cell_w, font), fill=(ink,) * 3,
                      font=font)
    return np.asarray(sheet).copy()
