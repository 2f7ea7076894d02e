"""Engine exports: an atlas (and its ramps) in the form an engine loads, with a material that uses it.

One module per engine (:mod:`hatchgen.export.three`, :mod:`hatchgen.export.blender`); each has
``export_files(atlas, **options) -> {relative path: bytes}``. :func:`write_export` writes such a
file set atomically. The JS/HTML/Python templates are package data beside the modules.
"""
from __future__ import annotations

import importlib
import os
from importlib import resources
from pathlib import Path

from hatchgen.errors import InputError

__all__ = ["ENGINES", "template", "export_files", "write_export"]

#: engine name -> module (each verified in that engine by the test suite)
ENGINES = {"three": "hatchgen.export.three", "blender": "hatchgen.export.blender"}


def template(engine: str, name: str) -> str:
    """The text of a shipped template file (``hatchgen/export/<engine>/<name>``).

    Examples
    --------
    >>> template("three", "hatching.js").splitlines()[0].startswith("// hatchgen")
    True
    """
    return resources.files("hatchgen.export").joinpath(engine, name).read_text(encoding="utf-8")


def export_files(atlas, *, engine: str, **options) -> dict:
    """``{relative path: bytes}`` of ``atlas`` exported for ``engine`` (see :data:`ENGINES`)."""
    if engine not in ENGINES:
        raise InputError(f"--engine: {engine!r} is not an engine (allowed: {', '.join(ENGINES)})")
    return importlib.import_module(ENGINES[engine]).export_files(atlas, **options)


def write_export(out_dir, files: dict, *, last: str) -> list:
    """Write ``files`` under ``out_dir``: all staged first, then renamed into place, ``last`` at the end.

    Returns the written paths in order. A failure before the renames leaves nothing new behind.
    """
    from hatchgen.io.atomic import check_writable_dir, staging_dir

    out = check_writable_dir(Path(out_dir), what="out_dir")
    order = sorted(f for f in files if f != last) + [last]
    written = []
    with staging_dir(out) as stage:
        for rel in order:
            path = stage / rel
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(files[rel])
            os.chmod(path, 0o644)
        for rel in order:
            (out / rel).parent.mkdir(parents=True, exist_ok=True)
            os.replace(stage / rel, out / rel)
            written.append(out / rel)
    return written
