"""The textures a scene samples: its atlas in three layouts, toon and edge ramps, paper grain.

Each is made on first use only (an atlas or ramp is generated through
:mod:`hatchgen.presets`, disk-cached) and kept in the :class:`TextureCache`
the :class:`~renderer.gpu.pipeline.Renderer` owns, so frames after the first
upload nothing: atlases by ``(spec, size, tones, mips, seed)``, each atlas's
``(texture, has_mips)`` uploads by the atlas itself (:class:`~renderer.gpu.cache.PerObject`)
and then by layout, ramp textures by ``(kind, options)``, paper grain arrays by seed.
"""
from __future__ import annotations

from renderer.gpu import textures as gt
from renderer.gpu.cache import PerObject

__all__ = ["SceneTextures", "TextureCache"]


class TextureCache:
    """The textures (and the atlases and grain arrays they come from) of one renderer."""

    def __init__(self):
        self.atlases: dict = {}          # (spec, size, tones, mips, seed) -> Atlas
        self.uploads = PerObject()       # Atlas -> {layout key: (texture, has_mips)}
        self.ramps: dict = {}            # (kind, options) -> texture
        self.grains: dict = {}           # seed -> (256, 256) uint8

    def texture_count(self) -> int:
        """GL textures held (atlas uploads and ramps)."""
        return sum(len(u) for u in self.uploads.values()) + len(self.ramps)

    def release(self) -> None:
        """Release every texture; atlases and arrays are left to the garbage collector."""
        for uploads in self.uploads.values():
            for tex, _ in uploads.values():
                tex.release()
        for tex in self.ramps.values():
            tex.release()
        self.__init__()


class SceneTextures:
    """The textures of one scene, made on first use and cached in ``cache``.

    Parameters
    ----------
    ctx : moderngl.Context
        The context textures are created in (current while they are).
    cache : TextureCache
        Shared between frames and scenes; :meth:`TextureCache.release` releases it.
    scene : renderer.scene.Scene
        Its [style] names the atlas, ramps and paper grain.
    atlas : hatchgen.atlas.Atlas, optional
        Replaces the scene's own atlas (benchmarks, tests).
    """

    def __init__(self, ctx, cache: TextureCache, scene, *, atlas=None):
        self.ctx, self.cache, self.scene, self.override = ctx, cache, scene, atlas

    def atlas(self):
        """The scene's :class:`hatchgen.atlas.Atlas` (the override when given)."""
        from hatchgen.presets import load_atlas

        if self.override is not None:
            return self.override
        st = self.scene.style
        key = (st.atlas, st.atlas_size, st.tones, st.mips, st.atlas_seed)
        if key not in self.cache.atlases:
            self.cache.atlases[key] = load_atlas(st.atlas, size=st.atlas_size, tones=st.tones, mips=st.mips,
                                                 seed=st.atlas_seed)
        return self.cache.atlases[key]

    def atlas_texture(self, layout: str):
        """The atlas as a texture with the scene's filter: ``layout`` is packed, strip or threshold."""
        atlas = self.atlas()
        uploads = self.cache.uploads.get(atlas, dict)
        key = layout if layout != "threshold" else (layout, self.scene.style.threshold_calibration)
        if key not in uploads:
            if layout == "threshold":
                from hatchgen.presets import load_threshold
                from renderer.gpu.threshold import upload_threshold

                uploads[key] = upload_threshold(self.ctx, load_threshold(
                    atlas, calibrate=self.scene.style.threshold_calibration))
            else:
                upload = gt.upload_packed_atlas if layout == "packed" else gt.upload_strip
                uploads[key] = upload(self.ctx, atlas)
        tex, has_mips = uploads[key]
        gt.set_filter(self.ctx, tex, self.scene.style.filter, has_mips=has_mips)
        return tex

    def atlas_level_texture(self, level: int):
        """Level ``level`` of the atlas alone, packed, bilinear, no mips (the object mapping's level pair)."""
        atlas = self.atlas()
        uploads = self.cache.uploads.get(atlas, dict)
        key = ("level", level)
        if key not in uploads:
            uploads[key] = gt.upload_packed_level(self.ctx, atlas, level)
        return uploads[key][0]

    def ramp_texture(self, kind: str):
        """The ``kind`` ramp (diffuse, specular or edge) with the scene's ramp options, as a texture."""
        from hatchgen.presets import load_ramp

        st = self.scene.style
        opts = {"width": st.ramp_width, "softness": st.ramp_softness}
        if kind == "diffuse":
            opts["bands"] = st.diffuse_bands
        else:
            opts["threshold"] = st.specular_threshold if kind == "specular" else st.edge_threshold
        key = (kind, tuple(sorted(opts.items())))
        if key not in self.cache.ramps:
            self.cache.ramps[key] = gt.upload_ramp(self.ctx, load_ramp(kind, **opts))
        return self.cache.ramps[key]

    def paper_grain(self):
        """The paper grain (256x256 uint8, seeded by ``[style].atlas_seed``) as an array."""
        from hatchgen.paper import make_paper_grain

        seed = self.scene.style.atlas_seed
        if seed not in self.cache.grains:
            self.cache.grains[seed] = make_paper_grain(size=256, seed=seed)
        return self.cache.grains[seed]

