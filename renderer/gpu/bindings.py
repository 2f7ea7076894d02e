"""What one draw binds: a scene's uniform values and the textures its program samples, by unit.

:func:`uniform_values` is plain data (no GL); :func:`texture_units` asks
:class:`~renderer.gpu.scene_textures.SceneTextures` only for the textures the
scene's effects sample; :func:`bind_scene` sets both on a program, skipping
uniforms the compiler optimized away.
"""
from __future__ import annotations

import math

from hatchgen.errors import InputError
from hatchgen.names import DIAGONAL_HATCH_STYLES
from hatchgen.ramps import EDGE_BAND
from renderer.gpu import programs as gp
from renderer.scene.effects import effects
from renderer.scene.shaders import EDGE_RAMP, REGISTRY, SHADER

__all__ = ["uniform_values", "mapping_levels", "level_bias", "texture_units", "bind_scene", "SEAMLESS_LEVEL_BIAS"]

#: levels the seamless mapping's isotropic level is raised by (shaders/mesh.vert, MAPPING_SEAMLESS): a
#: turntable's compensated excess flicker falls (0 -> 0.5: blob 0.0035 -> 0.0033, torus knot 0.0036 -> 0.0032,
#: 12 frames at 2 degrees, 512²); the dark tones take it back (shaders/chunks/mapping_pars.glsl)
SEAMLESS_LEVEL_BIAS = 0.5


def uniform_values(scene, setup: dict) -> dict:
    """Uniform name -> value for ``scene`` framed by ``setup`` (:func:`renderer.gpu.pipeline.camera_setup`).

    Examples
    --------
    >>> from renderer.gpu.pipeline import camera_setup
    >>> from renderer.scene import parse_scene
    >>> s = parse_scene({"style": {"atlas_size": 256, "uv_scale": 2}})
    >>> values = uniform_values(s, camera_setup(s))
    >>> values["uKd"], values["uScreenTile"], values["uViewProjection"].shape
    ((0.8, 0.8, 0.8), 128.0, (4, 4))
    """
    m, li, st = scene.material, scene.light, scene.style
    # the seamless coordinates are in tiles already (a scale would break their whole-tile steps across edges)
    uv_scale = (1.0, 1.0) if "MAPPING_SEAMLESS" in effects(scene) else st.uv_scale
    return {
        "uViewProjection": setup["view_projection"], "uUvScale": uv_scale, "uEye": setup["eye"],
        "uLightPosition": setup["light"], "uLightColor": li.color, "uShininess": m.shininess,
        "uKe": m.emissive, "uKa": m.ambient, "uKd": m.diffuse, "uKs": m.specular,
        "uGlobalAmbient": li.ambient, "uInk": st.ink, "uPaper": st.paper,
        "uCool": scene.gooch.cool, "uWarm": scene.gooch.warm, "uAlpha": scene.gooch.alpha,
        "uBeta": scene.gooch.beta, "uThresholdSoftness": st.threshold_softness,
        "uScreenTile": st.atlas_size / st.uv_scale[0], "uStrokeDensity": st.stroke_density,
        "uPixelFootprint": pixel_footprint(scene, setup),
        "uEdgeScale": st.edge_threshold / (EDGE_BAND * scene.output.size[1]),
    }


def pixel_footprint(scene, setup: dict) -> float:
    """Side of a pixel at clip w = 1 on a plane facing the camera: ``2 / (P[1][1] H)`` (``uPixelFootprint``)."""
    return 2.0 / (float(setup["projection"][1][1]) * scene.output.size[1])


def level_bias(scene) -> float:
    """Levels the vertex stage adds to the mapping's level: :data:`SEAMLESS_LEVEL_BIAS` with ``MAPPING_SEAMLESS``, else 0.

    The draw's level pair (:func:`mapping_levels`) stays the facing level's: the bias moves each fragment
    towards the pair's coarse level, and beyond it to the coarse level itself (a bias in the pair as well
    made the strokes coarser: 2.17 px wide against 1.96 px on the reference sphere at 768², and raised the
    blob's seam share to 1.18 % from 0.73 %).

    Examples
    --------
    >>> from renderer.scene import parse_scene
    >>> level_bias(parse_scene({"style": {"mapping": "seamless"}})), level_bias(parse_scene({"style": {"mapping": "object"}}))
    (0.5, 0.0)
    """
    return SEAMLESS_LEVEL_BIAS if "MAPPING_SEAMLESS" in effects(scene) else 0.0


def mapping_levels(scene, setup: dict, *, size: int, levels: int) -> tuple:
    """``(fine, coarse)``: the two atlas levels an object-mapped draw blends (``MAPPING_LEVEL``).

    Each fragment's level comes from the vertex stage (``shaders/mesh.vert``: texels per pixel where
    the surface faces the camera, from its depth); the draw binds the level the vertex stage gives at
    the middle depth of the visible half of the unit bounding sphere (``|eye| - 1/2``), floored, and the
    next one, and a fragment whose level lies outside them takes the nearer (two bilinear fetches of
    two textures without mips: on llvmpipe cheaper than one trilinear fetch with an explicit level).
    At camera distances r = 2.6-3.2 the visible half spans ``log2(r / (r - 1))`` = 0.5-0.7 levels;
    measured at the default camera (512² and 1024²): 1-20 % of the object's pixels want a finer level
    than the pair's, by 0.05 on average, and 2-4 % (grazing: the foreshortening term) a coarser one, by
    0.8-0.9 levels on average, which they do not get.

    Parameters
    ----------
    scene, setup : the scene and its :func:`renderer.gpu.pipeline.camera_setup`.
    size : int
        Texels along a tile side at level 0; ``levels``: the atlas's level count.

    Examples
    --------
    >>> from renderer.gpu.pipeline import camera_setup
    >>> from renderer.scene import parse_scene
    >>> s = parse_scene({"output": {"size": [512, 512]}})
    >>> mapping_levels(s, camera_setup(s), size=512, levels=10)
    (2, 3)
    >>> mapping_levels(s, camera_setup(s), size=512, levels=1)
    (0, 0)
    """
    depth = max(math.hypot(*setup["eye"]) - 0.5, 1e-6)
    level = math.log2(depth * pixel_footprint(scene, setup) * scene.style.stroke_density * size)
    fine = int(min(max(math.floor(level), 0), max(levels - 2, 0)))
    return fine, min(fine + 1, levels - 1)


def texture_units(scene, fragment: str, textures, *, setup: dict | None = None) -> list:
    """``[(sampler uniform, texture)]`` in unit order for the ``fragment`` stage of ``scene``.

    ``textures`` is the scene's :class:`~renderer.gpu.scene_textures.SceneTextures`;
    only the textures the scene's effects sample are made. Seed mode needs a
    5-tone atlas and raises :class:`~hatchgen.errors.InputError` otherwise. ``setup`` (the camera,
    :func:`renderer.gpu.pipeline.camera_setup`) picks the level pair of ``MAPPING_LEVEL``.
    """
    feats = effects(scene)
    units = []
    for tex in REGISTRY[fragment].textures + (EDGE_RAMP,):   # declared in renderer.scene.shaders
        if not tex.needed(feats):
            continue
        source, _, which = tex.kind.partition(":")
        if source == "ramp":
            units.append((tex.sampler, textures.ramp_texture(which)))
            continue
        if which in ("fine", "coarse"):
            atlas = textures.atlas()
            pair = mapping_levels(scene, setup, size=atlas.size, levels=atlas.n_levels)
            units.append((tex.sampler, textures.atlas_level_texture(pair[which == "coarse"])))
            continue
        if "MODE_SEED" in feats and textures.atlas().tones != 5:
            raise InputError(f"[style].mode: 'seed' needs a 5-tone atlas, {scene.style.atlas!r} has "
                             f"{textures.atlas().tones} (allowed: tones = 5, or mode = 'array')")
        units.append((tex.sampler, textures.atlas_texture(which)))
    return units


def bind_scene(program, scene, fragment: str, setup: dict, textures) -> None:
    """Set ``scene``'s uniforms on ``program`` and bind its textures (none for the ``gbuffer`` stage)."""
    for name, value in uniform_values(scene, setup).items():
        gp.set_uniform(program, name, value)
    feats = effects(scene)
    if "MAPPING_OBJECT" in feats or "MAPPING_SEAMLESS" in feats:
        gp.set_uniform(program, "uMappingTurn", float(textures.atlas().style in DIAGONAL_HATCH_STYLES))
        gp.set_uniform(program, "uMappingLevelBias", level_bias(scene))
        atlas = textures.atlas()
        gp.set_uniform(program, "uMappingTexels", float(atlas.size))   # MAPPING_LEVEL's texels
        gp.set_uniform(program, "uMappingLevelBase",
                       float(mapping_levels(scene, setup, size=atlas.size, levels=atlas.n_levels)[0]))
    if fragment == SHADER.gbuffer:
        return
    for unit, (name, tex) in enumerate(texture_units(scene, fragment, textures, setup=setup)):
        if gp.set_uniform(program, name, unit):
            tex.use(unit)
