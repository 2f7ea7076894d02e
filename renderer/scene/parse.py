"""Scenes: TOML files -> validated, frozen dataclasses; effects(scene) -> the features to build.

Every key has a default, so an empty file (or no file) is the teapot in
pen-and-ink array mode. Bad values raise :class:`~hatchgen.errors.InputError`
naming ``[section].key``, the value and what is allowed; an unknown key gets
the closest valid key as a suggestion. Paths (``[mesh].source``,
``[style].atlas`` when it ends in ``.json``) resolve relative to the scene file.

This module parses and validates; the sections with their defaults and
allowed values are :mod:`renderer.scene.sections`, ``[parts.<group>]``
overrides :mod:`renderer.scene.parts`, :func:`effects`
:mod:`renderer.scene.effects` (all re-exported here).

Examples
--------
>>> s = parse_scene({})
>>> s.mesh.source, s.style.shader, s.style.mode, s.output.size
('teapot', 'penink', 'array', (1024, 1024))
>>> sorted(effects(s))  # doctest: +NORMALIZE_WHITESPACE
['AA_EDGE', 'BLEND', 'FRAGMENT_LIGHTING', 'HIGHLIGHTS', 'MAPPING_LEVEL', 'MAPPING_SEAMLESS', 'MIPMAP',
 'MODE_ARRAY', 'SHADER_PENINK', 'SILHOUETTES']
>>> sorted(effects(s.replace(**{"style.shader": "basic", "style.highlights": False, "output.samples": 0})))
['FRAGMENT_LIGHTING', 'SHADER_BASIC']
"""
from __future__ import annotations

import dataclasses
import difflib
from dataclasses import dataclass
from pathlib import Path

from hatchgen.errors import InputError
from renderer.scene.effects import effects
from renderer.scene.parts import parse_parts, part_data, replace_part
from renderer.scene.schema import check_keys, parse_section
from renderer.scene.sections import (ATLAS_PRESETS, BUILTIN_MESHES, FILTERS, FRAME_STYLE_KEYS, MODES, PARSE_ORDER,
                                     SHADERS, CameraSection, GoochSection, LightSection, MaterialSection, MeshSection,
                                     OutputSection, PartSection, StyleSection)
from renderer.scene.sections import SECTIONS as _SECTIONS

__all__ = ["Scene", "load_scene", "parse_scene", "effects", "SHADERS", "MODES", "FILTERS", "BUILTIN_MESHES",
           "ATLAS_PRESETS",
           # re-exported from renderer.scene.sections, where they are defined
           "FRAME_STYLE_KEYS", "MeshSection", "MaterialSection", "LightSection", "CameraSection", "StyleSection",
           "GoochSection", "PartSection", "OutputSection"]


@dataclass(frozen=True)
class Scene:
    """A validated scene. Build with :func:`load_scene` / :func:`parse_scene`; change with :meth:`replace`."""

    mesh: MeshSection = MeshSection()
    material: MaterialSection = MaterialSection()
    light: LightSection = LightSection()
    camera: CameraSection = CameraSection()
    style: StyleSection = StyleSection()
    output: OutputSection = OutputSection()
    gooch: GoochSection = GoochSection()
    parts: tuple = ()                   # PartSection per mesh group named in [parts.<group>]
    base_dir: str = "."

    def part(self, name: str) -> "Scene":
        """The scene one mesh part is drawn with: [style] and [material] with its overrides, no parts.

        Examples
        --------
        >>> s = parse_scene({"parts": {"lid": {"atlas": "stipple", "diffuse": [0.5, 0.5, 0.5]}}})
        >>> s.part("lid").style.atlas, s.part("lid").material.diffuse, s.part("body").style.atlas
        ('stipple', (0.5, 0.5, 0.5), 'crosshatch')
        """
        return parse_scene(part_data(self.to_dict(), self.parts, name), base_dir=self.base_dir, resolved=True)

    def to_dict(self) -> dict:
        """Nested plain dict (TOML-like; None values left out)."""
        out = {}
        for name in _SECTIONS:
            sec = dataclasses.asdict(getattr(self, name))
            out[name] = {k: (list(v) if isinstance(v, tuple) else v) for k, v in sec.items() if v is not None}
        if self.parts:
            out["parts"] = {p.name: {k: (list(v) if isinstance(v, tuple) else v) for k, v in p.overrides}
                            for p in self.parts}
        return out

    def replace(self, **changes) -> "Scene":
        """A new validated scene with ``"section.key"`` values replaced.

        Examples
        --------
        >>> parse_scene({}).replace(**{"style.shader": "toon", "output.size": [64, 32]}).output.size
        (64, 32)
        >>> try:
        ...     parse_scene({}).replace(**{"style.shadr": "toon"})
        ... except InputError as exc:
        ...     print(exc)
        [style].shadr: unknown key (did you mean 'shader'?)
        """
        data = self.to_dict()
        for dotted, value in changes.items():
            section, _, key = dotted.partition(".")
            if section == "parts":
                replace_part(data, key, value)
                continue
            if section not in _SECTIONS or not key:
                raise InputError(f"{dotted}: unknown scene key (allowed: section.key with section in {', '.join(_SECTIONS)})")
            if key in ("position", "directional") and section == "light" and value is not None:
                data["light"].pop("position", None)
                data["light"].pop("directional", None)
            if value is None:
                data[section].pop(key, None)
            else:
                data[section][key] = value
            if section == "camera" and key != "auto" and "camera.auto" not in changes:
                data["camera"]["auto"] = False     # a camera that is set is obeyed
        return parse_scene(data, base_dir=self.base_dir, resolved=True)


def parse_scene(data: dict, *, base_dir: str | Path = ".", resolved: bool = False) -> Scene:
    """Validate a nested dict (as parsed from TOML) into a :class:`Scene`: a loop over the declared keys.

    Each section is checked key by key against its declaration (:mod:`renderer.scene.sections`,
    :func:`renderer.scene.schema.parse_section`); unknown sections and keys are refused first.

    Parameters
    ----------
    data : dict
        ``{section: {key: value}}``; missing sections and keys take their defaults.
    base_dir : path
        Directory relative paths resolve against (the scene file's directory).
    resolved : bool
        Paths in ``data`` are already absolute (used by :meth:`Scene.replace`).

    Examples
    --------
    >>> parse_scene({"camera": {"fov": 30}}).camera.fov
    30.0
    >>> parse_scene({"stlye": {}})
    Traceback (most recent call last):
    ...
    hatchgen.errors.InputError: [stlye]: unknown section (did you mean [style]?)
    """
    base = Path(base_dir).resolve()
    for name in data:
        if name not in _SECTIONS and name != "parts":
            close = difflib.get_close_matches(name, list(_SECTIONS) + ["parts"], n=1, cutoff=0.5)
            hint = f"did you mean [{close[0]}]?" if close else f"allowed: {', '.join(_SECTIONS)}"
            raise InputError(f"[{name}]: unknown section ({hint})")
    raw = {name: data.get(name, {}) for name in _SECTIONS}
    for name, cls in _SECTIONS.items():
        check_keys(name, raw[name], cls)
    sections = {}
    for name in PARSE_ORDER:
        if name == "light" and "position" in raw[name] and "directional" in raw[name]:
            raise InputError("[light].position / [light].directional: both given (allowed: one of them, or theta/phi/r)")
        sections[name] = parse_section(name, raw[name], _SECTIONS[name], base=base, resolved=resolved)
    parts = parse_parts(data["parts"], data, base, resolved, validate=parse_scene) if "parts" in data else ()
    return Scene(**sections, parts=parts, base_dir=str(base))


def load_scene(path: str | Path | None = None, *, overrides: dict | None = None) -> Scene:
    """Read a scene (``None``: all defaults) and apply ``{"section.key": value}`` overrides.

    ``path`` is a ``.toml`` file, or the name of a shipped scene (``hatchrender scenes`` lists them;
    :func:`renderer.resources.scene_names`) when no file of that name exists.

    Examples
    --------
    >>> load_scene(None, overrides={"style.shader": "toon"}).style.shader
    'toon'
    """
    import tomllib

    if path is None:
        scene = parse_scene({})
    else:
        path = _scene_file(path)
        try:
            text = path.read_text(encoding="utf-8")
        except FileNotFoundError:
            from renderer.resources import scene_names

            raise InputError(f"SCENE: '{path}' does not exist (allowed: a .toml scene file, "
                             f"or a shipped scene: {', '.join(scene_names())})") from None
        except (OSError, UnicodeDecodeError) as exc:
            raise InputError(f"SCENE: '{path}' cannot be read ({exc})") from None
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise InputError(f"SCENE: '{path}' is not valid TOML ({exc})") from None
        scene = parse_scene(data, base_dir=path.resolve().parent)
    return scene.replace(**overrides) if overrides else scene


def _scene_file(spec) -> Path:
    """A scene argument as a file: an existing path, else a shipped scene's file by name."""
    from renderer.resources import scene_names, scene_path

    path = Path(spec)
    if not path.exists() and path.suffix == "" and str(spec) in scene_names():
        return scene_path(str(spec))
    return path
