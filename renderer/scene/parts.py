"""Mesh parts in scene files: ``[parts.<group>]`` tables of per-part [style] and [material] overrides.

A part table may set any [style] or [material] key except the whole-frame
ones (:data:`~renderer.scene.sections.FRAME_STYLE_KEYS`). Each table is
validated as the scene with its overrides applied, so its errors read like
the scene's own, with ``[parts.<group>]`` in place of the section.
:meth:`renderer.scene.Scene.part` gives the scene one part is drawn with.

Examples
--------
>>> from renderer.scene import parse_scene
>>> s = parse_scene({"parts": {"lid": {"atlas": "stipple", "shininess": 8}}})
>>> s.parts
(PartSection(name='lid', overrides=(('atlas', 'stipple'), ('shininess', 8.0))),)
>>> parse_scene({"parts": {"lid": {"outline": "hull"}}})
Traceback (most recent call last):
...
hatchgen.errors.InputError: [parts.lid].outline: unknown key (a whole-frame key: set it in [style])
"""
from __future__ import annotations

import dataclasses
import difflib
from pathlib import Path

from hatchgen.errors import InputError
from renderer.scene.checks import _fail
from renderer.scene.sections import FRAME_STYLE_KEYS, MATERIAL_KEYS, SECTIONS, PartSection, StyleSection

__all__ = ["part_data", "replace_part", "parse_parts"]


def _plain(value):
    return list(value) if isinstance(value, tuple) else value


def _section_of(key: str) -> str:
    return "material" if key in MATERIAL_KEYS else "style"


def part_data(data: dict, parts: tuple, name: str) -> dict:
    """``data`` (a scene's :meth:`~renderer.scene.Scene.to_dict`) with part ``name``'s overrides applied, no parts.

    Examples
    --------
    >>> part = PartSection(name="lid", overrides=(("diffuse", (0.5, 0.5, 0.5)),))
    >>> part_data({"material": {"diffuse": [0.8, 0.8, 0.8]}, "style": {}, "parts": {}}, (part,), "lid")
    {'material': {'diffuse': [0.5, 0.5, 0.5]}, 'style': {}}
    """
    data = {k: dict(v) for k, v in data.items() if k != "parts"}
    for part in parts:
        if part.name == name:
            for key, value in part.overrides:
                data[_section_of(key)][key] = _plain(value)
    return data


def replace_part(data: dict, key: str, value) -> None:
    """Apply one ``parts.<group>`` (a table or None) or ``parts.<group>.<key>`` change to ``data`` in place.

    Examples
    --------
    >>> data = {}
    >>> replace_part(data, "lid.atlas", "stipple"); data
    {'parts': {'lid': {'atlas': 'stipple'}}}
    >>> replace_part(data, "lid", None); data
    {'parts': {}}
    """
    parts = data.setdefault("parts", {})
    name, _, sub = key.partition(".")
    if not name:
        raise InputError("parts: empty part name (allowed: parts.<group> or parts.<group>.<key>)")
    if not sub:
        if value is None:
            parts.pop(name, None)
        else:
            parts[name] = dict(value)
    elif value is None:
        parts.get(name, {}).pop(sub, None)
    else:
        parts.setdefault(name, {})[sub] = value


def parse_parts(raw, data: dict, base: Path, resolved: bool, *, validate) -> tuple:
    """Validate [parts.<group>] tables: each key is a [style] or [material] key (frame keys excluded).

    ``data`` is the whole scene dict the parts override; ``base`` and ``resolved``
    are :func:`~renderer.scene.parse_scene`'s, and ``validate`` is ``parse_scene`` itself (passed in,
    so this module does not import the parser that imports it): each part is validated as the whole
    scene with its overrides applied. Returns one
    :class:`~renderer.scene.sections.PartSection` per table, holding the
    validated (and resolved) values.
    """
    if not isinstance(raw, dict):
        _fail("[parts]", raw, "is not a table", "[parts.<group>] tables, one per mesh group")
    style_keys = [f.name for f in dataclasses.fields(StyleSection) if f.name not in FRAME_STYLE_KEYS]
    allowed = style_keys + list(MATERIAL_KEYS)
    out = []
    for name, table in raw.items():
        where = f"[parts.{name}]"
        if not isinstance(table, dict):
            _fail(where, table, "is not a table", f"{where} with keys from [style] and [material]")
        for key in table:
            if key not in allowed:
                close = difflib.get_close_matches(key, allowed, n=1, cutoff=0.5)
                hint = f"did you mean {close[0]!r}?" if close else f"allowed: {', '.join(allowed)}"
                if key in FRAME_STYLE_KEYS:
                    hint = "a whole-frame key: set it in [style]"
                raise InputError(f"{where}.{key}: unknown key ({hint})")
        merged = {k: dict(v) for k, v in data.items() if k in SECTIONS}
        for key, value in table.items():
            merged.setdefault(_section_of(key), {})[key] = value
        try:
            scene = validate(merged, base_dir=base, resolved=resolved)
        except InputError as exc:
            msg = str(exc).replace("[style]", where).replace("[material]", where)
            raise InputError(msg) from None
        overrides = []
        for key in table:  # keep validated (and resolved) values
            section = scene.material if key in MATERIAL_KEYS else scene.style
            overrides.append((key, getattr(section, key)))
        out.append(PartSection(name=str(name), overrides=tuple(overrides)))
    return tuple(out)
