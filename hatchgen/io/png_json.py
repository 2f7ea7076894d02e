"""Atlas export and import: PNG tiles + strip + KTX2, indexed by a JSON file.

Layout written by :func:`write_atlas` (the export contract other tools read)::

    DIR/<name>.json                    index: format "hatchgen-atlas", version 1, metadata, file list
    DIR/<name>/tone{t}_level{l}.png    8-bit grayscale (mode L), level 0 full size down to 1×1
    DIR/<name>_strip.png               the T level-0 tiles side by side, lightest left
    DIR/<name>.ktx2                    2D array texture, T layers, all levels, R8_UNORM

Everything is staged in a temporary directory inside DIR and moved into place
with ``os.replace`` (the JSON last), so a reader sees either the old atlas or
the new one, never a mix or a partial file. Bytes are deterministic: PNGs carry
no metadata and use a fixed compression level; the JSON has a fixed key order
and floats rounded to 6 digits.
"""
from __future__ import annotations

import errno
import io
import json
import math
import os
import re
from pathlib import Path

import numpy as np

from hatchgen.errors import InputError
from hatchgen.io.atomic import named_error

__all__ = [
    "FORMAT", "VERSION", "write_atlas", "read_atlas", "encode_png", "dumps_json", "precheck_out_dir",
    "check_name", "jsonable",
]

FORMAT = "hatchgen-atlas"
VERSION = 1
PNG_COMPRESS_LEVEL = 3
FLOAT_DIGITS = 6
_NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.\-]{0,99}$")


def jsonable(value):
    """Plain JSON types with a fixed float format: floats rounded to 6 digits, dict keys sorted.

    Non-finite floats become the strings ``"inf"``, ``"-inf"``, ``"nan"`` so
    the output stays strict JSON.

    Examples
    --------
    >>> jsonable({"b": np.float32(0.1), "a": (1, np.int64(2)), "c": float("inf")})
    {'a': [1, 2], 'b': 0.1, 'c': 'inf'}
    """
    if isinstance(value, dict):
        return {str(k): jsonable(value[k]) for k in sorted(value, key=str)}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [jsonable(v) for v in (value.tolist() if isinstance(value, np.ndarray) else value)]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        x = float(value)
        if not math.isfinite(x):
            return "nan" if math.isnan(x) else ("inf" if x > 0 else "-inf")
        x = round(x, FLOAT_DIGITS)
        return 0.0 if x == 0 else x
    if value is None or isinstance(value, str):
        return value
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"not JSON-serializable: {type(value).__name__}")


def dumps_json(obj) -> bytes:
    """Deterministic JSON bytes: dicts keep their insertion order (build them in a fixed order)."""
    return (json.dumps(obj, indent=2, ensure_ascii=False, allow_nan=False) + "\n").encode("utf-8")


def encode_png(array: np.ndarray) -> bytes:
    """Encode a 2D uint8 array as an 8-bit grayscale PNG without metadata.

    Examples
    --------
    >>> data = encode_png(np.zeros((2, 3), np.uint8))
    >>> data[:8] == b"\\x89PNG\\r\\n\\x1a\\n"
    True
    """
    from PIL import Image

    array = np.ascontiguousarray(array, dtype=np.uint8)
    if array.ndim != 2:
        raise ValueError(f"encode_png needs a 2D array, got shape {array.shape}")
    buf = io.BytesIO()
    Image.fromarray(array).save(buf, format="PNG", compress_level=PNG_COMPRESS_LEVEL)
    return buf.getvalue()


def check_name(name: str, *, what: str = "name") -> str:
    """A file stem: letters, digits, ``_ . -``, not starting with a dot, at most 100 characters."""
    if not isinstance(name, str) or not _NAME_RE.match(name) or name.endswith(".json"):
        raise named_error(what, f"{name!r} is not a valid file name (allowed: letters, digits, '_', '-', '.', "
            "starting with a letter or digit, up to 100 characters)")
    return name


def precheck_out_dir(path, *, what: str = "path") -> Path:
    """Check, without creating anything, that ``path`` is or can become a writable directory."""
    path = Path(path)
    probe = path
    while not probe.exists():
        if probe.parent == probe:
            break
        probe = probe.parent
    if probe == path and path.exists() and not path.is_dir():
        raise named_error(what, f"'{path}' is a file, not a directory (allowed: a directory path)")
    if not probe.is_dir():
        raise named_error(what, f"'{probe}' is not a directory, cannot create '{path}' (allowed: a directory path)")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise named_error(what, f"directory '{probe}' is not writable (allowed: a writable directory)")
    return path


def _index(atlas, name: str) -> dict:
    darkness = atlas.darkness()
    levels = [[f"{name}/tone{t}_level{lv}.png" for lv in range(atlas.n_levels)] for t in range(atlas.tones)]
    return {
        "format": FORMAT,
        "version": VERSION,
        "name": name,
        "style": atlas.style,
        "size": atlas.size,
        "tones": atlas.tones,
        "levels": atlas.n_levels,
        "targets": jsonable(list(atlas.targets)),
        "mips": atlas.mips,
        "seed": int(atlas.seed),
        "params": jsonable(dict(atlas.params)),
        "darkness": jsonable(darkness),
        "files": {"levels": levels, "strip": f"{name}_strip.png", "ktx2": f"{name}.ktx2"},
    }


def _swap_dir(new: Path, target: Path, aside: Path) -> None:
    """Move directory ``new`` to ``target``, moving an existing ``target`` to ``aside`` first."""
    for _ in range(20):
        try:
            os.replace(target, aside)
        except FileNotFoundError:
            pass
        except OSError as exc:
            if exc.errno not in (errno.ENOTEMPTY, errno.EEXIST):
                raise
            import shutil

            shutil.rmtree(aside, ignore_errors=True)
            continue
        try:
            os.replace(new, target)
            return
        except OSError as exc:  # a concurrent writer put its folder in between: retry
            if exc.errno not in (errno.ENOTEMPTY, errno.EEXIST, errno.EISDIR):
                raise
            import shutil

            shutil.rmtree(aside, ignore_errors=True)
    raise InputError(f"could not replace '{target}' (another process keeps writing it)", keyword="out_dir")


def write_atlas(atlas, out_dir, *, name=None) -> Path:
    """Write an atlas as PNG levels, strip, KTX2 and a JSON index; return the JSON path.

    Parameters
    ----------
    atlas : hatchgen.atlas.Atlas
    out_dir : path-like
        Created if needed; must be writable.
    name : str, optional
        File stem; defaults to ``atlas.name``.

    Examples
    --------
    >>> import tempfile
    >>> from hatchgen.atlas import Atlas
    >>> from hatchgen.mips import box_chain
    >>> tiles = np.full((2, 4, 4), 255, np.uint8); tiles[1, :, ::2] = 0
    >>> a = Atlas(levels=box_chain(tiles), style="crosshatch", targets=(0, 0.5), mips="box", seed=0)
    >>> d = tempfile.mkdtemp()
    >>> write_atlas(a, d).name
    'crosshatch.json'
    >>> read_atlas(Path(d) / "crosshatch.json").darkness().round(3).tolist()
    [[0.0, 0.0, 0.0], [0.5, 0.498, 0.498]]
    """
    from hatchgen.atlas import strip
    from hatchgen.io.atomic import check_writable_dir, staging_dir
    from hatchgen.io.ktx2 import encode_ktx2

    name = check_name(atlas.name if name is None else name)
    out_dir = check_writable_dir(Path(out_dir), what="out_dir")
    jobs = [(f"{name}/tone{t}_level{lv}.png", atlas.levels[lv][t])
            for t in range(atlas.tones) for lv in range(atlas.n_levels)]
    jobs.append((f"{name}_strip.png", strip(atlas, 0)))
    try:
        with staging_dir(out_dir) as stage:
            (stage / name).mkdir()
            for rel, array in jobs:
                (stage / rel).write_bytes(encode_png(array))
            (stage / f"{name}.ktx2").write_bytes(encode_ktx2(atlas))
            (stage / f"{name}.json").write_bytes(dumps_json(_index(atlas, name)))
            for path in stage.rglob("*"):
                os.chmod(path, 0o755 if path.is_dir() else 0o644)
            _swap_dir(stage / name, out_dir / name, stage / ".old-levels")
            for rel in (f"{name}_strip.png", f"{name}.ktx2", f"{name}.json"):
                os.replace(stage / rel, out_dir / rel)
    except OSError as exc:
        raise InputError(f"cannot write atlas to '{out_dir}' ({exc.strerror or exc})", keyword="out_dir") from None
    return out_dir / f"{name}.json"


# ---------------------------------------------------------------- reading

def _fail(path, problem: str):
    raise InputError(f"{path}: {problem}")


def _safe_ref(json_path: Path, ref, key: str) -> Path:
    """Resolve a file reference of the JSON; refuse absolute paths, '..' and escapes."""
    if not isinstance(ref, str) or not ref:
        _fail(json_path, f"{key} must be a relative file path, got {ref!r}")
    if "\\" in ref or ref.startswith("/") or Path(ref).is_absolute() or re.match(r"^[A-Za-z]:", ref):
        _fail(json_path, f"{key} '{ref}' is an absolute path (allowed: paths inside the JSON's directory)")
    if ".." in Path(ref).parts:
        _fail(json_path, f"{key} '{ref}' leaves the JSON's directory (allowed: paths inside it, no '..')")
    base = json_path.parent.resolve()
    full = (base / ref).resolve()
    if full != base and base not in full.parents:
        _fail(json_path, f"{key} '{ref}' resolves outside the JSON's directory (symbolic link?)")
    return full


def _load_png(json_path: Path, ref: str, full: Path, side: int) -> np.ndarray:
    from PIL import Image, UnidentifiedImageError

    if not full.is_file():
        _fail(json_path, f"level file '{ref}' is missing")
    try:
        with Image.open(full) as im:
            if im.format != "PNG":
                _fail(json_path, f"level file '{ref}' is {im.format}, not PNG")
            if im.mode != "L":
                _fail(json_path, f"level file '{ref}' has mode {im.mode} (allowed: 8-bit grayscale L)")
            if im.size != (side, side):
                _fail(json_path, f"level file '{ref}' is {im.size[0]}×{im.size[1]}, expected {side}×{side}")
            return np.asarray(im, dtype=np.uint8).copy()
    except InputError:
        raise
    except (UnidentifiedImageError, OSError, SyntaxError, ValueError) as exc:
        _fail(json_path, f"level file '{ref}' is not a readable PNG ({' '.join(str(exc).split()) or type(exc).__name__})")


def _get(doc: dict, json_path: Path, key: str, kind, check=None, allowed: str = ""):
    if key not in doc:
        _fail(json_path, f"missing key '{key}'")
    value = doc[key]
    if not isinstance(value, kind) or isinstance(value, bool) and kind is not bool or (check and not check(value)):
        _fail(json_path, f"'{key}' is {value!r}" + (f" (allowed: {allowed})" if allowed else " (wrong type)"))
    return value


def read_atlas(json_path):
    """Read and validate an atlas written by :func:`write_atlas`.

    Every problem (missing file, bad JSON, wrong format tag or version, file
    references that are absolute or leave the JSON's directory, PNGs of the
    wrong size or mode, inconsistent tones/levels) raises
    :class:`~hatchgen.errors.InputError` naming the file and what is wrong.

    Examples
    --------
    >>> read_atlas("/nonexistent/atlas.json")
    Traceback (most recent call last):
    ...
    hatchgen.errors.InputError: /nonexistent/atlas.json: no such atlas file
    """
    from hatchgen.atlas import Atlas, level_count

    json_path = Path(json_path)
    if not json_path.is_file():
        _fail(json_path, "no such atlas file" if not json_path.exists() else "is not a file")
    try:
        text = json_path.read_bytes().decode("utf-8")
        doc = json.loads(text)
    except UnicodeDecodeError:
        _fail(json_path, "is not a UTF-8 text file (expected an atlas JSON)")
    except json.JSONDecodeError as exc:
        _fail(json_path, f"is not valid JSON (line {exc.lineno} column {exc.colno}: {exc.msg})")
    except OSError as exc:
        _fail(json_path, f"cannot be read ({exc.strerror or exc})")
    if not isinstance(doc, dict):
        _fail(json_path, f"top level is {type(doc).__name__}, expected an object")
    if doc.get("format") != FORMAT:
        _fail(json_path, f"format is {doc.get('format')!r} (allowed: {FORMAT!r})")
    if doc.get("version") != VERSION:
        _fail(json_path, f"version is {doc.get('version')!r} (allowed: {VERSION})")
    size = _get(doc, json_path, "size", int, lambda s: 1 <= s <= 65536 and s & (s - 1) == 0, "a power of two")
    tones = _get(doc, json_path, "tones", int, lambda t: 1 <= t <= 1024, "1..1024")
    style = _get(doc, json_path, "style", str)
    mips = _get(doc, json_path, "mips", str)
    seed = _get(doc, json_path, "seed", int)
    targets = _get(doc, json_path, "targets", list,
                   lambda v: len(v) == tones and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v),
                   f"{tones} numbers, one per tone")
    params = doc.get("params", {})
    if not isinstance(params, dict):
        _fail(json_path, f"'params' is {params!r} (allowed: an object)")
    files = _get(doc, json_path, "files", dict)
    level_refs = files.get("levels")
    if not isinstance(level_refs, list) or len(level_refs) != tones:
        _fail(json_path, f"files.levels must list {tones} tones of level files")
    n_levels = len(level_refs[0]) if isinstance(level_refs[0], list) else -1
    if not 1 <= n_levels <= level_count(size):
        _fail(json_path, f"files.levels[0] must list 1..{level_count(size)} level files")
    if "levels" in doc and doc["levels"] != n_levels:
        _fail(json_path, f"'levels' is {doc['levels']!r} but files.levels lists {n_levels} levels per tone")
    for key in ("strip", "ktx2"):
        if key in files:
            _safe_ref(json_path, files[key], f"files.{key}")
    stacks = [np.empty((tones, size >> lv, size >> lv), np.uint8) for lv in range(n_levels)]
    for t, refs in enumerate(level_refs):
        if not isinstance(refs, list) or len(refs) != n_levels:
            _fail(json_path, f"files.levels[{t}] lists {len(refs) if isinstance(refs, list) else refs!r} "
                             f"levels, expected {n_levels} like tone 0")
        for lv, ref in enumerate(refs):
            full = _safe_ref(json_path, ref, f"files.levels[{t}][{lv}]")
            stacks[lv][t] = _load_png(json_path, ref, full, size >> lv)
    name = doc.get("name", json_path.stem)
    try:
        return Atlas(levels=tuple(stacks), style=style, targets=tuple(float(x) for x in targets), mips=mips,
                     seed=seed, name=name if isinstance(name, str) else json_path.stem, params=params)
    except ValueError as exc:
        _fail(json_path, f"inconsistent atlas ({exc})")


def atlas_files(json_path) -> list:
    """Every file an atlas JSON names (itself included), for "output equals an input" checks.

    Unreadable or malformed JSON yields just the JSON path: reading it later reports the problem.

    Examples
    --------
    >>> [p.name for p in atlas_files("/nonexistent/a.json")]
    ['a.json']
    """
    json_path = Path(json_path)
    out = [json_path]
    try:
        files = json.loads(json_path.read_text("utf-8")).get("files", {})
        refs = [files.get("strip"), files.get("ktx2")] + [r for tone in files.get("levels", []) for r in tone]
    except (OSError, ValueError, AttributeError, TypeError):
        return out
    for ref in refs:
        if isinstance(ref, str) and not Path(ref).is_absolute() and ".." not in Path(ref).parts:
            out.append(json_path.parent / ref)
    return out
