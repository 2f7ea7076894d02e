"""renderer: draws meshes with hatchgen's ramps and atlases through moderngl.

``render(scene)`` returns the frame as a numpy array; ``Renderer`` keeps GPU
resources for repeated frames. Imports are lazy so the CLI starts fast: each name is imported on
first use (``__getattr__``), listed by ``dir(renderer)`` and seen by type checkers through the
``TYPE_CHECKING`` imports below.

Examples
--------
>>> import renderer
>>> set(renderer.__all__) <= set(dir(renderer)), renderer.load_scene(None).style.shader
(True, 'penink')
"""
from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from renderer.gpu.context import create_context
    from renderer.gpu.pipeline import Renderer, render
    from renderer.scene import Scene, effects, load_scene

_API = {
    "Scene": "renderer.scene",
    "load_scene": "renderer.scene",
    "effects": "renderer.scene",
    "create_context": "renderer.gpu.context",
    "Renderer": "renderer.gpu.pipeline",
    "render": "renderer.gpu.pipeline",
}

__all__ = ["Renderer", "Scene", "create_context", "effects", "load_scene", "render"]


def __dir__():
    return sorted(set(globals()) | set(__all__))


def __getattr__(name):
    if name in _API:
        return getattr(importlib.import_module(_API[name]), name)
    raise AttributeError(f"module 'renderer' has no attribute {name!r}")
