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
['AA_EDGE', 'BLEND', 'FRAGMENT_LIGHTING', 'HIGHLIGHTS', 'MIPMAP', 'MODE_ARRAY', 'SHADER_PENINK', 'SILHOUETTES']
>>> sorted(effects(s.replace(**{"style.shader": "basic", "style.highlights": False, "output.samples": 0})))
['FRAGMENT_LIGHTING', 'SHADER_BASIC']
"""
from __future__ import annotations

import dataclasses
import difflib
import numbers
from dataclasses import dataclass
from pathlib import Path

from hatchgen.errors import InputError
from renderer.scene.checks import _boolean, _choice, _fail, _integer, _number, _vector
from renderer.scene.effects import effects
from renderer.scene.parts import parse_parts, part_data, replace_part
from renderer.scene.sections import (AA_METHODS, ATLAS_PRESETS, BUILTIN_MESHES, DIRECTIONS, FILTERS, FRAME_STYLE_KEYS,
                                     LIGHTING, MIPS, MODES, NORMAL_SOURCES, OUTLINES, PAPER_TEXTURES, SAMPLES, SHADERS,
                                     TEXTURES, THRESHOLD_CALIBRATIONS,
                                     CameraSection, GoochSection, LightSection, MaterialSection, MeshSection,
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


_MESH_SUFFIXES = (".obj", ".ply", ".stl", ".glb", ".gltf", ".off")


def _resolve(path: str, base_dir: Path) -> str:
    p = Path(path).expanduser()
    return str(p if p.is_absolute() else (base_dir / p).resolve())


def _check_section(name, raw, cls):
    if not isinstance(raw, dict):
        _fail(f"[{name}]", raw, "is not a table", f"[{name}] with keys {', '.join(f.name for f in dataclasses.fields(cls))}")
    keys = [f.name for f in dataclasses.fields(cls)]
    for key in raw:
        if key not in keys:
            close = difflib.get_close_matches(key, keys, n=1, cutoff=0.5)
            hint = f"did you mean {close[0]!r}?" if close else f"allowed: {', '.join(keys)}"
            raise InputError(f"[{name}].{key}: unknown key ({hint})")


def parse_scene(data: dict, *, base_dir: str | Path = ".", resolved: bool = False) -> Scene:
    """Validate a nested dict (as parsed from TOML) into a :class:`Scene`.

    Parameters
    ----------
    data : dict
        ``{section: {key: value}}``; missing sections and keys take their defaults.
    base_dir : path
        Directory relative paths resolve against (the scene file's directory).
    resolved : bool
        Paths in ``data`` are already absolute (used by :meth:`Scene.replace`).
    """
    base = Path(base_dir).resolve()
    for name in data:
        if name not in _SECTIONS and name != "parts":
            close = difflib.get_close_matches(name, list(_SECTIONS) + ["parts"], n=1, cutoff=0.5)
            hint = f"did you mean [{close[0]}]?" if close else f"allowed: {', '.join(_SECTIONS)}"
            raise InputError(f"[{name}]: unknown section ({hint})")
    raw = {name: data.get(name, {}) for name in _SECTIONS}
    for name, cls in _SECTIONS.items():
        _check_section(name, raw[name], cls)
    m, mat, li, cam, st, out, gch = (raw[k] for k in _SECTIONS)
    d = {k: cls() for k, cls in _SECTIONS.items()}

    source = m.get("source", d["mesh"].source)
    if not isinstance(source, str) or not source:
        _fail("[mesh].source", source, "is not a mesh name or path", f"{', '.join(BUILTIN_MESHES)} or a mesh file path")
    if source not in BUILTIN_MESHES:
        if not source.lower().endswith(_MESH_SUFFIXES) and not Path(source).suffix:
            _fail("[mesh].source", source, "is not a built-in mesh or a mesh file",
                  f"{', '.join(BUILTIN_MESHES)} or a path ending in {', '.join(_MESH_SUFFIXES)}")
        source = source if resolved else _resolve(source, base)
        if not Path(source).is_file():
            _fail("[mesh].source", source, "does not exist", "an existing mesh file, relative to the scene file")
    mesh = MeshSection(source=source, tessellation=_integer("[mesh].tessellation", m.get("tessellation", d["mesh"].tessellation), 1, 64),
                       crease_angle=_number("[mesh].crease_angle", m.get("crease_angle", d["mesh"].crease_angle), 0.0, 180.0),
                       normals=_choice("[mesh].normals", m.get("normals", d["mesh"].normals), NORMAL_SOURCES))

    material = MaterialSection(
        **{k: _vector(f"[material].{k}", mat.get(k, getattr(d["material"], k)), 0.0, 16.0)
           for k in ("emissive", "ambient", "diffuse", "specular")},
        shininess=_number("[material].shininess", mat.get("shininess", d["material"].shininess), 0.0, 1e5),
    )

    if "position" in li and "directional" in li:
        raise InputError("[light].position / [light].directional: both given (allowed: one of them, or theta/phi/r)")
    directional = None
    if "directional" in li:
        directional = _vector("[light].directional", li["directional"], -1e6, 1e6)
        if sum(v * v for v in directional) <= 1e-24:
            _fail("[light].directional", li["directional"], "has zero length", "a non-zero direction towards the light")
    light = LightSection(
        theta=_number("[light].theta", li.get("theta", d["light"].theta), -1e3, 1e3),
        phi=_number("[light].phi", li.get("phi", d["light"].phi), -1e3, 1e3),
        r=_number("[light].r", li.get("r", d["light"].r), -1e6, 1e6),
        position=_vector("[light].position", li["position"], -1e6, 1e6) if "position" in li else None,
        directional=directional,
        color=_vector("[light].color", li.get("color", d["light"].color), 0.0, 16.0),
        ambient=_vector("[light].ambient", li.get("ambient", d["light"].ambient), 0.0, 16.0),
    )

    camera = CameraSection(
        theta=_number("[camera].theta", cam.get("theta", d["camera"].theta), -1e3, 1e3),
        phi=_number("[camera].phi", cam.get("phi", d["camera"].phi), -1e3, 1e3),
        r=_number("[camera].r", cam.get("r", d["camera"].r), -1e6, 1e6),
        fov=_number("[camera].fov", cam.get("fov", d["camera"].fov), 1.0, 170.0),
        auto=_boolean("[camera].auto", cam.get("auto", not any(k in cam for k in ("theta", "phi", "r", "fov")))),
    )

    sd = d["style"]
    atlas = st.get("atlas", sd.atlas)
    if not isinstance(atlas, str) or not atlas:
        _fail("[style].atlas", atlas, "is not an atlas name or path", f"{', '.join(ATLAS_PRESETS)} or an atlas .json path")
    if atlas.endswith(".json"):
        atlas = atlas if resolved else _resolve(atlas, base)
        if not Path(atlas).is_file():
            _fail("[style].atlas", atlas, "does not exist", "an existing atlas .json, relative to the scene file")
    elif atlas not in ATLAS_PRESETS:
        match = difflib.get_close_matches(atlas, ATLAS_PRESETS, n=1, cutoff=0.5)
        hint = f"; did you mean '{match[0]}'?" if match else ""
        raise InputError(f"[style].atlas: {atlas!r} is not a known atlas (allowed: {', '.join(ATLAS_PRESETS)} "
                         f"or an atlas .json path){hint}")
    uv = st.get("uv_scale", sd.uv_scale)
    uv = (uv, uv) if isinstance(uv, numbers.Real) and not isinstance(uv, bool) else uv
    uv_scale = _vector("[style].uv_scale", uv, 1e-6, 1e6, n=2)
    if min(uv_scale) <= 0:
        _fail("[style].uv_scale", uv, "is not positive", "a number or [u, v] in (0, 1e6]")
    size = _integer("[style].atlas_size", st.get("atlas_size", sd.atlas_size), 4, 4096)
    if size & (size - 1):
        _fail("[style].atlas_size", size, "is not a power of two", "4, 8, ..., 4096")
    style = StyleSection(
        shader=_choice("[style].shader", st.get("shader", sd.shader), SHADERS),
        atlas=atlas,
        mode=_choice("[style].mode", st.get("mode", sd.mode), MODES),
        lighting=_choice("[style].lighting", st.get("lighting", sd.lighting), LIGHTING),
        highlights=_boolean("[style].highlights", st.get("highlights", sd.highlights)),
        silhouettes=_boolean("[style].silhouettes", st.get("silhouettes", sd.silhouettes)),
        blend=_boolean("[style].blend", st.get("blend", sd.blend)),
        filter=_choice("[style].filter", st.get("filter", sd.filter), FILTERS),
        uv_scale=uv_scale,
        ink=_vector("[style].ink", st.get("ink", sd.ink), 0.0, 1.0),
        paper=_vector("[style].paper", st.get("paper", sd.paper), 0.0, 1.0),
        tones=_integer("[style].tones", st.get("tones", sd.tones), 2, 16),
        atlas_size=size,
        atlas_seed=_integer("[style].atlas_seed", st.get("atlas_seed", sd.atlas_seed), 0, 2**32 - 1),
        mips=_choice("[style].mips", st.get("mips", sd.mips), MIPS),
        texture=_choice("[style].texture", st.get("texture", sd.texture), TEXTURES),
        diffuse_bands=_integer("[style].diffuse_bands", st.get("diffuse_bands", sd.diffuse_bands), 1, 256),
        specular_threshold=_number("[style].specular_threshold", st.get("specular_threshold", sd.specular_threshold), 0.0, 1.0),
        edge_threshold=_number("[style].edge_threshold", st.get("edge_threshold", sd.edge_threshold), 0.0, 1.0),
        ramp_softness=_number("[style].ramp_softness", st.get("ramp_softness", sd.ramp_softness), 0.0, 1.0),
        ramp_width=_integer("[style].ramp_width", st.get("ramp_width", sd.ramp_width), 2, 4096),
        outline=_choice("[style].outline", st.get("outline", sd.outline), OUTLINES),
        outline_width=_number("[style].outline_width", st.get("outline_width", sd.outline_width), 0.0, 64.0, lo_open=True),
        crease_angle=_number("[style].crease_angle", st.get("crease_angle", sd.crease_angle), 0.0, 180.0),
        direction=_choice("[style].direction", st.get("direction", sd.direction), DIRECTIONS),
        threshold_softness=_number("[style].threshold_softness", st.get("threshold_softness", sd.threshold_softness),
                                   0.0, 16.0, lo_open=True),
        threshold_calibration=_choice("[style].threshold_calibration",
                                      st.get("threshold_calibration", sd.threshold_calibration), THRESHOLD_CALIBRATIONS),
        paper_texture=_choice("[style].paper_texture", st.get("paper_texture", sd.paper_texture), PAPER_TEXTURES),
        paper_strength=_number("[style].paper_strength", st.get("paper_strength", sd.paper_strength), 0.0, 1.0),
        paper_scale=_number("[style].paper_scale", st.get("paper_scale", sd.paper_scale), 0.05, 64.0),
    )
    gd = d["gooch"]
    gooch = GoochSection(
        cool=_vector("[gooch].cool", gch.get("cool", gd.cool), 0.0, 1.0),
        warm=_vector("[gooch].warm", gch.get("warm", gd.warm), 0.0, 1.0),
        alpha=_number("[gooch].alpha", gch.get("alpha", gd.alpha), 0.0, 1.0),
        beta=_number("[gooch].beta", gch.get("beta", gd.beta), 0.0, 1.0),
    )

    od = d["output"]
    size_v = out.get("size", od.size)
    if not isinstance(size_v, (list, tuple)) or len(size_v) != 2:
        _fail("[output].size", size_v, "is not [width, height]", "[W, H] with each in 1..8192")
    output = OutputSection(
        size=tuple(_integer("[output].size", v, 1, 8192) for v in size_v),
        samples=_integer("[output].samples", out.get("samples", od.samples), 0, 16),
        aa=_choice("[output].aa", out.get("aa", od.aa), AA_METHODS),
        background=_vector("[output].background", out.get("background", od.background), 0.0, 1.0),
    )
    if output.samples not in SAMPLES:
        _fail("[output].samples", output.samples, "is not a sample count", ", ".join(map(str, SAMPLES)))
    parts = parse_parts(data["parts"], data, base, resolved, validate=parse_scene) if "parts" in data else ()
    return Scene(mesh=mesh, material=material, light=light, camera=camera, style=style, output=output,
                 gooch=gooch, parts=parts, base_dir=str(base))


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
