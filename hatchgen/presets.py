"""Named atlases and ramps, generated on first use and cached on disk.

``load_atlas(spec)`` accepts

- a generated preset: ``crosshatch``, ``stipple``, ``bricks`` (made by
  :func:`hatchgen.tam.make_atlas` with ``size``, ``tones``, ``mips``, ``seed``);
- a hand-drawn preset: ``pencil``, ``comic`` (read from
  ``assets/atlases/handdrawn/<name>.json``; size/tones/mips/seed do not apply);
- a seed key, as in the seed's viewer: ``p`` = pencil, ``o`` = crosshatch,
  ``i`` = comic, ``u`` = bricks;
- a path to an atlas ``.json`` written by :func:`hatchgen.io.png_json.write_atlas`.

Cache: directory ``cache_dir`` or ``$HATCHGEN_CACHE`` or ``$XDG_CACHE_HOME/hatchgen`` or ``~/.cache/hatchgen``.
An entry is keyed by a SHA-256 of all parameters plus :data:`GENERATOR_VERSION`
(and ``hatchgen.tam.GENERATOR_VERSION`` when the generator defines one), so a
change of generator invalidates old entries. Atlases are stored with
``write_atlas`` in ``atlas-<style>-<size>-<key>/``; ramps as
``ramp-<kind>-<key>.npy``. Entries are published by an atomic rename of a
fully written temporary directory (or file), so two processes generating the
same entry at once both succeed and leave one valid entry. Every cache miss in
this process appends its key to :data:`GENERATED`.
"""
from __future__ import annotations

import difflib
import hashlib
import io
import json
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

from hatchgen.errors import InputError
from hatchgen.names import GENERATED_PRESETS, HANDDRAWN_PRESETS, PRESET_NAMES, SEED_KEYS

__all__ = ["GENERATED", "GENERATOR_VERSION", "GENERATED_PRESETS", "HANDDRAWN_PRESETS", "SEED_KEYS",
           "load_atlas", "load_ramp", "load_threshold", "cache_root", "atlas_key", "ramp_key", "handdrawn_dir"]

GENERATED: list = []
GENERATOR_VERSION = "hatchgen-presets-1"
ALLOWED = PRESET_NAMES  # the names are declared in hatchgen.names


def handdrawn_dir() -> Path:
    """The shipped hand-drawn sets (the data package ``hatchgen.assets``; see :mod:`hatchgen.resources`)."""
    from hatchgen.resources import handdrawn_dir as shipped

    return shipped()


def cache_root(cache_dir=None) -> Path:
    """The cache directory: ``cache_dir``, else ``$HATCHGEN_CACHE``, else ``$XDG_CACHE_HOME/hatchgen``
    (an absolute ``XDG_CACHE_HOME`` only, as the XDG base directory spec says), else ``~/.cache/hatchgen``.

    Examples
    --------
    >>> str(cache_root("/tmp/mine"))
    '/tmp/mine'
    """
    if cache_dir is not None:
        return Path(cache_dir)
    env = os.environ.get("HATCHGEN_CACHE")
    if env:
        return Path(env)
    xdg = os.environ.get("XDG_CACHE_HOME", "")
    base = Path(xdg) if xdg and Path(xdg).is_absolute() else Path.home() / ".cache"
    return base / "hatchgen"


def _version() -> str:
    import importlib

    tam = importlib.import_module("hatchgen.tam")  # through sys.modules: tests swap the generator there
    return f"{GENERATOR_VERSION}/tam-{getattr(tam, 'GENERATOR_VERSION', '0')}"


def _digest(params: dict) -> str:
    text = json.dumps(params, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:20]


def atlas_key(style, *, size, tones, mips, seed) -> str:
    """Cache key of a generated atlas: ``atlas-<style>-<size>-<hash>``.

    Examples
    --------
    >>> atlas_key("crosshatch", size=64, tones=5, mips="strokes", seed=0).startswith("atlas-crosshatch-64-")
    True
    """
    params = {"kind": "atlas", "style": style, "size": int(size), "tones": int(tones), "mips": mips,
              "seed": int(seed), "supersample": 2, "targets": None, "version": _version()}
    return f"atlas-{style}-{int(size)}-{_digest(params)}"


def ramp_key(params: dict) -> str:
    """Cache key of a ramp from its canonical parameters (see :func:`hatchgen.ramps.ramp_params`)."""
    return f"ramp-{params['kind']}-{_digest({**params, 'version': GENERATOR_VERSION})}"


def _unknown(spec, what: str):
    match = difflib.get_close_matches(str(spec), list(ALLOWED), n=1, cutoff=0.5)
    hint = f"; did you mean '{match[0]}'?" if match else ""
    raise InputError(
        f"{what}: {str(spec)!r} is not a known atlas (allowed: {', '.join(GENERATED_PRESETS + HANDDRAWN_PRESETS)}, "
        f"seed keys {', '.join(f'{k}={v}' for k, v in SEED_KEYS.items())}, or a path to an atlas .json){hint}"
    )


def _is_path(spec) -> bool:
    if isinstance(spec, os.PathLike):
        return True
    s = str(spec)
    return s.endswith(".json") or "/" in s or os.sep in s


def load_atlas(spec, *, size=512, tones=5, mips="strokes", seed=0, cache_dir=None, what="atlas"):
    """An :class:`~hatchgen.atlas.Atlas` by preset name, seed key or path (see the module docstring).

    Parameters
    ----------
    spec : str or path-like
        ``crosshatch | stipple | bricks | pencil | comic | p | o | i | u`` or a
        path to an atlas JSON.
    size, tones, mips, seed :
        Parameters of generated presets (ignored for hand-drawn sets and paths).
    cache_dir : path-like, optional
        Cache directory (default :func:`cache_root`).
    what : str
        Name of the input in error messages (e.g. ``--atlas`` or ``[style].atlas``).

    Examples
    --------
    >>> load_atlas("crosshach")
    Traceback (most recent call last):
    ...
    hatchgen.errors.InputError: atlas: 'crosshach' is not a known atlas (allowed: ...); did you mean 'crosshatch'?
    """
    from hatchgen.io.png_json import read_atlas

    if _is_path(spec):
        return read_atlas(Path(spec))
    if not isinstance(spec, str):
        _unknown(spec, what)
    name = SEED_KEYS.get(spec, spec)
    if name in HANDDRAWN_PRESETS:
        path = handdrawn_dir() / f"{name}.json"
        if not path.is_file():
            raise InputError(f"{what}: hand-drawn set '{name}' is not installed ({path} is missing; "
                             "create it with 'hatchgen import')")
        return read_atlas(path)
    if name not in GENERATED_PRESETS:
        _unknown(spec, what)
    return _cached_atlas(name, size=size, tones=tones, mips=mips, seed=seed, cache_dir=cache_dir)


def _cached_atlas(style, *, size, tones, mips, seed, cache_dir):
    from hatchgen.io.atomic import check_writable_dir
    from hatchgen.io.png_json import read_atlas, write_atlas

    key = atlas_key(style, size=size, tones=tones, mips=mips, seed=seed)
    root = cache_root(cache_dir)
    entry = root / key
    index = entry / f"{style}.json"
    if index.is_file():
        try:
            return read_atlas(index)
        except InputError:
            pass  # a damaged entry: regenerate and replace it below
    from hatchgen.tam import make_atlas

    atlas = make_atlas(style, size=size, tones=tones, mips=mips, seed=seed)
    GENERATED.append(key)
    check_writable_dir(root, what="cache directory")
    tmp = Path(tempfile.mkdtemp(prefix=f".{key}.", dir=root))
    try:
        write_atlas(atlas, tmp, name=style)
        _publish_dir(tmp, entry)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return atlas


def _publish_dir(tmp: Path, entry: Path) -> None:
    """Rename a complete temporary directory to ``entry``; if another process won, keep theirs."""
    try:
        os.rename(tmp, entry)
        return
    except OSError:
        pass
    if entry.exists():
        from hatchgen.io.png_json import read_atlas

        jsons = list(entry.glob("*.json"))
        try:
            if jsons:
                read_atlas(jsons[0])
                return  # a valid entry from a concurrent writer
        except InputError:
            pass
        aside = Path(tempfile.mkdtemp(prefix=f".{entry.name}.old.", dir=entry.parent))
        try:
            os.replace(entry, aside / "old")
        except OSError:
            pass
        try:
            os.rename(tmp, entry)
        except OSError:
            pass
        shutil.rmtree(aside, ignore_errors=True)


def load_ramp(kind, *, cache_dir=None, **options) -> np.ndarray:
    """A toon ramp (see :func:`hatchgen.ramps.make_ramp`), cached on disk as ``.npy``.

    Examples
    --------
    >>> import tempfile
    >>> load_ramp("edge", width=8, cache_dir=tempfile.mkdtemp()).tolist()
    [0, 0, 255, 255, 255, 255, 255, 255]
    """
    from hatchgen.io.atomic import atomic_write_bytes, check_writable_dir
    from hatchgen.ramps import make_ramp, ramp_params

    params = ramp_params(kind, **options)
    key = ramp_key(params)
    root = cache_root(cache_dir)
    path = root / f"{key}.npy"
    if path.is_file():
        try:
            ramp = np.load(path, allow_pickle=False)
            if ramp.dtype == np.uint8 and ramp.shape == (params["width"],):
                return ramp
        except (OSError, ValueError):
            pass
    ramp = make_ramp(kind, **options)
    GENERATED.append(key)
    check_writable_dir(root, what="cache directory")
    buf = io.BytesIO()
    np.save(buf, ramp, allow_pickle=False)
    atomic_write_bytes(path, buf.getvalue())
    return ramp


#: bump when hatchgen.threshold changes what it computes
THRESHOLD_VERSION = "threshold-2"


def load_threshold(atlas, *, calibrate: str = "nearest", cache_dir=None) -> tuple:
    """:func:`hatchgen.threshold.threshold_levels` of ``atlas``, cached on disk as ``.npz`` (no pickle).

    The key is a SHA-256 of the atlas's pixels, its seed, the calibration and
    :data:`THRESHOLD_VERSION`, so any atlas (preset, imported or in memory) is cached.

    Examples
    --------
    >>> import tempfile
    >>> from hatchgen.atlas import Atlas
    >>> from hatchgen.mips import box_chain
    >>> tiles = np.full((2, 8, 8), 255, np.uint8); tiles[1, :, ::2] = 0
    >>> a = Atlas(levels=box_chain(tiles), style="crosshatch", targets=(0, .5), mips="box", seed=0)
    >>> d = tempfile.mkdtemp()
    >>> first, again = load_threshold(a, cache_dir=d), load_threshold(a, cache_dir=d)
    >>> all(np.array_equal(x, y) for x, y in zip(first, again)), [lv.shape for lv in again][:2]
    (True, [(8, 8, 2), (4, 4, 2)])
    """
    import hashlib

    from hatchgen.io.atomic import atomic_write_bytes, check_writable_dir
    from hatchgen.threshold import threshold_levels

    digest = hashlib.sha256(f"{THRESHOLD_VERSION}|{calibrate}|{atlas.seed}".encode())
    for level in atlas.levels:
        digest.update(repr(level.shape).encode())
        digest.update(np.ascontiguousarray(level).tobytes())
    key = f"threshold-{calibrate}-{digest.hexdigest()[:24]}"
    root = cache_root(cache_dir)
    path = root / f"{key}.npz"
    if path.is_file():
        try:
            with np.load(path, allow_pickle=False) as data:
                levels = tuple(data[f"level{i}"] for i in range(atlas.n_levels))
            if all(lv.shape[:2] == al.shape[1:] for lv, al in zip(levels, atlas.levels)):
                return levels
        except (OSError, ValueError, KeyError):
            pass
    levels = threshold_levels(atlas, calibrate=calibrate)
    GENERATED.append(key)
    check_writable_dir(root, what="cache directory")
    buf = io.BytesIO()
    np.savez(buf, **{f"level{i}": lv for i, lv in enumerate(levels)})
    atomic_write_bytes(path, buf.getvalue())
    return levels
