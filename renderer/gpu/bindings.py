"""What one draw binds: a scene's uniform values and the textures its program samples, by unit.

:func:`uniform_values` is plain data (no GL); :func:`texture_units` asks
:class:`~renderer.gpu.scene_textures.SceneTextures` only for the textures the
scene's effects sample; :func:`bind_scene` sets both on a program, skipping
uniforms the compiler optimized away.
"""
from __future__ import annotations

from hatchgen.errors import InputError
from hatchgen.names import DIAGONAL_HATCH_STYLES
from renderer.gpu import programs as gp
from renderer.scene.effects import effects
from renderer.scene.shaders import EDGE_RAMP, REGISTRY, SHADER

__all__ = ["uniform_values", "texture_units", "bind_scene"]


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
    return {
        "uViewProjection": setup["view_projection"], "uUvScale": st.uv_scale, "uEye": setup["eye"],
        "uLightPosition": setup["light"], "uLightColor": li.color, "uShininess": m.shininess,
        "uKe": m.emissive, "uKa": m.ambient, "uKd": m.diffuse, "uKs": m.specular,
        "uGlobalAmbient": li.ambient, "uInk": st.ink, "uPaper": st.paper,
        "uCool": scene.gooch.cool, "uWarm": scene.gooch.warm, "uAlpha": scene.gooch.alpha,
        "uBeta": scene.gooch.beta, "uThresholdSoftness": st.threshold_softness,
        "uScreenTile": st.atlas_size / st.uv_scale[0], "uStrokeDensity": st.stroke_density,
    }


def texture_units(scene, fragment: str, textures) -> list:
    """``[(sampler uniform, texture)]`` in unit order for the ``fragment`` stage of ``scene``.

    ``textures`` is the scene's :class:`~renderer.gpu.scene_textures.SceneTextures`;
    only the textures the scene's effects sample are made. Seed mode needs a
    5-tone atlas and raises :class:`~hatchgen.errors.InputError` otherwise.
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
        if "MODE_SEED" in feats and textures.atlas().tones != 5:
            raise InputError(f"[style].mode: 'seed' needs a 5-tone atlas, {scene.style.atlas!r} has "
                             f"{textures.atlas().tones} (allowed: tones = 5, or mode = 'array')")
        units.append((tex.sampler, textures.atlas_texture(which)))
    return units


def bind_scene(program, scene, fragment: str, setup: dict, textures) -> None:
    """Set ``scene``'s uniforms on ``program`` and bind its textures (none for the ``gbuffer`` stage)."""
    for name, value in uniform_values(scene, setup).items():
        gp.set_uniform(program, name, value)
    if "MAPPING_OBJECT" in effects(scene):
        gp.set_uniform(program, "uMappingTurn", float(textures.atlas().style in DIAGONAL_HATCH_STYLES))
    if fragment == SHADER.gbuffer:
        return
    for unit, (name, tex) in enumerate(texture_units(scene, fragment, textures)):
        if gp.set_uniform(program, name, unit):
            tex.use(unit)
