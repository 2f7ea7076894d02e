"""The names hatchgen declares, each once: the stroke styles and the atlas presets.

A generated preset is a style (:func:`hatchgen.tam.make_atlas`); a hand-drawn preset is a shipped
imported set (:mod:`hatchgen.resources`); a seed key is the seed viewer's key for a preset. Every other
module (hatchgen's and the renderer's) takes these names from here, as ``PRESET.crosshatch`` or the
tuples, never as string literals (``tests/test_registries.py`` checks). This module imports nothing,
so a scene can be validated without numpy.

Examples
--------
>>> STYLES, HANDDRAWN_PRESETS, PRESET.pencil
(('crosshatch', 'stipple', 'bricks'), ('pencil', 'comic'), 'pencil')
>>> PRESET_NAMES[-4:], SEED_KEYS["o"]
(('p', 'o', 'i', 'u'), 'crosshatch')
"""
from __future__ import annotations

import types

__all__ = ["STYLES", "DIAGONAL_HATCH_STYLES", "GENERATED_PRESETS", "HANDDRAWN_PRESETS", "SEED_KEYS", "PRESET_NAMES", "PRESET"]

#: stroke styles (hatchgen.styles.<name>), in the order the CLI lists them
STYLES = ("crosshatch", "stipple", "bricks")
#: styles whose first stroke family runs diagonally in the tile (the level sets of u + v): an object-space
#: mapping turns them 45 degrees to lay that family along its chosen direction; others keep their drawn
#: orientation (bricks, stipple, hand-drawn sets)
DIAGONAL_HATCH_STYLES = ("crosshatch",)
#: presets made by the generator: one per style
GENERATED_PRESETS = STYLES
#: shipped hand-drawn sets (assets/atlases/handdrawn/<name>.json)
HANDDRAWN_PRESETS = ("pencil", "comic")
#: the seed viewer's keys for presets
SEED_KEYS = {"p": "pencil", "o": "crosshatch", "i": "comic", "u": "bricks"}
#: every name load_atlas accepts (besides an atlas .json path)
PRESET_NAMES = GENERATED_PRESETS + HANDDRAWN_PRESETS + tuple(SEED_KEYS)
#: the preset names as attributes: ``PRESET.crosshatch == "crosshatch"``
PRESET = types.SimpleNamespace(**{name: name for name in GENERATED_PRESETS + HANDDRAWN_PRESETS})
