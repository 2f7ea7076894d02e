"""Atlas and ramp textures: packing tones into RGBA layers and uploading hatchgen's own mip levels.

The packed layout puts the two tones adjacent to any tone position into one
texel, so pen-and-ink array mode needs ONE texture fetch per fragment: layer
``k`` of an RGBA8 texture array holds tones ``3k .. 3k+3`` (neighbouring
layers overlap by one tone; missing tones at the end repeat the darkest).
"""
from __future__ import annotations

import os

import numpy as np

from hatchgen.export.packed import pack_tones, packed_layer_count

__all__ = ["packed_layer_count", "pack_tones", "upload_packed_atlas", "upload_packed_level", "upload_strip",
           "upload_ramp", "set_filter", "FILTER_MODES"]


FILTER_MODES = {
    # name: (min filter, mag filter, uses mip levels, anisotropy)
    "nearest": ("NEAREST", "NEAREST", False, 1.0),
    "bilinear": ("LINEAR", "LINEAR", False, 1.0),
    "trilinear": ("LINEAR_MIPMAP_LINEAR", "LINEAR", True, 1.0),
    "aniso4": ("LINEAR_MIPMAP_LINEAR", "LINEAR", True, 4.0),
    "aniso16": ("LINEAR_MIPMAP_LINEAR", "LINEAR", True, 16.0),
}


def set_filter(ctx, texture, name: str, *, has_mips: bool):
    """Apply a named filter (falls back to bilinear minification when the texture has no mips)."""
    import moderngl

    min_f, mag_f, mips, aniso = FILTER_MODES[name]
    if mips and not has_mips:
        min_f = "LINEAR"
    texture.filter = (getattr(moderngl, min_f), getattr(moderngl, mag_f))
    texture.anisotropy = min(aniso, ctx.max_anisotropy) if mips and has_mips else 1.0


def _gl():
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")  # must precede the first OpenGL import
    from OpenGL import GL

    return GL


def upload_packed_atlas(ctx, atlas):
    """Create the packed RGBA texture array of ``atlas`` with its own levels as the mip levels.

    moderngl's ``TextureArray.write`` has no level argument, so: create, ``build_mipmaps``
    (allocates the chain), then ``glTexSubImage3D`` each of hatchgen's levels (PyOpenGL on the
    same context). Levels missing from the atlas (``mips="none"``) leave a texture without mips.
    """
    import moderngl

    size, layers = atlas.size, packed_layer_count(atlas.tones)
    tex = ctx.texture_array((size, size, layers), 4, pack_tones(atlas.levels[0]).tobytes(), dtype="f1")
    tex.repeat_x = tex.repeat_y = True
    n_levels = atlas.n_levels
    if n_levels > 1:
        tex.build_mipmaps(0, n_levels - 1)
        GL = _gl()
        GL.glBindTexture(GL.GL_TEXTURE_2D_ARRAY, tex.glo)
        GL.glPixelStorei(GL.GL_UNPACK_ALIGNMENT, 1)
        for lvl in range(1, n_levels):
            packed = pack_tones(atlas.levels[lvl])
            side = packed.shape[1]
            GL.glTexSubImage3D(GL.GL_TEXTURE_2D_ARRAY, lvl, 0, 0, 0, side, side, layers, GL.GL_RGBA,
                               GL.GL_UNSIGNED_BYTE, packed)
        GL.glBindTexture(GL.GL_TEXTURE_2D_ARRAY, 0)
    tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR if n_levels > 1 else moderngl.LINEAR, moderngl.LINEAR)
    return tex, n_levels > 1


def upload_packed_level(ctx, atlas, level: int):
    """Level ``level`` of ``atlas`` alone as a packed RGBA texture array without mips (bilinear, repeat).

    The object mapping's explicit level (``MAPPING_LEVEL``) blends two of these: on llvmpipe two
    bilinear fetches cost less than one trilinear fetch with any explicit level (``textureLod``,
    ``textureGrad`` and a bias all take its per-pixel mip path).
    """
    import moderngl

    packed = pack_tones(atlas.levels[level])
    side, layers = packed.shape[1], packed_layer_count(atlas.tones)
    tex = ctx.texture_array((side, side, layers), 4, np.ascontiguousarray(packed).tobytes(), dtype="f1")
    tex.repeat_x = tex.repeat_y = True
    tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
    return tex, False


def upload_strip(ctx, atlas):
    """The seed's layout: level-0 tiles side by side in one 2D texture, mips built by the driver."""
    from hatchgen.atlas import strip

    image = np.ascontiguousarray(strip(atlas, 0))
    tex = ctx.texture((image.shape[1], image.shape[0]), 1, image.tobytes(), dtype="f1")
    tex.repeat_x = tex.repeat_y = True
    tex.build_mipmaps()
    return tex, True


def upload_ramp(ctx, ramp: np.ndarray):
    """A 1D ramp as a (width, 1) R8 texture, nearest, clamp-to-edge, no mips."""
    import moderngl

    ramp = np.ascontiguousarray(np.asarray(ramp, dtype=np.uint8).reshape(-1))
    tex = ctx.texture((ramp.size, 1), 1, ramp.tobytes(), dtype="f1")
    tex.repeat_x = tex.repeat_y = False
    tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    return tex
