"""hatchgen: procedural toon ramps and pen-and-ink tone atlases (tonal art maps).

The public API is re-exported here lazily so ``import hatchgen`` stays cheap: each name is imported
on first use (``__getattr__``), listed by ``dir(hatchgen)`` and seen by type checkers through the
``TYPE_CHECKING`` imports below.

Examples
--------
>>> import hatchgen
>>> set(hatchgen.__all__) <= set(dir(hatchgen)), hatchgen.make_ramp.__module__
(True, 'hatchgen.ramps')
"""
from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from hatchgen.version import __version__  # the one source of the version

if TYPE_CHECKING:
    from hatchgen.atlas import Atlas
    from hatchgen.errors import InputError
    from hatchgen.handdrawn import import_tones
    from hatchgen.io.ktx2 import read_ktx2, write_ktx2
    from hatchgen.io.png_json import read_atlas, write_atlas
    from hatchgen.measure import measure_atlas
    from hatchgen.presets import load_atlas, load_ramp
    from hatchgen.ramps import make_ramp
    from hatchgen.tam import make_atlas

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

__all__ = ["Atlas", "InputError", "import_tones", "load_atlas", "load_ramp", "make_atlas", "make_ramp",
           "measure_atlas", "read_atlas", "read_ktx2", "write_atlas", "write_ktx2"]


def __dir__():
    return sorted(set(globals()) | set(__all__))


def __getattr__(name):
    if name in _API:
        return getattr(importlib.import_module(_API[name]), name)
    raise AttributeError(f"module 'hatchgen' has no attribute {name!r}")
