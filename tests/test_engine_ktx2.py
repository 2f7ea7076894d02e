"""Every KTX2 file hatchgen writes, read by ktx-parse (npm): format, layers, levels, sizes, DFD, transfer, pixels."""
from __future__ import annotations

import hashlib
import json
import subprocess

import pytest

import engine_harness as eh
from hatchgen import make_atlas
from hatchgen.io.ktx2 import write_ktx2
from hatchgen.presets import handdrawn_dir, load_atlas

# KTX 2.0 / Khronos Data Format 1.3 constants (from the specifications, not from hatchgen's writer)
VK_FORMAT_R8_UNORM = 9
KHR_DF_MODEL_RGBSDA, KHR_DF_PRIMARIES_BT709, KHR_DF_TRANSFER_LINEAR = 1, 1, 1
KHR_DF_CHANNEL_RGBSDA_RED = 0


def _written(tmp_path):
    """(label, path, atlas) for every style at two sizes and tone counts, the shipped imported sets as
    shipped, and an imported set written again."""
    out = []
    for style in ("crosshatch", "stipple", "bricks"):
        for size, tones, mips in ((32, 5, "strokes"), (64, 3, "box"), (32, 16, "none")):
            atlas = make_atlas(style, size=size, tones=tones, mips=mips, seed=1, supersample=1)
            path = write_ktx2(tmp_path / f"{style}_{size}_{tones}_{mips}.ktx2", atlas)
            out.append((f"{style} {size} {tones} {mips}", path, atlas))
    for name in ("pencil", "comic"):
        atlas = load_atlas(name)
        out.append((f"{name} (shipped)", handdrawn_dir() / f"{name}.ktx2", atlas))
        out.append((f"{name} (written)", write_ktx2(tmp_path / f"{name}.ktx2", atlas), atlas))
    return out


def test_ktx_parse_reads_every_ktx2_hatchgen_writes(tmp_path):
    eh.require((eh.NODE_MODULES / "ktx-parse" / "package.json").is_file(), f"npm packages missing: npm ci in {eh.HERE}")
    files = _written(tmp_path)
    done = subprocess.run(["node", str(eh.HERE / "ktx_read.mjs"), *[str(p) for _, p, _ in files]],
                          capture_output=True, text=True, timeout=120, cwd=eh.HERE)
    assert done.returncode == 0, done.stderr
    parsed = json.loads(done.stdout)
    for label, path, atlas in files:
        c = parsed[str(path)]
        assert (c["vkFormat"], c["typeSize"], c["supercompressionScheme"]) == (VK_FORMAT_R8_UNORM, 1, 0), label
        assert (c["pixelWidth"], c["pixelHeight"], c["pixelDepth"]) == (atlas.size, atlas.size, 0), label
        assert (c["layerCount"], c["faceCount"], c["levelCount"]) == (atlas.tones, 1, atlas.n_levels), label
        dfd = c["dfd"]
        assert (dfd["colorModel"], dfd["colorPrimaries"], dfd["transferFunction"]) == (
            KHR_DF_MODEL_RGBSDA, KHR_DF_PRIMARIES_BT709, KHR_DF_TRANSFER_LINEAR), label
        assert dfd["flags"] == 0 and dfd["texelBlockDimension"] == [0, 0, 0, 0] and dfd["bytesPlane"][:2] == [1, 0]
        assert [(s["bitOffset"], s["bitLength"], s["channelType"], s["sampleLower"], s["sampleUpper"])
                for s in dfd["samples"]] == [(0, 7, KHR_DF_CHANNEL_RGBSDA_RED, 0, 255)], label
        assert c["keyValue"]["KTXwriter"].startswith("hatchgen"), label
        for level, (info, tiles) in enumerate(zip(c["levels"], atlas.levels)):
            assert info["byteLength"] == info["uncompressedByteLength"] == tiles.size, (label, level)
            assert info["sha256"] == hashlib.sha256(tiles.tobytes()).hexdigest(), (label, level)
