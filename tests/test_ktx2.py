"""KTX2 export: round trip, and header / DFD / key-value / level index checked against the
KTX 2.0 specification with an independent struct parse (not hatchgen's reader)."""
from __future__ import annotations

import math
import struct

import numpy as np
import pytest

from hatchgen.atlas import Atlas
from hatchgen.errors import InputError
from hatchgen.io.ktx2 import encode_ktx2, read_ktx2, write_ktx2
from hatchgen.mips import box_chain

KTX2_ID = b"\xabKTX 20\xbb\r\n\x1a\n"


def atlas_of(size, tones, seed=0, full_chain=True):
    rng = np.random.default_rng(seed)
    tiles = rng.integers(0, 256, (tones, size, size), dtype=np.uint8)
    levels = box_chain(tiles) if full_chain else (tiles,)
    return Atlas(levels=levels, style="crosshatch", targets=tuple(np.linspace(0, 0.8, tones)),
                 mips="box" if full_chain else "none", seed=seed)


def parse_spec(data: bytes) -> dict:
    """Parse a KTX2 file per the spec's 'File Structure' section."""
    assert data[:12] == KTX2_ID
    keys = ("vkFormat", "typeSize", "pixelWidth", "pixelHeight", "pixelDepth", "layerCount", "faceCount",
            "levelCount", "supercompressionScheme")
    h = dict(zip(keys, struct.unpack_from("<9I", data, 12)))
    (h["dfdByteOffset"], h["dfdByteLength"], h["kvdByteOffset"], h["kvdByteLength"], h["sgdByteOffset"],
     h["sgdByteLength"]) = struct.unpack_from("<IIIIQQ", data, 48)
    h["levels"] = [struct.unpack_from("<QQQ", data, 80 + 24 * p) for p in range(max(1, h["levelCount"]))]
    return h


@pytest.mark.parametrize("size, tones", [(16, 5), (8, 3), (4, 1), (32, 7)])
def test_header_index_and_levels_follow_the_spec(size, tones):
    atlas = atlas_of(size, tones)
    data = encode_ktx2(atlas)
    h = parse_spec(data)
    n_levels = int(math.log2(size)) + 1
    assert (h["vkFormat"], h["typeSize"], h["pixelWidth"], h["pixelHeight"], h["pixelDepth"]) == (9, 1, size, size, 0)
    assert (h["layerCount"], h["faceCount"], h["levelCount"], h["supercompressionScheme"]) == (tones, 1, n_levels, 0)
    # sections follow one another: DFD right after the level index, KVD right after the DFD
    assert h["dfdByteOffset"] == 80 + 24 * n_levels
    (dfd_total,) = struct.unpack_from("<I", data, h["dfdByteOffset"])
    assert dfd_total == h["dfdByteLength"] == h["kvdByteOffset"] - h["dfdByteOffset"] == 44
    assert h["sgdByteOffset"] == 0 and h["sgdByteLength"] == 0
    # level index: level 0 first; data smallest level first, each level 4-byte aligned
    # (lcm(texel block size 1, 4)), padding zero, tightly packed rows, layer by layer
    end_kvd = h["kvdByteOffset"] + h["kvdByteLength"]
    prev_end = end_kvd
    for p in reversed(range(n_levels)):
        off, length, raw = h["levels"][p]
        side = size >> p
        assert length == raw == tones * side * side
        assert off % 4 == 0 and prev_end <= off < prev_end + 4
        assert data[prev_end:off] == b"\0" * (off - prev_end)
        got = np.frombuffer(data, np.uint8, count=length, offset=off).reshape(tones, side, side)
        np.testing.assert_array_equal(got, atlas.levels[p])
        assert raw % (h["faceCount"] * max(1, h["layerCount"])) == 0
        prev_end = off + length
    assert prev_end == len(data)  # level 0 (largest) is last and ends the file
    # the spec's total size of the image data after levels[num_levels-1].byteOffset
    total = h["levels"][0][1] + sum(math.ceil(h["levels"][p][1] / 4) * 4 for p in range(1, n_levels))
    assert len(data) - h["levels"][n_levels - 1][0] == total


def test_data_format_descriptor_is_r8_unorm_linear():
    data = encode_ktx2(atlas_of(8, 2))
    h = parse_spec(data)
    w = struct.unpack_from("<11I", data, h["dfdByteOffset"])
    assert w[0] == 44
    assert w[1] & 0x1FFFF == 0 and w[1] >> 17 == 0  # vendorId KHRONOS, descriptorType BASICFORMAT
    assert w[2] & 0xFFFF == 2 and w[2] >> 16 == 24 + 16  # versionNumber 2, descriptorBlockSize one sample
    color_model, primaries, transfer, flags = (w[3] >> s & 0xFF for s in (0, 8, 16, 24))
    assert (color_model, primaries, transfer, flags) == (1, 1, 1, 0)  # RGBSDA, BT709, LINEAR, alpha straight
    assert w[4] == 0  # texelBlockDimension0..3 = 1×1×1×1
    assert w[5] == 1 and w[6] == 0  # bytesPlane0 = 1, others 0
    bit_offset, bit_length, channel = w[7] & 0xFFFF, (w[7] >> 16 & 0xFF) + 1, w[7] >> 24
    assert (bit_offset, bit_length, channel & 0x0F, channel >> 4) == (0, 8, 0, 0)  # RED, unsigned, linear
    assert w[8] == 0 and (w[9], w[10]) == (0, 255)  # samplePosition, sampleLower/Upper of UNORM8


def test_key_value_data_sorted_padded_and_has_writer():
    data = encode_ktx2(atlas_of(8, 2))
    h = parse_spec(data)
    pos, end, keys = h["kvdByteOffset"], h["kvdByteOffset"] + h["kvdByteLength"], []
    while pos < end:
        (n,) = struct.unpack_from("<I", data, pos)
        assert n >= 2 and pos % 4 == 0
        key, _, value = data[pos + 4:pos + 4 + n].partition(b"\0")
        keys.append(key.decode())
        if key == b"KTXwriter":
            assert value.startswith(b"hatchgen ") and value.endswith(b"\0")
        pad = -n % 4
        assert data[pos + 4 + n:pos + 4 + n + pad] == b"\0" * pad
        pos += 4 + n + pad
    assert pos == end and keys == sorted(keys) and "KTXwriter" in keys


def test_round_trip_and_determinism(tmp_path):
    atlas = atlas_of(32, 5, seed=3)
    path = write_ktx2(tmp_path / "a.ktx2", atlas)
    levels, header = read_ktx2(path)
    assert len(levels) == atlas.n_levels
    for a, b in zip(levels, atlas.levels):
        np.testing.assert_array_equal(a, b)
    assert header["layerCount"] == 5 and header["dfd"]["colorModel"] == 1 and header["kvd"]["KTXwriter"]
    write_ktx2(tmp_path / "b.ktx2", atlas_of(32, 5, seed=3))
    assert (tmp_path / "a.ktx2").read_bytes() == (tmp_path / "b.ktx2").read_bytes()


def test_single_level(tmp_path):
    atlas = atlas_of(16, 3, full_chain=False)
    h = parse_spec(encode_ktx2(atlas))
    assert h["levelCount"] == 1 and h["levels"][0][1] == 3 * 256
    levels, _ = read_ktx2(write_ktx2(tmp_path / "x.ktx2", atlas))
    np.testing.assert_array_equal(levels[0], atlas.levels[0])


def test_reader_rejects_bad_files(tmp_path):
    good = bytearray(encode_ktx2(atlas_of(8, 2)))
    cases = {
        "ident": (b"KTX 11" + bytes(good[6:]), "identifier"),
        "short": (bytes(good[:30]), "identifier"),
        "format": (bytes(good[:12]) + struct.pack("<I", 37) + bytes(good[16:]), "vkFormat is 37"),
        "trunc": (bytes(good[:-5]), "level 0"),
    }
    for name, (data, problem) in cases.items():
        path = tmp_path / f"{name}.ktx2"
        path.write_bytes(data)
        with pytest.raises(InputError, match=problem):
            read_ktx2(path)
    with pytest.raises(InputError, match="cannot be read"):
        read_ktx2(tmp_path / "missing.ktx2")
