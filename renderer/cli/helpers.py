"""Helpers shared by the ``hatchrender`` commands, the viewer and the demo: sizes, PNG output, input files.

Command modules (``renderer.cli.<command>``) hold one command each and import from here; nothing imports
a command module for its helpers.
"""
from __future__ import annotations

import io
from pathlib import Path

from hatchgen.errors import InputError

__all__ = ["parse_size", "parse_size_range", "write_png", "scene_inputs", "check_out", "input_files",
           "load_atlases", "scene_argument", "shipped_scene_names", "SCENE_HELP", "PENINK_MEASURED_MODES"]

SCENE_HELP = """SCENE is a .toml scene file or the name of a shipped scene (`hatchrender scenes`
lists them)."""


def _penink_measured_modes() -> tuple:
    from renderer.scene.sections import MODES

    return tuple(m for m in MODES if m != "threshold")


#: the modes compare and tone-curve measure (threshold mode has no 5-tile strip / supersampled reference there)
PENINK_MEASURED_MODES = _penink_measured_modes()


def shipped_scene_names() -> list:
    """Names of the shipped scenes (:func:`renderer.resources.scene_names`)."""
    from renderer.resources import scene_names

    return scene_names()


def scene_argument(func):
    """The optional ``[SCENE]`` argument of a command; completion offers the shipped scenes' names and files."""
    import click

    from hatchgen.cli.conventions import name_completer

    return click.argument("scene_file", required=False, metavar="[SCENE]", type=click.Path(dir_okay=False),
                          shell_complete=name_completer(shipped_scene_names))(func)


def parse_size(text: str, lo: int = 1, hi: int = 8192, *, what: str = "--size") -> list:
    """``"WxH"`` -> [W, H] with each side in ``lo..hi`` (surrounding blanks ignored); InputError otherwise.

    Examples
    --------
    >>> parse_size("640x480")
    [640, 480]
    >>> parse_size("8x8", 16, 2048)
    Traceback (most recent call last):
    ...
    hatchgen.errors.InputError: --size: '8x8' is out of range (allowed: WxH with each side 16..2048)
    """
    parts = str(text).strip().lower().split("x")
    if len(parts) != 2 or not all(p.isdigit() for p in parts):
        raise InputError(f"{what}: {text!r} is not WxH (allowed: e.g. 1024x1024, each side {lo}..{hi})")
    size = [int(p) for p in parts]
    if not all(lo <= v <= hi for v in size):
        raise InputError(f"{what}: {text!r} is out of range (allowed: WxH with each side {lo}..{hi})")
    return size


def parse_size_range(text: str, lo: int, hi: int, *, what: str = "--size") -> list:
    """``"WxH"`` -> [W, H] with each side in ``lo..hi``: :func:`parse_size`."""
    return parse_size(text, lo, hi, what=what)


def write_png(path: Path, image) -> Path:
    """Atomic, deterministic PNG (no metadata, compress_level 6)."""
    from PIL import Image

    from hatchgen.io.atomic import atomic_write_bytes

    buf = io.BytesIO()
    Image.fromarray(image).save(buf, format="PNG", compress_level=6)
    return atomic_write_bytes(Path(path), buf.getvalue())


def scene_inputs(scene) -> list:
    """Files a scene reads: the mesh file and the atlas JSON with every file it names."""
    from hatchgen.io.png_json import atlas_files

    inputs = []
    if Path(scene.mesh.source).suffix:
        inputs.append(Path(scene.mesh.source))
    specs = [scene.style.atlas] + [scene.part(p.name).style.atlas for p in scene.parts]
    for spec in specs:
        if isinstance(spec, str) and spec.endswith(".json"):
            inputs.extend(atlas_files(spec))
    return inputs


def check_out(path, *, what: str, suffix: str, inputs=()) -> Path:
    """An output file path whose directory exists and is writable, with the right suffix, and that is not
    one of ``inputs`` (else InputError). See :func:`hatchgen.io.atomic.check_output_file`."""
    from hatchgen.io.atomic import check_output_file

    return check_output_file(path, what=what, suffixes=(suffix,), inputs=inputs)


def input_files(scene_file, atlas_specs=()) -> list:
    """Files a command reads: the scene file and, for each ``--atlas`` .json, every file that atlas names."""
    from hatchgen.io.png_json import atlas_files

    files = [Path(scene_file)] if scene_file else []
    for spec in atlas_specs:
        if spec and str(spec).endswith(".json"):
            files.extend(atlas_files(Path(spec)))
    return files


def load_atlases(specs, scene) -> list:
    """Load each ``--atlas`` spec (preset, seed key or .json path, relative to the working directory)."""
    from hatchgen.presets import load_atlas

    st = scene.style
    out = []
    for spec in specs:
        if spec.endswith(".json") or "/" in spec:
            spec = str(Path(spec).resolve())
        out.append(load_atlas(spec, size=st.atlas_size, tones=st.tones, mips=st.mips, seed=st.atlas_seed,
                              what="--atlas"))
    return out
