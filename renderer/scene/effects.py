"""What a scene costs: :func:`effects` maps a :class:`~renderer.scene.Scene` to the features to build.

The names are :data:`renderer.gpu.shaderlib.FEATURES`: shader defines (one per
effect, so a scene pays only for its effects) and state-only features
(``MSAA``, ``MIPMAP``, ``ANISOTROPY``) the pipeline reads.
"""
from __future__ import annotations

__all__ = ["effects", "aa_method"]


def aa_method(scene) -> str:
    """The anti-aliasing a scene is drawn with: ``"msaa"``, ``"edge"`` or ``"none"``.

    ``[output].aa = "auto"`` (the default) follows ``[output].samples``: with 2 or more it is
    ``"edge"`` for pen-and-ink and toon (the shaders whose interiors need no supersampling) and
    ``"msaa"`` for the others; with 0 or 1 it is ``"none"``. ``"msaa"`` with fewer than 2 samples
    is ``"none"``; ``"edge"`` and ``"none"`` ignore ``samples``.

    Examples
    --------
    >>> from renderer.scene import parse_scene
    >>> aa_method(parse_scene({})), aa_method(parse_scene({"style": {"shader": "basic"}}))
    ('edge', 'msaa')
    >>> aa_method(parse_scene({"output": {"samples": 0}})), aa_method(parse_scene({"output": {"aa": "edge", "samples": 0}}))
    ('none', 'edge')
    """
    from renderer.scene.sections import AA_EDGE_SHADERS

    aa = scene.output.aa
    if aa == "auto":
        aa = "edge" if scene.style.shader in AA_EDGE_SHADERS else "msaa"
        if scene.output.samples < 2:
            aa = "none"
    if aa == "msaa" and scene.output.samples < 2:
        aa = "none"
    return aa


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
    out = {f"SHADER_{st.shader.upper()}"}
    lit = st.shader in ("basic", "toon", "penink", "gooch")
    if lit:
        if st.lighting == "fragment" or st.shader == "gooch":  # gooch needs the signed N.L: per fragment
            out.add("FRAGMENT_LIGHTING")
        if st.highlights:
            out.add("HIGHLIGHTS")
    outline = st.outline if st.silhouettes else "none"
    if st.shader in ("toon", "penink", "gooch") and outline == "ramp":
        out.add("SILHOUETTES")
    if outline in ("screen", "hull") and st.shader not in ("wireframe", "flat"):
        out.add(f"OUTLINE_{outline.upper()}")
    samples_atlas = (st.shader == "penink") or (st.shader == "textured" and st.texture == "atlas")
    if st.shader == "penink":
        out.add(f"MODE_{st.mode.upper()}")
        if st.mode == "array" and st.blend:
            out.add("BLEND")
        if st.mode != "seed" and st.direction != "uv":
            out.add(f"DIRECTION_{st.direction.upper()}")
    if st.paper_texture == "grain":
        out.add("PAPER_GRAIN")
    if scene.parts:
        out.add("PARTS")
    if st.shader == "textured" and st.texture == "checker":
        out.add("CHECKER")
    if samples_atlas and st.filter in ("trilinear", "aniso4", "aniso16"):
        out.add("MIPMAP")
        if st.filter.startswith("aniso"):
            out.add("ANISOTROPY")
    aa = aa_method(scene)
    if aa == "msaa":
        out.add("MSAA")
    elif aa == "edge":
        out.add("AA_EDGE")
    return frozenset(out)
