"""The names the mesh package declares, each once: the built-in meshes and the mesh file suffixes.

Imports nothing (a scene is validated without numpy); :func:`renderer.meshes.load.load_mesh`
and the scene schema read these. Elsewhere a suffix is ``SUFFIX.obj``, never a string literal
(``tests/test_registries.py`` checks).

Examples
--------
>>> BUILTIN_MESHES, SUFFIX.gltf, MESH.teapot
(('teapot', 'sphere', 'torus'), '.gltf', 'teapot')
"""
from __future__ import annotations

import types

__all__ = ["BUILTIN_MESHES", "MESH", "MESH_SUFFIXES", "SUFFIX"]

#: built-in meshes: the Newell teapot and two primitives (renderer.meshes.teapot, .primitives)
BUILTIN_MESHES = ("teapot", "sphere", "torus")
#: file suffixes load_mesh reads through trimesh (lower case)
MESH_SUFFIXES = (".obj", ".ply", ".stl", ".glb", ".gltf", ".off")
#: the names as attributes: ``MESH.teapot == "teapot"``, ``SUFFIX.obj == ".obj"``
MESH = types.SimpleNamespace(**{name: name for name in BUILTIN_MESHES})
SUFFIX = types.SimpleNamespace(**{s.lstrip("."): s for s in MESH_SUFFIXES})
