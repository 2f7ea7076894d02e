"""KTX 2.0 writer and reader for tone atlases: a 2D array texture, R8_UNORM, all mip levels.

Layout written (KTX 2.0 specification, Khronos; all integers little-endian)::

    0    identifier «KTX 20»\\r\\n\\x1a\\n (12 bytes)
    12   vkFormat=9 (VK_FORMAT_R8_UNORM), typeSize=1, pixelWidth=pixelHeight=size, pixelDepth=0,
         layerCount=T (tones), faceCount=1, levelCount=L, supercompressionScheme=0
    48   index: dfdByteOffset, dfdByteLength, kvdByteOffset, kvdByteLength (u32), sgdByteOffset=0,
         sgdByteLength=0 (u64)
    80   level index, L × (byteOffset, byteLength, uncompressedByteLength) u64, level 0 first
    ..   data format descriptor: dfdTotalSize + one basic descriptor block (24 + 16 bytes),
         colorModel RGBSDA, primaries BT709, transfer LINEAR, one 8-bit RED sample 0..255
    ..   key/value data: KTXwriter (sorted by key, each entry padded to 4 bytes)
    ..   mip level array, smallest level first, each level aligned to lcm(texel block size 1, 4) = 4;
         within a level: layer (tone) by layer, rows top to bottom, tightly packed

Rows are stored top row first (the KTX default orientation ``rd``), the same
order as the PNG tiles.
"""
from __future__ import annotations

import struct
from pathlib import Path

import numpy as np

from hatchgen.errors import InputError

__all__ = ["IDENTIFIER", "VK_FORMAT_R8_UNORM", "encode_ktx2", "write_ktx2", "read_ktx2", "dfd_r8_unorm"]

IDENTIFIER = bytes([0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A])
VK_FORMAT_R8_UNORM = 9
KHR_DF_MODEL_RGBSDA = 1
KHR_DF_PRIMARIES_BT709 = 1
KHR_DF_TRANSFER_LINEAR = 1
KHR_DF_CHANNEL_RGBSDA_RED = 0
ALIGN = 4  # lcm(texel block size = 1 byte, 4)
_HEADER = struct.Struct("<12s9I")
_INDEX = struct.Struct("<4I2Q")
_LEVEL = struct.Struct("<3Q")


def _writer_string() -> str:
    from hatchgen.version import __version__

    return f"hatchgen {__version__}"


def dfd_r8_unorm() -> bytes:
    """Data Format Descriptor (dfdTotalSize + basic block) for VK_FORMAT_R8_UNORM, linear.

    Examples
    --------
    >>> d = dfd_r8_unorm(); len(d), struct.unpack_from("<I", d)[0]
    (44, 44)
    """
    block_size = 24 + 16 * 1
    words = [
        0 | (0 << 17),  # vendorId = KHRONOS (0), descriptorType = BASICFORMAT (0)
        2 | (block_size << 16),  # versionNumber = 2 (KDF 1.3+), descriptorBlockSize
        KHR_DF_MODEL_RGBSDA | (KHR_DF_PRIMARIES_BT709 << 8) | (KHR_DF_TRANSFER_LINEAR << 16) | (0 << 24),
        0,  # texelBlockDimension0..3 = 1 (stored as value − 1)
        1,  # bytesPlane0 = 1, bytesPlane1..3 = 0
        0,  # bytesPlane4..7 = 0
        # sample 0: bitOffset 0, bitLength 8 (stored 7), channelType RED, no qualifier flags
        0 | (7 << 16) | (KHR_DF_CHANNEL_RGBSDA_RED << 24),
        0,  # samplePosition0..3
        0,  # sampleLower
        255,  # sampleUpper
    ]
    body = struct.pack(f"<{len(words)}I", *words)
    return struct.pack("<I", 4 + len(body)) + body


def _kvd(pairs: dict) -> bytes:
    out = b""
    for key in sorted(pairs):
        kv = key.encode("utf-8") + b"\0" + pairs[key].encode("utf-8") + b"\0"
        out += struct.pack("<I", len(kv)) + kv + b"\0" * (-len(kv) % 4)
    return out


def _pad(buf: bytearray, align: int) -> None:
    buf.extend(b"\0" * (-len(buf) % align))


def encode_ktx2(atlas) -> bytes:
    """The KTX2 file bytes of an atlas (see the module docstring for the layout).

    Examples
    --------
    >>> from hatchgen.atlas import Atlas
    >>> from hatchgen.mips import box_chain
    >>> a = Atlas(levels=box_chain(np.zeros((3, 4, 4), np.uint8)), style="stipple", targets=(.1, .2, .3), mips="box", seed=0)
    >>> data = encode_ktx2(a); data[:12] == IDENTIFIER, struct.unpack_from("<9I", data, 12)
    (True, (9, 1, 4, 4, 0, 3, 1, 3, 0))
    """
    levels = atlas.levels
    n_levels = len(levels)
    tones, size = atlas.tones, atlas.size
    dfd = dfd_r8_unorm()
    kvd = _kvd({"KTXwriter": _writer_string()})
    dfd_off = _HEADER.size + _INDEX.size + _LEVEL.size * n_levels
    kvd_off = dfd_off + len(dfd)
    buf = bytearray(kvd_off + len(kvd))
    buf[kvd_off:] = kvd
    index = [None] * n_levels
    for lv in reversed(range(n_levels)):  # smallest level first in the file
        _pad(buf, ALIGN)
        data = np.ascontiguousarray(levels[lv], dtype=np.uint8).tobytes()
        index[lv] = (len(buf), len(data), len(data))
        buf.extend(data)
    _HEADER.pack_into(buf, 0, IDENTIFIER, VK_FORMAT_R8_UNORM, 1, size, size, 0, tones, 1, n_levels, 0)
    _INDEX.pack_into(buf, _HEADER.size, dfd_off, len(dfd), kvd_off, len(kvd), 0, 0)
    for lv, entry in enumerate(index):
        _LEVEL.pack_into(buf, _HEADER.size + _INDEX.size + _LEVEL.size * lv, *entry)
    buf[dfd_off:kvd_off] = dfd
    return bytes(buf)


def write_ktx2(path, atlas) -> Path:
    """Write ``atlas`` as a KTX2 file atomically (temporary file + rename); return the path."""
    from hatchgen.io.atomic import atomic_write_bytes

    path = Path(path)
    try:
        return atomic_write_bytes(path, encode_ktx2(atlas))
    except OSError as exc:
        raise InputError(f"{path}: cannot write KTX2 file ({exc.strerror or exc})") from None


def _fail(path, problem):
    raise InputError(f"{path}: {problem}")


def read_ktx2(path):
    """Read a KTX2 file written by :func:`write_ktx2`.

    Returns
    -------
    levels : tuple of ndarray
        ``levels[l]`` of shape (layers, size >> l, size >> l), uint8, like ``Atlas.levels``.
    header : dict
        The header fields, the index, ``level_index`` (list of (byteOffset,
        byteLength, uncompressedByteLength)), ``dfd`` (the decoded basic block)
        and ``kvd`` (dict of key → bytes value).

    Only uncompressed R8_UNORM 2D (array) textures are accepted; anything else
    raises :class:`~hatchgen.errors.InputError` naming the file and the field.
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        _fail(path, f"cannot be read ({exc.strerror or exc})")
    if len(data) < _HEADER.size + _INDEX.size or data[:12] != IDENTIFIER:
        _fail(path, "is not a KTX 2.0 file (bad identifier)")
    fields = _HEADER.unpack_from(data, 0)[1:]
    names = ("vkFormat", "typeSize", "pixelWidth", "pixelHeight", "pixelDepth", "layerCount", "faceCount",
             "levelCount", "supercompressionScheme")
    header = dict(zip(names, fields))
    idx_names = ("dfdByteOffset", "dfdByteLength", "kvdByteOffset", "kvdByteLength", "sgdByteOffset", "sgdByteLength")
    header.update(zip(idx_names, _INDEX.unpack_from(data, _HEADER.size)))
    expect = {"vkFormat": VK_FORMAT_R8_UNORM, "typeSize": 1, "pixelDepth": 0, "faceCount": 1,
              "supercompressionScheme": 0}
    for key, want in expect.items():
        if header[key] != want:
            _fail(path, f"{key} is {header[key]} (allowed: {want})")
    w, h, n_levels = header["pixelWidth"], header["pixelHeight"], header["levelCount"]
    if w == 0 or w != h or w & (w - 1):
        _fail(path, f"pixelWidth×pixelHeight is {w}×{h} (allowed: square, power of two)")
    if not 1 <= n_levels <= w.bit_length():
        _fail(path, f"levelCount is {n_levels} (allowed: 1..{w.bit_length()})")
    layers = max(1, header["layerCount"])
    lvl_off = _HEADER.size + _INDEX.size
    if len(data) < lvl_off + _LEVEL.size * n_levels:
        _fail(path, "is truncated (level index)")
    level_index = [_LEVEL.unpack_from(data, lvl_off + _LEVEL.size * lv) for lv in range(n_levels)]
    header["level_index"] = level_index
    d_off, d_len = header["dfdByteOffset"], header["dfdByteLength"]
    if d_off + d_len > len(data) or d_len < 44:
        _fail(path, "data format descriptor lies outside the file")
    words = struct.unpack_from("<11I", data, d_off)
    header["dfd"] = {
        "totalSize": words[0], "colorModel": words[3] & 0xFF, "colorPrimaries": (words[3] >> 8) & 0xFF,
        "transferFunction": (words[3] >> 16) & 0xFF, "bytesPlane0": words[5] & 0xFF,
        "channelType": words[7] >> 24, "bitLength": ((words[7] >> 16) & 0xFF) + 1,
    }
    k_off, k_len = header["kvdByteOffset"], header["kvdByteLength"]
    kvd, pos = {}, k_off
    while pos + 4 <= k_off + k_len <= len(data):
        (n,) = struct.unpack_from("<I", data, pos)
        entry = data[pos + 4:pos + 4 + n]
        key, _, value = entry.partition(b"\0")
        kvd[key.decode("utf-8", "replace")] = value
        pos += 4 + n + (-n % 4)
    header["kvd"] = kvd
    levels = []
    for lv, (off, length, raw) in enumerate(level_index):
        side = max(w >> lv, 1)
        want = layers * side * side
        if length != want or raw != want:
            _fail(path, f"level {lv} byteLength is {length} (expected {want} for {layers}×{side}×{side} R8)")
        if off % ALIGN or off + length > len(data):
            _fail(path, f"level {lv} byteOffset {off} is misaligned or outside the file")
        levels.append(np.frombuffer(data, np.uint8, count=want, offset=off).reshape(layers, side, side).copy())
    return tuple(levels), header
