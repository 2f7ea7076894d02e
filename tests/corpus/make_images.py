"""Regenerate the bad-image corpus for ``hatchgen import`` deterministically.

Run: ``.venv/bin/python tests/corpus/make_images.py`` (writes tests/corpus/images/).
Every case is small (a few KiB at most); each is used by tests/test_cli_import.py
and must make ``hatchgen import`` exit 2 with one line naming the file.

Cases (file or folder -> problem):
  corrupt.png          PNG signature followed by garbage
  truncated.png        a valid PNG cut in half
  empty.png            zero bytes
  zero.png             a PNG whose header says 0×0
  thin.png             1×100000 pixels
  bomb.png             a PNG header claiming 100000×100000 pixels (decompression-bomb guard)
  animated.gif         two frames
  notes.png            a text file named .png
  notes.txt            a text file
  strip7.png           a 70×10 strip (``--split 4`` does not divide it)
  one/                 a folder with one image
  none/                a folder with no images (only a text file)
  mixed/               a folder with a 32×32 and a 16×16 image
"""
from __future__ import annotations

import io
import shutil
import struct
import zlib
from pathlib import Path

import numpy as np
from PIL import Image

HERE = Path(__file__).resolve().parent / "images"


def _png_bytes(array: np.ndarray) -> bytes:
    buf = io.BytesIO()
    Image.fromarray(array).save(buf, format="PNG", compress_level=9)
    return buf.getvalue()


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def _png_header_only(width: int, height: int) -> bytes:
    """A syntactically valid PNG with the given header size and one tiny (wrong) IDAT."""
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", ihdr) + _chunk(b"IDAT", zlib.compress(b"\x00" * 4))
            + _chunk(b"IEND", b""))


def _tile(seed: int, side: int = 32, density: float = 0.3) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.where(rng.random((side, side)) < density, 0, 255).astype(np.uint8)


def make(out: Path = HERE) -> list[Path]:
    """Write every case into ``out`` (replacing it); return the paths written."""
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    good = _png_bytes(_tile(1))
    files = {
        "corrupt.png": b"\x89PNG\r\n\x1a\n" + bytes(np.random.default_rng(7).integers(0, 256, 200, dtype=np.uint8)),
        "truncated.png": good[: len(good) // 2],
        "empty.png": b"",
        "zero.png": _png_header_only(0, 0),
        "thin.png": _png_bytes(np.full((100000, 1), 255, np.uint8)),
        "bomb.png": _png_header_only(100000, 100000),
        "notes.png": b"these are not the pixels you are looking for\n",
        "notes.txt": b"tone 0 is the lightest\n",
        "strip7.png": _png_bytes(np.concatenate([_tile(k, 10) for k in range(7)], axis=1)),
        "one/tone0.png": good,
        "none/readme.txt": b"no images here\n",
        "mixed/tone0.png": good,
        "mixed/tone1.png": _png_bytes(_tile(2, 16)),
    }
    frames = [Image.fromarray(_tile(k)).convert("P") for k in range(2)]
    buf = io.BytesIO()
    frames[0].save(buf, format="GIF", save_all=True, append_images=frames[1:], duration=100, loop=0)
    files["animated.gif"] = buf.getvalue()
    written = []
    for rel, data in sorted(files.items()):
        path = out / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(data)
        written.append(path)
    return written


if __name__ == "__main__":
    for p in make():
        print(p.relative_to(HERE.parent.parent.parent), p.stat().st_size)
