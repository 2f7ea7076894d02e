"""Compose GLSL stage files from ``shaders/`` with includes and feature defines, strictly.

A stage file starts with ``#version``; it may ``#include <chunk>`` files from
``shaders/chunks/`` (three.js style: ``lighting_pars`` declares, ``lighting``
computes). Feature switches are ``#ifdef NAME`` / ``#if defined NAME`` blocks;
the defines a program needs are injected right after ``#version``.

Strict by design (a typo fails at composition, not as a silently missing
effect): an unknown include, an include cycle, an ``#if`` that names a feature
not listed in :data:`FEATURES`, and a define passed that is not a known feature
all raise :class:`ShaderCompositionError` naming the file and line.
"""
from __future__ import annotations

import re
from pathlib import Path

from renderer.resources import shader_dir
from renderer.scene.shaders import REGISTRY

__all__ = ["compose", "FEATURES", "SHADER_FEATURES", "SHADER_DIR", "ShaderCompositionError", "MAX_INCLUDE_DEPTH"]

SHADER_DIR = shader_dir()
MAX_INCLUDE_DEPTH = 8

#: Every feature name the renderer knows: name -> (kind, meaning). ``shader`` features
#: become ``#define``s; ``state`` features only change GL state (no shader code).
FEATURES = {
    # one define per shader, from the registry (renderer.scene.shaders)
    **{f"SHADER_{name.upper()}": ("shader", shader.help) for name, shader in REGISTRY.items()},
    "MODE_SEED": ("shader", "pen-and-ink: the seed's 5-tile strip lookup"),
    "MODE_ARRAY": ("shader", "pen-and-ink: packed RGBA texture array, hatchgen's own mip levels"),
    "FRAGMENT_LIGHTING": ("shader", "lighting per fragment (else per vertex, interpolated)"),
    "HIGHLIGHTS": ("shader", "specular term: Phong highlight, toon specular ramp, pen-and-ink paper highlight"),
    "SILHOUETTES": ("shader", "edge ramp at max(N.V, 0)"),
    "BLEND": ("shader", "pen-and-ink: blend the two tones adjacent to the lighting"),
    "CHECKER": ("shader", "textured: procedural checker instead of the atlas strip"),
    "TONE_COUNT": ("shader", "valued: number of tones of the atlas (float literal)"),
    "TONE_LAYERS": ("shader", "valued: RGBA layers of the packed atlas (float literal)"),
    "MIPMAP": ("state", "trilinear (or anisotropic) minification through the atlas's mip levels"),
    "ANISOTROPY": ("state", "anisotropic filtering (aniso4 / aniso16)"),
    "MSAA": ("state", "multisampled framebuffer, resolved before readback"),
    # beyond the seed
    "MODE_THRESHOLD": ("shader", "pen-and-ink: one threshold texture (tone at which each texel inks), AA smoothstep"),
    "DIRECTION_SURFACE": ("shader", "pen-and-ink: atlas lookup rotated per fragment to follow the mesh's direction field"),
    "MAPPING_AXES": ("shader", "pen-and-ink, mapping object: strokes along each projection's own axes ([style].stroke_orientation = axes)"),
    "MAPPING_DRAWN": ("shader", "pen-and-ink, mapping object: the atlas as drawn on every projection, mirrored by the side faced, isotropic mip level ([style].stroke_orientation = drawn)"),
    "MAPPING_OBJECT": ("shader", "pen-and-ink: atlas projected along the object axis the normal faces most, at [style].stroke_density, strokes along the height level sets (one fetch)"),
    "MAPPING_SEAMLESS": ("shader", "pen-and-ink: atlas coordinates from the mesh's seamless parameterization at [style].stroke_density (renderer.meshes.seamless: computed once per mesh, disk-cached); with MAPPING_LEVEL isotropic and biased coarser, finer in the dark tones"),
    "MAPPING_LEVEL": ("shader", "pen-and-ink, mapping object, trilinear: the mip level from the vertex stage, set by the distance (not the view angle) and raised only at grazing angles"),
    "DIRECTION_SCREEN": ("shader", "pen-and-ink: atlas looked up in screen space (fixed stroke direction on the page)"),
    "OUTLINE_SCREEN": ("state", "second pass: edges from depth and normal discontinuities of a G-buffer-lite target"),
    "OUTLINE_HULL": ("state", "second pass: inverted hull (front faces culled, pushed along normals) + crease lines"),
    "PAPER_GRAIN": ("state", "full-frame pass multiplying by hatchgen's procedural paper grain"),
    "AA_EDGE": ("state", "edge anti-aliasing: feature-edge geometry stage + edge target, then a resolve pass "
                         "mixing each pixel crossed by an edge with its neighbour by the exact covered area"),
    "PARTS": ("state", "one draw call per mesh part, each with its own atlas / style / material"),
}
SHADER_FEATURES = frozenset(k for k, (kind, _) in FEATURES.items() if kind == "shader")


class ShaderCompositionError(ValueError):
    """A stage file or chunk cannot be composed; the message names file and line."""


_INCLUDE = re.compile(r"^\s*#\s*include\s*[<\"]([^>\"]+)[>\"]\s*$")
_IFDEF = re.compile(r"^\s*#\s*(ifdef|ifndef)\s+(\w+)")
_IF = re.compile(r"^\s*#\s*(if|elif)\b(.*)$")
_DEFINE = re.compile(r"^\s*#\s*define\s+(\w+)")
_VERSION = re.compile(r"^\s*#\s*version\b")
_IDENT = re.compile(r"\b([A-Za-z_]\w*)\b")


def _rel(path: Path) -> str:
    try:
        return str(path.relative_to(SHADER_DIR.parent))
    except ValueError:
        return str(path)


def _resolve_chunk(name: str, where: str, root: Path) -> Path:
    stem = name[:-5] if name.endswith(".glsl") else name
    path = (root / "chunks" / f"{stem}.glsl").resolve()
    if not path.is_file() or root.resolve() not in path.parents:
        known = sorted(p.stem for p in (root / "chunks").glob("*.glsl"))
        raise ShaderCompositionError(f"{where}: unknown include <{name}> (known chunks: {', '.join(known)})")
    return path


def _local_names(root: Path) -> set:
    """Names that some file under ``root`` ``#define``s itself (include guards, helper switches)."""
    names = set()
    for path in list(root.glob("*.*")) + list((root / "chunks").glob("*.glsl")):
        if path.is_file():
            names.update(m.group(1) for m in map(_DEFINE.match, path.read_text().splitlines()) if m)
    return names


def _check_condition(names, where: str, local: set):
    for name in names:
        if name == "defined" or name in FEATURES or name in local:
            continue
        raise ShaderCompositionError(
            f"{where}: #if names unknown feature {name!r} (known: {', '.join(sorted(FEATURES))})"
        )


def _evaluate(expr: str, defined: set, where: str) -> bool:
    """Evaluate an ``#if`` expression made of ``defined NAME``, ``!``, ``&&``, ``||``, parentheses."""
    text = re.sub(r"defined\s*\(\s*(\w+)\s*\)|defined\s+(\w+)",
                  lambda m: " True " if (m.group(1) or m.group(2)) in defined else " False ", expr)
    text = text.replace("&&", " and ").replace("||", " or ")
    text = re.sub(r"!(?!=)", " not ", text)
    if re.search(r"[^\sA-Za-z()]", text) or set(re.findall(r"\w+", text)) - {"True", "False", "and", "or", "not"}:
        raise ShaderCompositionError(f"{where}: only defined(NAME), !, &&, || and parentheses are allowed in #if: {expr.strip()!r}")
    try:
        return bool(eval(text, {"__builtins__": {}}, {}))  # noqa: S307 - validated to booleans and operators
    except SyntaxError:
        raise ShaderCompositionError(f"{where}: cannot parse #if expression {expr.strip()!r}") from None


def _branch(line: str, where: str, conds: list, active: bool, defined: set, root: Path):
    """The new ``active`` state when ``line`` is ``#ifdef``, ``#ifndef``, ``#if``, ``#elif``, ``#else`` or
    ``#endif`` (``conds`` updated: one ``[active, any branch taken, parent active]`` per open block), else None."""
    m = _IFDEF.match(line)
    if m:
        _check_condition([m.group(2)], where, _local_names(root))
        value = (m.group(2) in defined) == (m.group(1) == "ifdef")
        conds.append([active and value, value, active])
        return active and value
    m = _IF.match(line)
    if m:
        expr = m.group(2).split("//")[0]
        _check_condition(_IDENT.findall(expr), where, _local_names(root))
        value = _evaluate(expr, defined, where)
        if m.group(1) == "if":
            conds.append([active and value, value, active])
        else:
            if not conds:
                raise ShaderCompositionError(f"{where}: #elif without #if")
            top = conds[-1]
            top[0] = top[2] and value and not top[1]
            top[1] = top[1] or value
        return conds[-1][0]
    if re.match(r"^\s*#\s*else\b", line):
        if not conds:
            raise ShaderCompositionError(f"{where}: #else without #if")
        top = conds[-1]
        top[0] = top[2] and not top[1]
        top[1] = True
        return top[0]
    if re.match(r"^\s*#\s*endif\b", line):
        if not conds:
            raise ShaderCompositionError(f"{where}: #endif without #if")
        return conds.pop()[2]
    return None


def _expand(path: Path, root: Path, stack: tuple, seen: set, files: list, defined: set) -> list:
    if len(stack) > MAX_INCLUDE_DEPTH:
        raise ShaderCompositionError(f"{_rel(path)}: include depth over {MAX_INCLUDE_DEPTH}: " + " -> ".join(stack))
    files.append(_rel(path))
    index = len(files) - 1
    out = [f"#line 1 {index}"]
    # each entry: [active, any branch taken, parent active]
    conds: list = []
    active = True
    lines = path.read_text().splitlines()
    for no, line in enumerate(lines, 1):
        where = f"{_rel(path)}:{no}"
        branch = _branch(line, where, conds, active, defined, root)
        if branch is not None:  # #ifdef / #if / #elif / #else / #endif: evaluated here, a blank line kept
            active = branch
            out.append("")
            continue
        m = _INCLUDE.match(line)
        if m:
            chunk = _resolve_chunk(m.group(1), where, root)  # checked even when inactive
            if not active:
                out.append("")
                continue
            if _rel(chunk) in stack:
                cycle = " -> ".join(stack[stack.index(_rel(chunk)):] + (_rel(chunk),))
                raise ShaderCompositionError(f"{where}: include cycle {cycle}")
            if chunk not in seen:  # include once
                seen.add(chunk)
                out.extend(_expand(chunk, root, stack + (_rel(chunk),), seen, files, defined))
                out.append(f"#line {no + 1} {index}")
            else:
                out.append("")
            continue
        if _VERSION.match(line):
            if stack[0] != _rel(path) or no != 1:
                raise ShaderCompositionError(f"{where}: #version only on the first line of a stage file")
            continue
        if not active:
            out.append("")
            continue
        m = _DEFINE.match(line)
        if m:
            defined.add(m.group(1))
        out.append(line)
    if conds:
        raise ShaderCompositionError(f"{_rel(path)}: {len(conds)} #if block(s) not closed by #endif")
    return out


def compose(stage_file: str, *, defines: dict | None = None, root: Path | None = None) -> str:
    """Compose one stage file: resolve includes, inject defines after ``#version``.

    Parameters
    ----------
    stage_file : str
        File name under ``shaders/`` (e.g. ``"penink.frag"``); must begin with ``#version``.
    defines : dict
        Feature name -> value (``True`` gives ``#define NAME 1``; other values are
        written as given). Every name must be in :data:`FEATURES` with kind ``shader``.
    root : Path, optional
        Shader directory (tests); default ``shaders/`` of the project.

    Returns
    -------
    str
        GLSL source. ``#line L F`` directives map compiler messages back: file
        number F is listed in a comment at the top.

    Examples
    --------
    >>> src = compose("basic.frag", defines={"SHADER_BASIC": True, "FRAGMENT_LIGHTING": True})
    >>> src.splitlines()[0], "#define FRAGMENT_LIGHTING 1" in src, "#include" in src
    ('#version 330 core', True, False)
    >>> try:
    ...     compose("basic.frag", defines={"HIGHLIGHT": True})
    ... except ShaderCompositionError as exc:
    ...     print(exc)
    define 'HIGHLIGHT' is not a known shader feature (did you mean 'HIGHLIGHTS'?)
    """
    import difflib

    root = Path(root) if root is not None else SHADER_DIR
    defines = dict(defines or {})
    for name in defines:
        if name not in SHADER_FEATURES:
            close = difflib.get_close_matches(name, sorted(SHADER_FEATURES), n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else f" (known: {', '.join(sorted(SHADER_FEATURES))})"
            raise ShaderCompositionError(f"define {name!r} is not a known shader feature{hint}")
    path = (root / stage_file).resolve()
    if not path.is_file():
        raise ShaderCompositionError(f"{stage_file}: no such stage file under {root}")
    first = path.read_text().splitlines()[:1]
    if not first or not _VERSION.match(first[0]):
        raise ShaderCompositionError(f"{_rel(path)}:1: missing #version on the first line")
    files: list = []
    body = _expand(path, root, (_rel(path),), set(), files, set(defines))
    head = [first[0].strip(), "// files: " + ", ".join(f"{i}={f}" for i, f in enumerate(files))]
    for name in sorted(defines):
        value = defines[name]
        head.append(f"#define {name} {1 if value is True else value}")
    return "\n".join(head + body) + "\n"
