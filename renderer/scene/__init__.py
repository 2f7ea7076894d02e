"""Scenes: TOML files -> validated, frozen dataclasses (GL-free); what a scene costs; camera math.

- :mod:`renderer.scene.parse`: :class:`Scene`, :func:`parse_scene`, :func:`load_scene`;
- :mod:`renderer.scene.sections`: the sections with their defaults and allowed values;
- :mod:`renderer.scene.parts`: ``[parts.<group>]`` overrides;
- :mod:`renderer.scene.effects`: :func:`effects` (scene -> the features to build);
- :mod:`renderer.scene.checks`: value checks naming ``[section].key``;
- :mod:`renderer.scene.camera`: orbit, look-at and projection matrices.

The names below are re-exported here, so ``from renderer.scene import parse_scene`` works; modules
inside this package import each other by their full names, never this package.
"""
from __future__ import annotations

from renderer.scene.effects import effects
from renderer.scene.parse import Scene, load_scene, parse_scene
from renderer.scene.sections import (ATLAS_PRESETS, BUILTIN_MESHES, FILTERS, FRAME_STYLE_KEYS, MODES, SHADERS,
                                     CameraSection, GoochSection, LightSection, MaterialSection, MeshSection,
                                     OutputSection, PartSection, StyleSection)

__all__ = ["Scene", "load_scene", "parse_scene", "effects", "SHADERS", "MODES", "FILTERS", "BUILTIN_MESHES",
           "ATLAS_PRESETS", "FRAME_STYLE_KEYS", "MeshSection", "MaterialSection", "LightSection", "CameraSection",
           "StyleSection", "GoochSection", "PartSection", "OutputSection"]
