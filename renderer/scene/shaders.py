"""The shader registry: every shader is declared once, here; everything else is derived from it.

Each :class:`Shader` names its fragment stage file (under ``shaders/``; the vertex stage is
``mesh.vert``), whether it is lit, the textures it binds and the optional features it can enable.
From this table come the ``[style].shader`` choices (:data:`SHADER_NAMES`), the ``SHADER_<NAME>``
defines (:mod:`renderer.gpu.shaderlib`), the stage of each program (:mod:`renderer.gpu.programs`),
the features a scene needs (:func:`renderer.scene.effects.effects`), the textures a draw binds
(:mod:`renderer.gpu.bindings`) and the CLI's ``--shader`` choices. Code elsewhere names a shader as
``SHADER.penink`` (an attribute per registered name), never as a string literal
(``tests/test_registries.py`` checks).

Adding a shader: one :class:`Shader` entry below and its ``.frag`` (``shaders/README.md``).

Examples
--------
>>> SHADER.penink, REGISTRY[SHADER.toon].stage, REGISTRY[SHADER.toon].lit
('penink', 'toon.frag', True)
>>> [t.sampler for t in REGISTRY[SHADER.toon].textures]
['uDiffuseRamp', 'uSpecularRamp']
>>> SHADER_NAMES
('basic', 'toon', 'penink', 'wireframe', 'textured', 'gooch', 'flat')
"""
from __future__ import annotations

import types
from dataclasses import dataclass

__all__ = ["Shader", "Texture", "REGISTRY", "SHADER", "SHADER_NAMES", "EDGE_RAMP"]


@dataclass(frozen=True)
class Texture:
    """A texture a program samples: its sampler uniform, what it holds, and the feature it needs.

    ``kind`` is ``"atlas:<layout>"`` (packed, strip or threshold: :class:`renderer.gpu.scene_textures.SceneTextures`;
    ``fine`` and ``coarse``: the two atlas levels an object-mapped draw blends, ``MAPPING_LEVEL``)
    or ``"ramp:<kind>"`` (diffuse, specular or edge). ``when`` is a feature name the scene's effects must
    have (``"!NAME"``: must not have), a tuple of those (all must hold), or None for always.

    Examples
    --------
    >>> t = Texture("uAtlas", "atlas:packed", ("MODE_ARRAY", "!MAPPING_LEVEL"))
    >>> t.needed({"MODE_ARRAY"}), t.needed({"MODE_ARRAY", "MAPPING_LEVEL"})
    (True, False)
    """

    sampler: str
    kind: str
    when: str | tuple | None = None

    def needed(self, features) -> bool:
        if self.when is None:
            return True
        conditions = (self.when,) if isinstance(self.when, str) else self.when
        return all(c[1:] not in features if c.startswith("!") else c in features for c in conditions)


@dataclass(frozen=True)
class Shader:
    """One shader.

    Parameters
    ----------
    name : str
        ``[style].shader`` value; its define is ``SHADER_<NAME>``.
    stage : str
        Fragment stage file under ``shaders/``.
    help : str
        One line: what it draws (the feature table and ``--help``).
    lit : bool
        Uses the light: per-vertex or per-fragment lighting (``FRAGMENT_LIGHTING``) and ``HIGHLIGHTS``.
    per_fragment : bool
        Always lit per fragment, whatever ``[style].lighting`` says.
    features : tuple
        Optional features it can enable: ``SILHOUETTES`` (the edge ramp), ``OUTLINE`` (the screen and
        hull outline passes), ``ATLAS_MODES`` (``MODE_<mode>``, ``BLEND``, ``DIRECTION_<direction>``),
        ``CHECKER`` (``[style].texture = "checker"``).
    textures : tuple of Texture
        What it samples besides the edge ramp of ``SILHOUETTES`` (:data:`EDGE_RAMP`).
    lines : bool
        Drawn as lines (GL wireframe).
    selectable : bool
        A ``[style].shader`` value (False: internal, the G-buffer).
    edge_aa : bool
        ``[output].aa = "auto"`` anti-aliases it with the edge resolve (its interior needs no supersampling).
    edge_band : float
        With the edge resolve: how far (px) beyond the pixels an edge crosses the pixels fade back to their own
        colour. 0 (only the pixels the edge crosses) for smooth shading; pen-and-ink takes 1, the width at
        which its strokes' turntable flicker stays below MSAA 4's (0.5 and 0.75 flicker more than MSAA 4
        there). For toon and Phong, 0 has less error and edge_error than 1, flicker below MSAA 4's, and a
        third of the pixels to shade (README, "Anti-aliasing").
    """

    name: str
    stage: str
    help: str
    lit: bool = False
    per_fragment: bool = False
    features: tuple = ()
    textures: tuple = ()
    lines: bool = False
    selectable: bool = True
    edge_aa: bool = False
    edge_band: float = 0.0

    def can(self, feature: str) -> bool:
        """Whether this shader can enable ``feature`` (one of the optional features above)."""
        return feature in self.features


#: the edge ramp every shader with ``SILHOUETTES`` samples
EDGE_RAMP = Texture("uEdgeRamp", "ramp:edge", "SILHOUETTES")

_REGISTRY = (
    Shader("basic", "basic.frag", "basic Phong: emissive + ambient + diffuse + specular", lit=True,
           features=("OUTLINE",)),
    Shader("toon", "toon.frag", "toon: diffuse, specular and edge ramps", lit=True, edge_aa=True,
           features=("SILHOUETTES", "OUTLINE"),
           textures=(Texture("uDiffuseRamp", "ramp:diffuse"), Texture("uSpecularRamp", "ramp:specular", "HIGHLIGHTS"))),
    Shader("penink", "penink.frag", "pen-and-ink: tone atlas driven by the lighting", lit=True, edge_aa=True,
           edge_band=1.0, features=("SILHOUETTES", "OUTLINE", "ATLAS_MODES"),
           textures=(Texture("uAtlas", "atlas:packed", ("MODE_ARRAY", "!MAPPING_LEVEL")),
                     Texture("uAtlasFine", "atlas:fine", "MAPPING_LEVEL"),
                     Texture("uAtlasCoarse", "atlas:coarse", "MAPPING_LEVEL"),
                     Texture("uThreshold", "atlas:threshold", "MODE_THRESHOLD"),
                     Texture("uStrip", "atlas:strip", "MODE_SEED"))),
    Shader("wireframe", "ink.frag", "wireframe lines in the ink colour", lines=True),
    Shader("textured", "textured.frag", "uv-mapped atlas strip or checker", features=("OUTLINE", "CHECKER"),
           textures=(Texture("uStrip", "atlas:strip", "!CHECKER"),)),
    Shader("gooch", "gooch.frag", "Gooch cool-to-warm: mix(k_cool, k_warm, (1 + N.L) / 2), [gooch] parameters",
           lit=True, per_fragment=True, features=("SILHOUETTES", "OUTLINE")),  # the signed N.L: per fragment
    Shader("flat", "ink.frag", "flat: the ink colour everywhere the mesh covers (the fill-rate floor)"),
    Shader("gbuffer", "gbuffer.frag", "G-buffer: position, normal, uv, lighting, specular term (float targets)",
           selectable=False),
)

#: name -> Shader, in declaration order
REGISTRY = {s.name: s for s in _REGISTRY}
#: the registered names as attributes: ``SHADER.penink == "penink"``
SHADER = types.SimpleNamespace(**{s.name: s.name for s in _REGISTRY})
#: ``[style].shader`` choices
SHADER_NAMES = tuple(s.name for s in _REGISTRY if s.selectable)
