"""Threshold textures on the GPU: hatchgen.threshold's levels as the mip levels of one RG32F texture."""
from __future__ import annotations

import numpy as np

__all__ = ["upload_threshold"]


def upload_threshold(ctx, levels: tuple):
    """Create a REPEAT RG32F 2D texture with ``levels`` (from :func:`hatchgen.threshold.threshold_levels`).

    ``Texture.write`` takes a ``level``, so each of hatchgen's levels is written as
    its own mip level (not rebuilt by the driver). Returns ``(texture, has_mips)``.
    """
    import moderngl

    base = np.ascontiguousarray(levels[0], np.float32)
    side = base.shape[0]
    tex = ctx.texture((side, side), 2, base.tobytes(), dtype="f4")
    tex.repeat_x = tex.repeat_y = True
    if len(levels) > 1:
        tex.build_mipmaps(0, len(levels) - 1)
        for lvl in range(1, len(levels)):
            tex.write(np.ascontiguousarray(levels[lvl], np.float32).tobytes(), level=lvl)
    tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR if len(levels) > 1 else moderngl.LINEAR, moderngl.LINEAR)
    return tex, len(levels) > 1
