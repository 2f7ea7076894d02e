"""Meshes as plain numpy data: the Newell teapot, primitives and files through trimesh.

``load_mesh(source)`` returns a :class:`Mesh` (float64 positions, unit normals,
uv, int faces, face groups, notes), centred and scaled to a unit bounding sphere.
The teapot builder is ``renderer.meshes.teapot.teapot`` (not re-exported here,
so the name ``renderer.meshes.teapot`` stays the module).
"""
from __future__ import annotations

import importlib

# imported on first use, so importing renderer.meshes.formats (the names a scene checks) needs no numpy
_API = {"BUILTIN": "renderer.meshes.load", "MAX_FACES": "renderer.meshes.load", "MAX_FILE_BYTES": "renderer.meshes.load",
        "load_mesh": "renderer.meshes.load", "Mesh": "renderer.meshes.mesh", "build_mesh": "renderer.meshes.mesh",
        "quad": "renderer.meshes.primitives", "sphere": "renderer.meshes.primitives",
        "torus": "renderer.meshes.primitives", "box": "renderer.meshes.primitives"}

__all__ = ["Mesh", "build_mesh", "load_mesh", "sphere", "torus", "quad", "box", "BUILTIN", "MAX_FILE_BYTES", "MAX_FACES"]


def __getattr__(name):
    if name in _API:
        return getattr(importlib.import_module(_API[name]), name)
    raise AttributeError(f"module 'renderer.meshes' has no attribute {name!r}")
