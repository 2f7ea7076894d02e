"""What a scene costs: :func:`effects` maps a :class:`~renderer.scene.Scene` to the features to build.

The names are :data:`renderer.gpu.shaderlib.FEATURES`: shader defines (one per
effect, so a scene pays only for its effects) and state-only features
(``MSAA``, ``MIPMAP``, ``ANISOTROPY``) the pipeline reads.
"""
from __future__ import annotations

from renderer.scene.shaders import REGISTRY

__all__ = ["effects", "aa_method", "edge_band"]


def aa_method(scene) -> str:
    """The anti-aliasing a scene is drawn with: ``"msaa"``, ``"edge"`` or ``"none"``.

    ``[output].aa = "auto"`` (the default) follows ``[output].samples``: with 2 or more it is
    ``"edge"`` for the shaders whose interiors need no supersampling (``edge_aa`` in
    :mod:`renderer.scene.shaders`: pen-and-ink and toon) and ``"msaa"`` for the others; with 0 or 1
    it is ``"none"``. ``"msaa"`` with fewer than 2 samples is ``"none"``; ``"edge"`` and ``"none"``
    ignore ``samples``.

    Examples
    --------
    >>> from renderer.scene import parse_scene
    >>> aa_method(parse_scene({})), aa_method(parse_scene({"style": {"shader": "basic"}}))
    ('edge', 'msaa')
    >>> aa_method(parse_scene({"output": {"samples": 0}})), aa_method(parse_scene({"output": {"aa": "edge", "samples": 0}}))
    ('none', 'edge')
    """
    aa = scene.output.aa
    if aa == "auto":
        aa = "edge" if REGISTRY[scene.style.shader].edge_aa else "msaa"
        if scene.output.samples < 2:
            aa = "none"
    if aa == "msaa" and scene.output.samples < 2:
        aa = "none"
    return aa


def edge_band(scene) -> float:
    """The edge resolve's fade band (px) for ``scene``: the widest ``edge_band`` of its shaders (parts included).

    The pass draws the whole mesh at once, so a part drawn with pen-and-ink widens it for all.

    Examples
    --------
    >>> from renderer.scene import parse_scene
    >>> edge_band(parse_scene({})), edge_band(parse_scene({"style": {"shader": "toon"}}))
    (1.0, 0.0)
    """
    shaders = {scene.style.shader} | {scene.part(p.name).style.shader for p in scene.parts}
    return max(REGISTRY[s].edge_band for s in shaders)


def effects(scene) -> frozenset:
    """The feature names a scene needs (see :data:`renderer.gpu.shaderlib.FEATURES`).

    Only these are composed, compiled, uploaded and generated: e.g. no
    ``HIGHLIGHTS`` means no specular code and no specular ramp.

    Parameters
    ----------
    scene : renderer.scene.Scene
        A validated scene; only its [style], [output] and parts are read.

    Examples
    --------
    >>> from renderer.scene import parse_scene
    >>> sorted(effects(parse_scene({"style": {"shader": "toon", "highlights": False}, "output": {"samples": 0}})))
    ['FRAGMENT_LIGHTING', 'SHADER_TOON', 'SILHOUETTES']
    """
    st = scene.style
    shader = REGISTRY[st.shader]     # what the shader can do: renderer.scene.shaders
    out = {f"SHADER_{st.shader.upper()}"}
    if shader.lit:
        if st.lighting == "fragment" or shader.per_fragment:
            out.add("FRAGMENT_LIGHTING")
        if st.highlights:
            out.add("HIGHLIGHTS")
    outline = st.outline if st.silhouettes else "none"
    if shader.can("SILHOUETTES") and outline == "ramp":
        out.add("SILHOUETTES")
    if outline in ("screen", "hull") and shader.can("OUTLINE"):
        out.add(f"OUTLINE_{outline.upper()}")
    if shader.can("ATLAS_MODES"):
        out.add(f"MODE_{st.mode.upper()}")
        if st.mode == "array" and st.blend:
            out.add("BLEND")
        if st.mode != "seed" and st.direction != "uv":
            out.add(f"DIRECTION_{st.direction.upper()}")
        # seamless with the surface direction: the field turns the object projections (renderer.meshes.seamless
        # follows the height's level sets, not the field)
        if st.mode != "seed" and st.direction != "screen" and (
                st.mapping == "object" or (st.mapping == "seamless" and st.direction == "surface")):
            out.add("MAPPING_OBJECT")
            if st.stroke_orientation in ("axes", "drawn") and st.direction != "surface":
                out.add(f"MAPPING_{st.stroke_orientation.upper()}")
        elif st.mode != "seed" and st.mapping == "seamless" and st.direction == "uv":
            out.add("MAPPING_SEAMLESS")
    if st.paper_texture == "grain":
        out.add("PAPER_GRAIN")
    if scene.parts:
        out.add("PARTS")
    if shader.can("CHECKER") and st.texture == "checker":
        out.add("CHECKER")
    samples_atlas = any(t.kind.startswith("atlas:") and t.needed(out) for t in shader.textures)
    if samples_atlas and st.filter in ("trilinear", "aniso4", "aniso16"):
        out.add("MIPMAP")
        if st.filter.startswith("aniso"):
            out.add("ANISOTROPY")
        elif ("MAPPING_OBJECT" in out or "MAPPING_SEAMLESS" in out) and st.mode == "array" \
                and st.mapping_level == "depth":
            out.add("MAPPING_LEVEL")
    aa = aa_method(scene)
    if aa == "msaa":
        out.add("MSAA")
    elif aa == "edge":
        out.add("AA_EDGE")
    return frozenset(out)
