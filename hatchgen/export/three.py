"""three.js export: the packed atlas with hatchgen's own mip levels, a material module, toon ramps, a demo.

Files (``<name>`` is the atlas's name):

- ``<name>.hatching.bin``: every level's packed RGBA8 layers (:mod:`hatchgen.export.packed`), level 0
  first, layers of a level one after the other, rows from v = 0 up;
- ``<name>.hatching.json``: format ``hatchgen-three-atlas`` version 1: tones, layers, size, per level its
  side, byte offset and size, the measured darkness per tone and level, the edge ramp's values, its threshold and its band (hatchgen.ramps.EDGE_BAND);
- ``hatching.js``: ``loadHatchingAtlas(url)`` (one ``THREE.DataTexture`` per layer, ``mipmaps`` = the
  levels, ``generateMipmaps = false``), ``createHatchingMaterial({atlas, ...})`` (a ``ShaderMaterial``
  toned by the scene's lights) and ``loadToonRamp(url)``;
- ``ramps/toon_diffuse_<N>.png``: diffuse ramps of N bands remapped for ``MeshToonMaterial.gradientMap``
  (which samples at ``N·L · 0.5 + 0.5``), nearest, no mips;
- ``index.html`` (three.js through an importmap into ``./node_modules``) and ``package.json`` (pins three).
"""
from __future__ import annotations

import numpy as np

from hatchgen.errors import InputError
from hatchgen.export.packed import pack_tones, packed_layer_count

__all__ = ["THREE_VERSION", "export_files", "packed_levels", "toon_gradient_ramp"]

#: the three.js release the material and demo are tested with (tests/engines/package-lock.json)
THREE_VERSION = "0.187.0"
FORMAT = "hatchgen-three-atlas"


def packed_levels(atlas) -> tuple:
    """``(data bytes, [{"level", "side", "offset", "bytes"}])`` of every level's packed layers.

    Examples
    --------
    >>> from hatchgen.atlas import Atlas
    >>> tiles = np.full((5, 4, 4), 255, np.uint8)
    >>> a = Atlas(levels=(tiles, tiles[:, :2, :2]), style="crosshatch", targets=(0, .2, .4, .6, .8), mips="box", seed=0)
    >>> data, index = packed_levels(a)
    >>> len(data), [(i["side"], i["offset"], i["bytes"]) for i in index]
    (160, [(4, 0, 128), (2, 128, 32)])
    """
    chunks, index, offset = [], [], 0
    for level, tiles in enumerate(atlas.levels):
        packed = pack_tones(tiles)  # (layers, side, side, 4)
        chunks.append(packed.tobytes())
        index.append({"level": level, "side": int(packed.shape[1]), "offset": offset, "bytes": int(packed.nbytes)})
        offset += int(packed.nbytes)
    return b"".join(chunks), index


def toon_gradient_ramp(bands: int, *, width: int = 256) -> np.ndarray:
    """hatchgen's diffuse ramp of ``bands`` bands laid out for three.js's toon shading.

    ``MeshToonMaterial`` looks its gradient map up at ``x = N·L · 0.5 + 0.5``; hatchgen's ramp is
    indexed by ``max(N·L, 0)``. The right half is hatchgen's ramp at width / 2 (texel ``W/2 + i`` of
    this ramp lies at exactly the same N·L as texel ``i`` of that one), the left half (N·L < 0)
    repeats its unlit texel.

    Examples
    --------
    >>> toon_gradient_ramp(2, width=8).tolist()
    [128, 128, 128, 128, 128, 128, 255, 255]
    """
    from hatchgen.ramps import make_ramp

    if width % 2 or width < 4:
        raise InputError(f"ramp width: {width!r} (allowed: an even number >= 4)")
    lit = make_ramp("diffuse", width=width // 2, bands=bands)
    return np.concatenate([np.full(width // 2, lit[0], np.uint8), lit])


def _manifest(atlas, name: str, index: list, data_bytes: int, edge: np.ndarray, edge_threshold: float) -> dict:
    from hatchgen.io.png_json import jsonable
    from hatchgen.ramps import EDGE_BAND

    return {
        "format": FORMAT, "version": 1, "name": name, "style": atlas.style, "tones": atlas.tones,
        "layers": packed_layer_count(atlas.tones), "size": atlas.size, "mips": atlas.mips,
        "packing": "RGBA8 layer k holds tones 3k..3k+3 (the last repeats the darkest); 255 = paper",
        "data": f"{name}.hatching.bin", "bytes": data_bytes, "levels": index,
        "darkness": jsonable(np.asarray(atlas.darkness()).T),  # [level][tone]
        "edge_ramp": [int(v) for v in edge], "edge_threshold": float(edge_threshold), "edge_band": EDGE_BAND,
    }


def export_files(atlas, *, name=None, bands=(2, 3, 4, 5), edge_threshold: float = 0.3) -> dict:
    """``{relative path: bytes}`` of the three.js export of ``atlas`` (see the module docstring).

    Examples
    --------
    >>> from hatchgen import make_atlas
    >>> files = export_files(make_atlas("bricks", size=32, tones=3, seed=0), bands=(2,))
    >>> sorted(files)
    ['bricks.hatching.bin', 'bricks.hatching.json', 'hatching.js', 'index.html', 'package.json', 'ramps/toon_diffuse_2.png']
    """
    import json

    from hatchgen.export import template
    from hatchgen.io.png_json import check_name, dumps_json, encode_png
    from hatchgen.ramps import make_ramp

    name = check_name(name or atlas.name)
    bands = tuple(sorted(set(int(b) for b in bands)))
    if not bands or not all(1 <= b <= 128 for b in bands):
        raise InputError(f"--bands: {bands!r} (allowed: integers 1..128)")
    edge = make_ramp("edge", width=256, threshold=edge_threshold)
    data, index = packed_levels(atlas)
    package = {"name": f"hatchgen-{name.lower()}", "private": True, "type": "module",
               "dependencies": {"three": THREE_VERSION}}
    files = {
        f"{name}.hatching.bin": data,
        f"{name}.hatching.json": dumps_json(_manifest(atlas, name, index, len(data), edge, edge_threshold)),
        "hatching.js": template("three", "hatching.js").encode(),
        "index.html": template("three", "index.html").replace("__HATCHGEN_NAME__", name).encode(),
        "package.json": (json.dumps(package, indent=2) + "\n").encode(),
    }
    for b in bands:
        files[f"ramps/toon_diffuse_{b}.png"] = encode_png(toon_gradient_ramp(b)[None, :])
    return files
