"""The textures a scene samples: its atlas in three layouts, toon and edge ramps, paper grain.

Each is made on first use only (an atlas or ramp is generated through
:mod:`hatchgen.presets`, disk-cached) and kept in a dict the
:class:`~renderer.gpu.pipeline.Renderer` owns, so frames after the first upload
nothing. Keys are plain tuples: ``("atlas", spec, size, tones, mips, seed)``
for an :class:`~hatchgen.atlas.Atlas`, ``(layout, id(atlas))`` for its
``(texture, has_mips)``, ``("ramp", kind, options)`` for a ramp texture,
``("grain", seed)`` for the paper grain array.
"""
from __future__ import annotations

from renderer.gpu import textures as gt

__all__ = ["SceneTextures", "release_cached"]


class SceneTextures:
    """The textures of one scene, made on first use and cached in ``cache``.

    Parameters
    ----------
    ctx : moderngl.Context
        The context textures are created in (current while they are).
    cache : dict
        Shared between frames and scenes; :func:`release_cached` releases it.
    scene : renderer.scene.Scene
        Its [style] names the atlas, ramps and paper grain.
    atlas : hatchgen.atlas.Atlas, optional
        Replaces the scene's own atlas (benchmarks, tests).
    """

    def __init__(self, ctx, cache: dict, scene, *, atlas=None):
        self.ctx, self.cache, self.scene, self.override = ctx, cache, scene, atlas

    def atlas(self):
        """The scene's :class:`hatchgen.atlas.Atlas` (the override when given)."""
        from hatchgen.presets import load_atlas

        if self.override is not None:
            return self.override
        st = self.scene.style
        key = ("atlas", st.atlas, st.atlas_size, st.tones, st.mips, st.atlas_seed)
        if key not in self.cache:
            self.cache[key] = load_atlas(st.atlas, size=st.atlas_size, tones=st.tones, mips=st.mips,
                                         seed=st.atlas_seed)
        return self.cache[key]

    def atlas_texture(self, layout: str):
        """The atlas as a texture with the scene's filter: ``layout`` is packed, strip or threshold."""
        atlas = self.atlas()
        key = (layout, id(atlas)) if layout != "threshold" else (layout, id(atlas), self.scene.style.threshold_calibration)
        if key not in self.cache:
            self.cache[("keep", id(atlas))] = atlas  # keep it alive so its id stays unique
            if layout == "threshold":
                from hatchgen.presets import load_threshold
                from renderer.gpu.threshold import upload_threshold

                self.cache[key] = upload_threshold(self.ctx, load_threshold(
                    atlas, calibrate=self.scene.style.threshold_calibration))
            else:
                upload = gt.upload_packed_atlas if layout == "packed" else gt.upload_strip
                self.cache[key] = upload(self.ctx, atlas)
        tex, has_mips = self.cache[key]
        gt.set_filter(self.ctx, tex, self.scene.style.filter, has_mips=has_mips)
        return tex

    def ramp_texture(self, kind: str):
        """The ``kind`` ramp (diffuse, specular or edge) with the scene's ramp options, as a texture."""
        from hatchgen.presets import load_ramp

        st = self.scene.style
        opts = {"width": st.ramp_width, "softness": st.ramp_softness}
        if kind == "diffuse":
            opts["bands"] = st.diffuse_bands
        else:
            opts["threshold"] = st.specular_threshold if kind == "specular" else st.edge_threshold
        key = ("ramp", kind, tuple(sorted(opts.items())))
        if key not in self.cache:
            self.cache[key] = gt.upload_ramp(self.ctx, load_ramp(kind, **opts))
        return self.cache[key]

    def paper_grain(self):
        """The paper grain (256x256 uint8, seeded by ``[style].atlas_seed``) as an array."""
        from hatchgen.paper import make_paper_grain

        seed = self.scene.style.atlas_seed
        key = ("grain", seed)
        if key not in self.cache:
            self.cache[key] = make_paper_grain(size=256, seed=seed)
        return self.cache[key]


def release_cached(cache: dict) -> None:
    """Release every GPU object in ``cache``: textures, ``(texture, has_mips)`` pairs, anything with ``release``.

    Atlases and arrays (no ``release``) are left to the garbage collector; the
    caller empties the dict.
    """
    for value in cache.values():
        tex = value[0] if isinstance(value, tuple) else value
        if hasattr(tex, "release"):
            tex.release()
