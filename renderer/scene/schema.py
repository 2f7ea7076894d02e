"""The declared scene schema: each key's type, default, range and one-line help, beside the key.

The section dataclasses (:mod:`renderer.scene.sections`) declare every key with :func:`key`:
``tessellation: int = key("integer", 12, "teapot / primitive subdivision", lo=1, hi=64)``. From
that one declaration come

- validation: :func:`parse_section` checks a TOML table key by key (``[section].key: value ...
  (allowed: ...)`` messages, unknown keys with "did you mean");
- :func:`renderer.scene.describe.json_schema`: a JSON Schema of the scene file (``hatchrender schema``;
  editors such as Taplo or VS Code "Even Better TOML" read it for completion and checking);
- :func:`renderer.scene.describe.markdown_table`: the README's table of scene keys.

Key types: ``number``, ``integer``, ``boolean``, ``choice`` (``choices``), ``vector`` (``n``
numbers in ``lo..hi``), ``point`` (an optional vector: no default), ``direction`` (an optional
non-zero vector), ``uv`` (a number or ``[u, v]``, positive), ``pow2`` (a power of two in
``lo..hi``), ``size`` (``[W, H]``), ``samples`` (an MSAA count of ``choices``), ``mesh`` (a built-in
mesh or a mesh file), ``atlas`` (a preset or an atlas ``.json``), ``auto`` (a boolean whose default
is true only when none of ``unless`` is given).

Examples
--------
>>> from renderer.scene.sections import MeshSection
>>> spec = spec_of(MeshSection, "tessellation")
>>> spec.kind, spec.default, spec.lo, spec.hi
('integer', 12, 1, 64)
"""
from __future__ import annotations

import dataclasses
import difflib
import math
import numbers
from dataclasses import dataclass
from pathlib import Path

from hatchgen.errors import InputError
from renderer.scene.checks import _boolean, _choice, _fail, _integer, _number, _vector

__all__ = ["Key", "key", "spec_of", "keys_of", "check_keys", "parse_section"]


@dataclass(frozen=True)
class Key:
    """One scene key: how it is checked and documented (see the module docstring for the kinds)."""

    kind: str
    default: object
    help: str
    lo: float = -math.inf
    hi: float = math.inf
    lo_open: bool = False
    choices: tuple = ()
    n: int = 3
    frame: bool = False       # [style] key of the whole frame: not allowed in [parts.<group>]
    unless: tuple = ()        # kind "auto": keys whose presence makes the default false
    first: bool = False       # checked before the other keys of its section (keeps the order of messages)


def key(kind: str, default, help: str, **options):
    """A dataclass field whose metadata holds its :class:`Key` (default: ``default``)."""
    spec = Key(kind, default, help, **options)
    return dataclasses.field(default=default, metadata={"key": spec})


def spec_of(section_cls, name: str) -> Key:
    return next(f.metadata["key"] for f in dataclasses.fields(section_cls) if f.name == name)


def keys_of(section_cls) -> dict:
    """name -> :class:`Key` of a section dataclass, in declaration order."""
    return {f.name: f.metadata["key"] for f in dataclasses.fields(section_cls) if "key" in f.metadata}


# -- validation ----------------------------------------------------------------------------
def _resolve(path: str, base_dir: Path) -> str:
    p = Path(path).expanduser()
    return str(p if p.is_absolute() else (base_dir / p).resolve())


def _check_mesh(where, value, spec, ctx):
    from renderer.meshes.formats import BUILTIN_MESHES, MESH_SUFFIXES

    if not isinstance(value, str) or not value:
        _fail(where, value, "is not a mesh name or path", f"{', '.join(BUILTIN_MESHES)} or a mesh file path")
    if value in BUILTIN_MESHES:
        return value
    if not value.lower().endswith(MESH_SUFFIXES) and not Path(value).suffix:
        _fail(where, value, "is not a built-in mesh or a mesh file",
              f"{', '.join(BUILTIN_MESHES)} or a path ending in {', '.join(MESH_SUFFIXES)}")
    value = value if ctx["resolved"] else _resolve(value, ctx["base"])
    if not Path(value).is_file():
        _fail(where, value, "does not exist", "an existing mesh file, relative to the scene file")
    return value


def _check_atlas(where, value, spec, ctx):
    presets = spec.choices
    if not isinstance(value, str) or not value:
        _fail(where, value, "is not an atlas name or path", f"{', '.join(presets)} or an atlas .json path")
    if value.endswith(".json"):
        value = value if ctx["resolved"] else _resolve(value, ctx["base"])
        if not Path(value).is_file():
            _fail(where, value, "does not exist", "an existing atlas .json, relative to the scene file")
    elif value not in presets:
        match = difflib.get_close_matches(value, presets, n=1, cutoff=0.5)
        hint = f"; did you mean '{match[0]}'?" if match else ""
        raise InputError(f"{where}: {value!r} is not a known atlas (allowed: {', '.join(presets)} "
                         f"or an atlas .json path){hint}")
    return value


def _check_uv(where, value, spec, ctx):
    uv = (value, value) if isinstance(value, numbers.Real) and not isinstance(value, bool) else value
    out = _vector(where, uv, spec.lo, spec.hi, n=2)
    if min(out) <= 0:
        _fail(where, uv, "is not positive", "a number or [u, v] in (0, 1e6]")
    return out


def _check_pow2(where, value, spec, ctx):
    size = _integer(where, value, spec.lo, spec.hi)
    if size & (size - 1):
        _fail(where, size, "is not a power of two", f"{spec.lo}, {2 * spec.lo}, ..., {spec.hi}")
    return size


def _check_size(where, value, spec, ctx):
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        _fail(where, value, "is not [width, height]", f"[W, H] with each in {spec.lo}..{spec.hi}")
    return tuple(_integer(where, v, spec.lo, spec.hi) for v in value)


def _check_samples(where, value, spec, ctx):
    samples = _integer(where, value, spec.lo, spec.hi)
    if samples not in spec.choices:
        _fail(where, samples, "is not a sample count", ", ".join(map(str, spec.choices)))
    return samples


def _check_direction(where, value, spec, ctx):
    out = _vector(where, value, spec.lo, spec.hi)
    if sum(v * v for v in out) <= 1e-24:
        _fail(where, value, "has zero length", "a non-zero direction towards the light")
    return out


_CHECKS = {
    "number": lambda where, v, s, ctx: _number(where, v, s.lo, s.hi, lo_open=s.lo_open),
    "integer": lambda where, v, s, ctx: _integer(where, v, s.lo, s.hi),
    "boolean": lambda where, v, s, ctx: _boolean(where, v),
    "auto": lambda where, v, s, ctx: _boolean(where, v),
    "choice": lambda where, v, s, ctx: _choice(where, v, s.choices),
    "vector": lambda where, v, s, ctx: _vector(where, v, s.lo, s.hi, n=s.n),
    "point": lambda where, v, s, ctx: _vector(where, v, s.lo, s.hi, n=s.n),
    "direction": _check_direction,
    "uv": _check_uv,
    "pow2": _check_pow2,
    "size": _check_size,
    "samples": _check_samples,
    "mesh": _check_mesh,
    "atlas": _check_atlas,
}


def check_keys(name: str, raw, section_cls) -> None:
    """``raw`` is a table whose keys are all keys of ``section_cls`` (else InputError, with "did you mean")."""
    keys = [f.name for f in dataclasses.fields(section_cls)]
    if not isinstance(raw, dict):
        _fail(f"[{name}]", raw, "is not a table", f"[{name}] with keys {', '.join(keys)}")
    for k in raw:
        if k not in keys:
            close = difflib.get_close_matches(k, keys, n=1, cutoff=0.5)
            hint = f"did you mean {close[0]!r}?" if close else f"allowed: {', '.join(keys)}"
            raise InputError(f"[{name}].{k}: unknown key ({hint})")


def parse_section(name: str, raw: dict, section_cls, *, base: Path, resolved: bool):
    """Validate one TOML table into its section dataclass: a loop over the declared keys.

    Keys marked ``first`` are checked first (in declaration order), then the others; a missing
    key takes its default (``auto`` keys: true only when none of their ``unless`` keys is given;
    ``point`` and ``direction`` keys: None). Unknown keys are :func:`check_keys`'s (called before).

    Examples
    --------
    >>> from renderer.scene.sections import CameraSection
    >>> parse_section("camera", {"fov": 30}, CameraSection, base=Path("."), resolved=False)
    CameraSection(theta=1.2, phi=0.0, r=3.5, fov=30.0, auto=False)
    >>> parse_section("camera", {"fov": 300}, CameraSection, base=Path("."), resolved=False)
    Traceback (most recent call last):
    ...
    hatchgen.errors.InputError: [camera].fov: 300 is out of range (allowed: [1.0, 170.0])
    """
    ctx = {"base": base, "resolved": resolved}
    specs = keys_of(section_cls)
    order = [k for k, s in specs.items() if s.first] + [k for k, s in specs.items() if not s.first]
    values = {}
    for k in order:
        spec = specs[k]
        if k in raw:
            values[k] = _CHECKS[spec.kind](f"[{name}].{k}", raw[k], spec, ctx)
        elif spec.kind == "auto":
            values[k] = not any(u in raw for u in spec.unless)
        elif spec.kind in ("point", "direction"):
            values[k] = None
        else:
            values[k] = _CHECKS[spec.kind](f"[{name}].{k}", spec.default, spec, ctx)
    return section_cls(**values)
