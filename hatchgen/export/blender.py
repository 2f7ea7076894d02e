"""Blender export: the tone images and a script that builds an EEVEE node material from them.

Files (``<name>`` is the atlas's name):

- ``<name>/layer{k}_level{l}.png``: every level's tones packed into RGBA images (layer k holds tones
  3k..3k+3, :mod:`hatchgen.export.packed`; Blender loads them ``CHANNEL_PACKED``, Non-Color), so a node
  tree needs a third of the image textures EEVEE would otherwise run out of; rows are stored bottom-up
  because Blender maps a PNG's last row to v = 0, so texel (u, v) is the same as in hatchrender and three.js;
- ``<name>_material.py``: run by Blender (``blender --python``, or ``runpy`` from a script): defines
  ``build_material(...)`` and ``setup_render(...)``; the node tree is Diffuse BSDF -> Shader to RGB ->
  lighting -> tone position -> hat-weighted mix of the two neighbouring tone images -> Emission.

Blender keeps one image per texture and makes its own mipmaps (EEVEE: box-filtered on the GPU; Cycles:
none), so hatchgen's levels cannot be the mip chain. ``build_material(levels=n)`` uses hatchgen's first
n levels instead, picked (and blended) by the camera's view distance.
"""
from __future__ import annotations

import json

import numpy as np


__all__ = ["export_files", "encode_rgba_png"]


def encode_rgba_png(rgba: np.ndarray) -> bytes:
    """An (h, w, 4) uint8 array as an 8-bit RGBA PNG without metadata (deterministic bytes).

    Examples
    --------
    >>> encode_rgba_png(np.zeros((2, 2, 4), np.uint8))[:8] == b"\\x89PNG\\r\\n\\x1a\\n"
    True
    """
    import io

    from PIL import Image

    from hatchgen.io.png_json import PNG_COMPRESS_LEVEL

    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(rgba, dtype=np.uint8), mode="RGBA").save(buf, format="PNG",
                                                                                   compress_level=PNG_COMPRESS_LEVEL)
    return buf.getvalue()


def export_files(atlas, *, name=None) -> dict:
    """``{relative path: bytes}`` of the Blender export of ``atlas`` (see the module docstring).

    Examples
    --------
    >>> from hatchgen import make_atlas
    >>> files = export_files(make_atlas("bricks", size=32, tones=2, seed=0))
    >>> sorted(files)[:2], len(files)
    (['bricks/layer0_level0.png', 'bricks/layer0_level1.png'], 7)
    """
    from hatchgen.export import template
    from hatchgen.export.packed import pack_tones, packed_layer_count
    from hatchgen.io.png_json import check_name

    name = check_name(name or atlas.name)
    files, images = {}, []
    for level, tiles in enumerate(atlas.levels):
        images.append([])
        for layer, rgba in enumerate(pack_tones(tiles)):
            rel = f"{name}/layer{layer}_level{level}.png"
            files[rel] = encode_rgba_png(rgba[::-1])   # Blender puts a PNG's last row at v = 0
            images[-1].append(rel)
    info = {"name": name, "tones": atlas.tones, "layers": packed_layer_count(atlas.tones), "size": atlas.size,
            "mips": atlas.mips, "images": images}
    text = template("blender", "material.py.in")
    if text.count("__HATCHGEN_ATLAS__") != 1:
        raise RuntimeError("blender template: expected exactly one __HATCHGEN_ATLAS__ placeholder")
    files[f"{name}_material.py"] = text.replace("__HATCHGEN_ATLAS__", json.dumps(info, sort_keys=True)).encode()
    return files
