"""Where the renderer's shipped data lives: shaders, meshes and scenes, read with :mod:`importlib.resources`.

``pyproject.toml`` maps the top-level ``shaders/`` to ``renderer.shaders`` and ``assets/`` to
``renderer.assets``; installed code never reaches into the repository layout.

Examples
--------
>>> (shader_dir() / "penink.frag").is_file(), "teapot_penink" in scene_names()
(True, True)
"""
from __future__ import annotations

from pathlib import Path

from hatchgen.resources import package_dir

__all__ = ["shader_dir", "mesh_path", "scene_dir", "scene_names", "scene_path", "scene_summary"]


def shader_dir() -> Path:
    """Stage files and ``chunks/``."""
    return package_dir("renderer.shaders")


def mesh_path(name: str) -> Path:
    """A shipped mesh file by file name (``teapot.bpt``)."""
    return package_dir("renderer.assets") / "meshes" / name


def scene_dir() -> Path:
    """The shipped scene files."""
    return package_dir("renderer.assets") / "scenes"


def scene_names() -> list[str]:
    """Names of the shipped scenes (file stems), sorted."""
    return sorted(p.stem for p in scene_dir().glob("*.toml"))


def scene_path(name: str) -> Path:
    """The file of the shipped scene ``name`` (no check that it exists)."""
    return scene_dir() / f"{name}.toml"


def scene_summary(name: str) -> str:
    """The first comment line of the shipped scene ``name``, without the ``#`` ('' when it has none).

    Examples
    --------
    >>> scene_summary("sphere_tone")
    'A lit sphere for tone curves: brightness should rise monotonically with the lighting.'
    """
    for line in scene_path(name).read_text(encoding="utf-8").splitlines():
        if line.strip().startswith("#"):
            return line.strip().lstrip("#").strip()
    return ""
