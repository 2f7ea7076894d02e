"""Meshes as plain numpy data: the Newell teapot, primitives and files through trimesh.

``load_mesh(source)`` returns a :class:`Mesh` (float64 positions, unit normals,
uv, int faces, face groups, notes), centred and scaled to a unit bounding sphere.
The teapot builder is ``renderer.meshes.teapot.teapot`` (not re-exported here,
so the name ``renderer.meshes.teapot`` stays the module).
"""
from __future__ import annotations

from renderer.meshes.load import BUILTIN, MAX_FACES, MAX_FILE_BYTES, load_mesh
from renderer.meshes.mesh import Mesh, build_mesh
from renderer.meshes.primitives import quad, sphere, torus

__all__ = ["Mesh", "build_mesh", "load_mesh", "sphere", "torus", "quad", "BUILTIN", "MAX_FILE_BYTES", "MAX_FACES"]
