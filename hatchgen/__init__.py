"""hatchgen: procedural toon ramps and pen-and-ink tone atlases (tonal art maps).

The public API is re-exported here lazily so ``import hatchgen`` stays cheap.
"""
from __future__ import annotations

import importlib

__version__ = "0.1.0"

_API = {
    "Atlas": "hatchgen.atlas",
    "make_ramp": "hatchgen.ramps",
    "make_atlas": "hatchgen.tam",
    "write_atlas": "hatchgen.io.png_json",
    "read_atlas": "hatchgen.io.png_json",
    "write_ktx2": "hatchgen.io.ktx2",
    "read_ktx2": "hatchgen.io.ktx2",
    "measure_atlas": "hatchgen.measure",
    "load_atlas": "hatchgen.presets",
    "load_ramp": "hatchgen.presets",
    "import_tones": "hatchgen.handdrawn",
    "InputError": "hatchgen.errors",
}

__all__ = sorted(_API)


def __getattr__(name):
    if name in _API:
        return getattr(importlib.import_module(_API[name]), name)
    raise AttributeError(f"module 'hatchgen' has no attribute {name!r}")
