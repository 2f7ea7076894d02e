"""Streaming animation files: each frame goes to the file as it is rendered, none is kept in memory.

- ``.gif``: every frame is encoded by Pillow as a one-frame GIF (its own adaptive palette) and its image
  block is appended to the file with that palette as the local colour table; loops forever.
- ``.mp4``: imageio's FFMPEG writer (the ``video`` extra, imageio-ffmpeg) pipes each frame to ffmpeg.

The file is written under a temporary name in the target folder and renamed into place when the last
frame is in; on an error nothing is left behind.

Examples
--------
>>> import tempfile, pathlib, numpy as np
>>> from PIL import Image, ImageSequence
>>> path = pathlib.Path(tempfile.mkdtemp()) / "a.gif"
>>> with open_animation(path, fps=10) as add:
...     for v in (0, 128, 255):
...         add(np.full((4, 6, 3), v, np.uint8))
>>> im = Image.open(path)
>>> [int(np.asarray(f.convert("L"))[0, 0]) for f in ImageSequence.Iterator(im)], im.size, im.info["loop"]
([0, 128, 255], (6, 4), 0)
"""
from __future__ import annotations

import contextlib
import io
import os
import struct
import tempfile
from pathlib import Path

import numpy as np

from hatchgen.errors import InputError

__all__ = ["open_animation", "GifStream", "check_video_support", "SUFFIXES"]

SUFFIXES = (".gif", ".mp4")


def check_video_support(path, *, what: str = "--out") -> None:
    """InputError unless ``path`` can be written here (an ``.mp4`` needs imageio-ffmpeg: the ``video`` extra)."""
    if Path(path).suffix.lower() == ".mp4":
        try:
            import imageio_ffmpeg  # noqa: F401
        except ImportError:
            raise InputError(f"{what}: {str(path)!r} needs imageio-ffmpeg for .mp4 (allowed: a .gif, "
                             "or pip install 'hatchgen[video]')") from None


def _skip_sub_blocks(data: bytes, pos: int) -> int:
    while data[pos]:
        pos += data[pos] + 1
    return pos + 1


def _gif_frame_parts(frame: np.ndarray):
    """Pillow's one-frame GIF of ``frame`` split into (colour table, size bits, interlace bit, LZW data)."""
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(frame)).save(buf, format="GIF")
    data = buf.getvalue()
    packed = data[10]
    pos, table, bits = 13, b"", 0
    if packed & 0x80:
        bits = packed & 7
        table = data[pos:pos + 3 * (2 << bits)]
        pos += len(table)
    while data[pos] == 0x21:                      # extensions before the image: not carried over
        pos = _skip_sub_blocks(data, pos + 2)
    if data[pos] != 0x2C:
        raise ValueError("Pillow wrote a GIF without an image descriptor")
    ipacked = data[pos + 9]
    pos += 10
    if ipacked & 0x80:                            # a local table wins over the global one
        bits = ipacked & 7
        table = data[pos:pos + 3 * (2 << bits)]
        pos += len(table)
    start = pos
    pos = _skip_sub_blocks(data, pos + 1)
    return table, bits, ipacked & 0x40, data[start:pos]


class GifStream:
    """An animated GIF written frame by frame to an open binary file.

    Parameters
    ----------
    fh : binary file
        Where the bytes go.
    fps : float
        Frames per second (the delay is stored in hundredths of a second, as Pillow does).
    """

    def __init__(self, fh, *, fps: float):
        self.fh = fh
        self.delay = int(1000.0 / float(fps) / 10)
        self.size = None
        self.count = 0

    def add(self, frame) -> None:
        """Append one (H, W, 3) or (H, W) uint8 frame (every frame has the first one's size)."""
        frame = np.asarray(frame)
        h, w = frame.shape[:2]
        if self.size is None:
            self.size = (w, h)
            self.fh.write(b"GIF89a" + struct.pack("<HHBBB", w, h, 0, 0, 0))
            self.fh.write(b"\x21\xff\x0bNETSCAPE2.0\x03\x01" + struct.pack("<H", 0) + b"\x00")  # loop forever
        elif (w, h) != self.size:
            raise ValueError(f"frame {self.count} is {w}x{h}, the animation is {self.size[0]}x{self.size[1]}")
        table, bits, interlace, lzw = _gif_frame_parts(frame)
        self.fh.write(b"\x21\xf9\x04" + struct.pack("<BHBB", 1 << 2, self.delay, 0, 0))  # keep the frame
        self.fh.write(b"\x2c" + struct.pack("<HHHHB", 0, 0, w, h, 0x80 | interlace | bits) + table + lzw)
        self.count += 1

    def close(self) -> None:
        """Write the trailer."""
        self.fh.write(b"\x3b")


@contextlib.contextmanager
def open_animation(path, *, fps: float):
    """Context manager yielding ``add(frame)``; the file appears at ``path`` only when the block succeeds.

    ``path`` ends in ``.gif`` or ``.mp4`` (see :func:`check_video_support`).
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in SUFFIXES:
        raise InputError(f"--out: {path.name!r} is not a .gif/.mp4 file name (allowed: *.gif, *.mp4)")
    check_video_support(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=suffix)
    try:
        if suffix == ".gif":
            with os.fdopen(fd, "wb") as fh:
                gif = GifStream(fh, fps=fps)
                yield gif.add
                gif.close()
        else:
            os.close(fd)
            import imageio.v2 as imageio

            writer = imageio.get_writer(tmp, format="FFMPEG", fps=fps, macro_block_size=1)
            try:
                yield lambda frame: writer.append_data(np.asarray(frame))
            finally:
                writer.close()
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
