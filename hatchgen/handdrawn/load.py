"""Read hand-drawn tone images into float64 paper-white luminance, validated.

Every source is checked before anything is computed or written: a bad one
raises :class:`hatchgen.errors.InputError` with one line naming the file and
the problem.

Accepted: any single-frame image Pillow reads, in modes ``1``, ``L``, ``LA``,
``P`` (with or without transparency), ``PA``, ``RGB``, ``RGBA``, ``CMYK``,
``YCbCr``, ``I;16`` (and its byte orders), ``I`` (read as 16-bit data, the way
Pillow opens 16-bit PNG and TIFF files) and ``F`` (read as 0..1, or 0..255 when
its maximum exceeds 1). Alpha is composited over white paper. Colour is read as
:func:`hatchgen.pixels.brightness` (Rec. 601 luma, the weights of Pillow's own ``L`` conversion). Animated images (more than
one frame) are refused: which frame is "the" tone is a guess this tool does not
make.
"""
from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np

from hatchgen.errors import InputError
from hatchgen.pixels import brightness

__all__ = ["IMAGE_SUFFIXES", "MAX_PIXELS", "MIN_SIDE", "MAX_ASPECT", "natural_key", "list_sources",
           "to_luminance", "read_image", "split_strip", "load_sources"]

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp", ".gif", ".webp", ".tga", ".ppm", ".pgm",
                  ".pbm", ".pnm")
MAX_PIXELS = 64 * 1024 * 1024  #: largest source image, in pixels (decompression-bomb guard)
MIN_SIDE = 8                   #: shortest side of one tone tile, in pixels
MAX_ASPECT = 8.0               #: longest / shortest side of one tone tile

def natural_key(name: str):
    """Sort key that orders ``tone2`` before ``tone10``.

    Examples
    --------
    >>> sorted(["t10.png", "t2.png", "t1.png"], key=natural_key)
    ['t1.png', 't2.png', 't10.png']
    """
    return [int(p) if p.isdigit() else p.lower() for p in re.split(r"(\d+)", str(name))]


def list_sources(sources) -> tuple[list[Path], list[str]]:
    """Expand folders into their image files (natural order); return (files, notes).

    Files with other suffixes and hidden files inside a folder are skipped and
    named in the notes; a file named explicitly is always read (and refused if
    it is not an image).
    """
    files, notes = [], []
    if isinstance(sources, (str, Path)):
        sources = [sources]
    for src in sources:
        path = Path(src)
        if path.is_dir():
            try:
                entries = sorted((p for p in path.iterdir() if not p.name.startswith(".")),
                                 key=lambda p: natural_key(p.name))
            except OSError as exc:
                raise InputError(f"{path}: cannot list folder ({exc.strerror or exc})") from None
            found = [p for p in entries if p.is_file() and p.suffix.lower() in IMAGE_SUFFIXES]
            skipped = [p.name for p in entries if p not in found]
            if not found:
                raise InputError(f"{path}: folder has no images (allowed: {', '.join(IMAGE_SUFFIXES)})")
            if skipped:
                notes.append(f"skipped {len(skipped)} non-image entries in {path}: {', '.join(skipped[:5])}")
            files.extend(found)
        elif path.exists():
            files.append(path)
        else:
            raise InputError(f"{path}: no such file or folder")
    return files, notes


def to_luminance(image) -> np.ndarray:
    """A Pillow image as float64 luminance in [0, 1] (1 = paper), alpha over white.

    Examples
    --------
    >>> from PIL import Image
    >>> im = Image.new("LA", (2, 1), (0, 0)); im.putpixel((1, 0), (0, 255))
    >>> to_luminance(im).tolist()
    [[1.0, 0.0]]
    >>> to_luminance(Image.new("I;16", (1, 1), 32768)).round(3).tolist()
    [[0.5]]
    """
    mode = image.mode
    alpha = None
    if mode == "P":
        image = image.convert("RGBA" if "transparency" in image.info else "RGB")
        mode = image.mode
    elif mode == "PA":
        image = image.convert("RGBA")
        mode = "RGBA"
    elif mode in ("La", "RGBa"):
        image = image.convert(mode[:-1] + "A")
        mode = image.mode
    if mode.startswith("I;16"):
        value = np.asarray(image, dtype=np.float64) / 65535.0
    elif mode == "I":
        value = np.clip(np.asarray(image, dtype=np.float64), 0, 65535) / 65535.0
    elif mode == "F":
        value = np.asarray(image, dtype=np.float64)
        value = np.nan_to_num(value, nan=1.0, posinf=1.0, neginf=0.0)
        value = value / 255.0 if value.max(initial=0.0) > 1.0 else value
    elif mode in ("1", "L"):
        value = np.asarray(image.convert("L"), dtype=np.float64) / 255.0
    elif mode == "LA":
        arr = np.asarray(image, dtype=np.float64) / 255.0
        value, alpha = arr[..., 0], arr[..., 1]
    elif mode == "RGBA":
        arr = np.asarray(image, dtype=np.float64) / 255.0
        value, alpha = brightness(arr[..., :3]), arr[..., 3]
    else:  # RGB, CMYK, YCbCr, LAB, HSV, ...
        arr = np.asarray(image.convert("RGB"), dtype=np.float64) / 255.0
        value = brightness(arr)
    if alpha is not None:
        value = value * alpha + (1.0 - alpha)
    return np.clip(value, 0.0, 1.0)


def read_image(path) -> tuple[np.ndarray, dict]:
    """Open, validate and convert one image file; return (luminance, info).

    ``info`` has ``file`` (name), ``mode``, ``size`` (w, h) and ``alpha``.
    Raises InputError for anything unreadable, empty, animated, or too large.
    """
    from PIL import Image, UnidentifiedImageError

    path = Path(path)
    _check_png_header(path)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", Image.DecompressionBombWarning)
            with Image.open(path) as im:
                w, h = im.size
                if w * h > MAX_PIXELS:
                    raise InputError(f"{path}: {w}×{h} image is too large "
                                     f"(allowed: at most {MAX_PIXELS} pixels)")
                if w < 1 or h < 1:
                    raise InputError(f"{path}: {w}×{h} image is empty (allowed: at least {MIN_SIDE}×{MIN_SIDE})")
                frames = getattr(im, "n_frames", 1)
                if frames > 1:
                    raise InputError(f"{path}: animated image with {frames} frames "
                                     "(allowed: single-frame images; export the frame you want)")
                mode = im.mode
                im.load()
                luminance = to_luminance(im)
                has_alpha = mode in ("LA", "RGBA", "PA", "La", "RGBa") or "transparency" in im.info
    except InputError:
        raise
    except (Image.DecompressionBombError, Image.DecompressionBombWarning):
        raise InputError(f"{path}: image is too large (decompression-bomb guard; "
                         f"allowed: at most {MAX_PIXELS} pixels)") from None
    except UnidentifiedImageError:
        raise InputError(f"{path}: not an image Pillow can read (allowed: PNG, JPEG, TIFF, BMP, GIF, WebP, ...)") \
            from None
    except PermissionError:
        raise InputError(f"{path}: file is not readable (permission denied)") from None
    except IsADirectoryError:
        raise InputError(f"{path}: is a folder, expected an image file") from None
    except (OSError, ValueError, SyntaxError, EOFError, IndexError, TypeError, MemoryError) as exc:
        reason = " ".join(str(exc).split()) or type(exc).__name__
        raise InputError(f"{path}: corrupt or truncated image ({reason})") from None
    if luminance.ndim != 2 or luminance.size == 0:
        raise InputError(f"{path}: image has no pixels")
    return luminance, {"file": path.name, "path": str(path), "mode": mode, "size": [int(w), int(h)],
                       "alpha": bool(has_alpha)}


def _check_png_header(path: Path) -> None:
    """Name a 0-pixel PNG as such (Pillow only says it cannot identify it)."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(24)
    except OSError:
        return
    if head[:8] == b"\x89PNG\r\n\x1a\n" and head[12:16] == b"IHDR":
        w, h = int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")
        if w == 0 or h == 0:
            raise InputError(f"{path}: {w}×{h} image is empty (allowed: at least {MIN_SIDE}×{MIN_SIDE} pixels)")


def split_strip(luminance: np.ndarray, tiles: int, *, name: str = "strip") -> list[np.ndarray]:
    """Split a strip into ``tiles`` equal tiles along its longer side.

    Examples
    --------
    >>> import numpy as np
    >>> [t.shape for t in split_strip(np.ones((4, 12)), 3)]
    [(4, 4), (4, 4), (4, 4)]
    """
    h, w = luminance.shape
    axis, length, word = (1, w, "width") if w >= h else (0, h, "height")
    if tiles < 2:
        raise InputError(f"{tiles} is too few tiles (allowed: 2 or more)", keyword="split")
    if length % tiles:
        raise InputError(f"{tiles} does not divide the {word} {length} of {name} "
                         f"(allowed: a divisor of {length})", keyword="split")
    return list(np.split(luminance, tiles, axis=axis))


def _check_tile(shape, name: str):
    h, w = shape
    if min(h, w) < MIN_SIDE:
        raise InputError(f"{name}: {w}×{h} tile is too small (allowed: sides of at least {MIN_SIDE} px)")
    if max(h, w) / min(h, w) > MAX_ASPECT:
        raise InputError(f"{name}: {w}×{h} tile is too elongated (allowed: aspect ratio at most "
                         f"{MAX_ASPECT:g}:1; use --split N for a strip of tiles)")


def load_sources(sources, *, split: int | None = None) -> tuple[list[np.ndarray], list[dict], list[str]]:
    """Load and validate every source; return (tone images, per-image info, notes).

    Sources are image files, folders of images, or already-loaded 2-D arrays
    (float in [0, 1] or uint8; 1 / 255 = paper). With ``split`` the single
    source is cut into that many equal tiles. At least two tone images are
    needed and all must have the same size.

    Examples
    --------
    >>> import numpy as np
    >>> imgs, info, notes = load_sources([np.ones((8, 8)), np.zeros((8, 8), np.uint8)])
    >>> [i["file"] for i in info], float(imgs[1].max())
    (['array0', 'array1'], 0.0)
    """
    items = list(sources) if isinstance(sources, (list, tuple)) else [sources]
    if isinstance(sources, np.ndarray) and sources.ndim == 3:
        items = list(sources)
    arrays, infos, notes, paths = [], [], [], []
    for i, item in enumerate(items):
        if isinstance(item, np.ndarray):
            arr = np.asarray(item)
            if arr.ndim != 2 or arr.size == 0:
                raise InputError(f"array{i}: shape {arr.shape} is not a 2-D image")
            value = arr.astype(np.float64) / 255.0 if arr.dtype == np.uint8 else arr.astype(np.float64)
            if not np.isfinite(value).all():
                raise InputError(f"array{i}: has NaN or infinite values (allowed: finite values in 0..1)")
            arrays.append(np.clip(value, 0.0, 1.0))
            infos.append({"file": f"array{i}", "path": f"array{i}", "mode": str(arr.dtype),
                          "size": [arr.shape[1], arr.shape[0]], "alpha": False})
        else:
            paths.append(item)
    if paths:
        files, notes = list_sources(paths)
        for f in files:
            lum, info = read_image(f)
            arrays.append(lum)
            infos.append(info)
    if split is not None:
        if len(arrays) != 1:
            raise InputError(f"{split} needs exactly one strip image, got {len(arrays)} images", keyword="split")
        name = infos[0]["file"]
        tiles = split_strip(arrays[0], int(split), name=infos[0]["path"])
        infos = [dict(infos[0], file=f"{name}#{k}", path=f"{infos[0]['path']}#{k}", size=[t.shape[1], t.shape[0]])
                 for k, t in enumerate(tiles)]
        notes.append(f"split {name} into {len(tiles)} tiles of {tiles[0].shape[1]}×{tiles[0].shape[0]}")
        arrays = tiles
    for arr, info in zip(arrays, infos):
        _check_tile(arr.shape, info["path"])
    if len(arrays) < 2:
        what = infos[0]["path"] if infos else "SOURCE"
        raise InputError(f"{what}: found {len(arrays)} tone image (allowed: 2 or more tone images, "
                         "or one strip with --split N)")
    first = arrays[0].shape
    for arr, info in zip(arrays, infos):
        if arr.shape != first:
            raise InputError(f"{info['path']}: size {arr.shape[1]}×{arr.shape[0]} differs from "
                             f"{infos[0]['path']} {first[1]}×{first[0]} (allowed: all tone images the same size)")
    return arrays, infos, notes
