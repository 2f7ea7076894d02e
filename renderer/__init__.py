"""renderer: draws meshes with hatchgen's ramps and atlases through moderngl.

``render(scene)`` returns the frame as a numpy array; ``Renderer`` keeps GPU
resources for repeated frames. Imports are lazy so the CLI starts fast.
"""
from __future__ import annotations

import importlib

_API = {
    "Scene": "renderer.scene",
    "load_scene": "renderer.scene",
    "effects": "renderer.scene",
    "create_context": "renderer.gpu.context",
    "Renderer": "renderer.gpu.pipeline",
    "render": "renderer.gpu.pipeline",
}

__all__ = sorted(_API)


def __getattr__(name):
    if name in _API:
        return getattr(importlib.import_module(_API[name]), name)
    raise AttributeError(f"module 'renderer' has no attribute {name!r}")
