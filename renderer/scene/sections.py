"""What a scene holds: one frozen dataclass per TOML section, each key declared with its schema.

Every field is a :func:`~renderer.scene.schema.key`: its type, default (the value an empty scene
file gets), range or choices and one-line help, beside the key. :func:`renderer.scene.parse.parse_scene`
is a loop over these declarations; ``hatchrender schema`` and the README's table of scene keys are
made from them (:mod:`renderer.scene.schema`). Adding a scene key: one ``key(...)`` line here (and,
when it changes what is drawn, its use in :func:`renderer.scene.effects.effects` or the GPU code).

Examples
--------
>>> StyleSection().shader, OutputSection().size, SECTIONS["gooch"]().alpha
('penink', (1024, 1024), 0.25)
>>> import dataclasses
>>> MATERIAL_KEYS == tuple(f.name for f in dataclasses.fields(MaterialSection))
True
>>> "outline" in FRAME_STYLE_KEYS, "atlas" in FRAME_STYLE_KEYS
(True, False)
"""
from __future__ import annotations

from dataclasses import dataclass

from hatchgen.names import PRESET, PRESET_NAMES
from renderer.meshes.formats import BUILTIN_MESHES, MESH
from renderer.scene.schema import key, keys_of
from renderer.scene.shaders import REGISTRY, SHADER, SHADER_NAMES

__all__ = ["SHADERS", "MODES", "OUTLINES", "DIRECTIONS", "MAPPINGS", "STROKE_ORIENTATIONS", "MAPPING_LEVELS", "PAPER_TEXTURES", "THRESHOLD_CALIBRATIONS", "FRAME_STYLE_KEYS",
           "LIGHTING", "FILTERS", "MIPS", "TEXTURES", "BUILTIN_MESHES", "ATLAS_PRESETS", "SAMPLES", "MeshSection",
           "MaterialSection", "LightSection", "CameraSection", "StyleSection", "GoochSection", "PartSection",
           "OutputSection", "SECTIONS", "MATERIAL_KEYS", "PARSE_ORDER", "AA_METHODS", "AA_EDGE_SHADERS", "NORMAL_SOURCES"]

SHADERS = SHADER_NAMES                              # declared in renderer.scene.shaders
ATLAS_PRESETS = PRESET_NAMES                        # declared in hatchgen.names
MODES = ("seed", "array", "threshold")
OUTLINES = ("ramp", "screen", "hull", "none")      # silhouettes: N.V ramp, screen-space edges, inverted hull
DIRECTIONS = ("uv", "surface", "screen")            # stroke direction: the mapping's axes, the mesh's field, the page
MAPPINGS = ("seamless", "object", "uv")             # atlas coordinates: a per-mesh parameterization, object-space projections, the mesh's uv
STROKE_ORIENTATIONS = ("level", "axes", "drawn")    # mapping object: height level sets (rings on tops), projection axes, the atlas as drawn
MAPPING_LEVELS = ("depth", "screen")                # mapping object: mip level from the depth, or the GPU's (screen derivatives)
PAPER_TEXTURES = ("none", "grain")
THRESHOLD_CALIBRATIONS = ("nearest", "bilinear")  # threshold mode: fast and fine / tone-exact as drawn
NORMAL_SOURCES = ("file", "computed")             # [mesh].normals: the file's where it has them / always computed
LIGHTING = ("vertex", "fragment")
FILTERS = ("nearest", "bilinear", "trilinear", "aniso4", "aniso16")
MIPS = ("strokes", "box", "none")
TEXTURES = ("atlas", "checker")
SAMPLES = (0, 1, 2, 4, 8, 16)
#: [output].aa: "auto" = with samples >= 2 edge for the shaders that declare edge_aa, msaa for the others;
#: none with 0 or 1 (renderer.scene.effects.aa_method)
AA_METHODS = ("auto", "msaa", "edge", "none")
#: the shaders "auto" anti-aliases with the edge resolve (from the registry)
AA_EDGE_SHADERS = tuple(name for name, shader in REGISTRY.items() if shader.edge_aa)
_COLOUR = {"lo": 0.0, "hi": 16.0}    # light and material colours
_UNIT = {"lo": 0.0, "hi": 1.0}
_ANGLE = {"lo": -1e3, "hi": 1e3}     # orbit angles, radians
_FAR = {"lo": -1e6, "hi": 1e6}


@dataclass(frozen=True)
class MeshSection:
    """[mesh]: what is drawn."""

    source: str = key("mesh", MESH.teapot, "a built-in mesh or a mesh file path, relative to the scene file")
    tessellation: int = key("integer", 12, "teapot patch / primitive subdivision", lo=1, hi=64)
    crease_angle: float = key("number", 60.0, "degrees: where a file brings no normals, faces meeting at more "
                              "than this keep their own normals", lo=0.0, hi=180.0)
    normals: str = key("choice", "file", "file: a file's own normals where it has them; computed: ignore them "
                       "(crease-aware)", choices=NORMAL_SOURCES)


@dataclass(frozen=True)
class MaterialSection:
    """[material]: the Phong material."""

    emissive: tuple = key("vector", (0.0, 0.0, 0.0), "emitted colour", **_COLOUR)
    ambient: tuple = key("vector", (0.1, 0.1, 0.1), "ambient reflectance", **_COLOUR)
    diffuse: tuple = key("vector", (0.8, 0.8, 0.8), "diffuse reflectance", **_COLOUR)
    specular: tuple = key("vector", (1.0, 1.0, 1.0), "specular reflectance", **_COLOUR)
    shininess: float = key("number", 32.0, "Phong exponent (0 allowed)", lo=0.0, hi=1e5)


@dataclass(frozen=True)
class LightSection:
    """[light]: one light, on an orbit (theta, phi, r), at a position, or at infinity."""

    theta: float = key("number", 0.8, "orbit polar angle (radians)", **_ANGLE)
    phi: float = key("number", 0.5, "orbit azimuth (radians)", **_ANGLE)
    r: float = key("number", 10.0, "orbit radius", **_FAR)
    position: tuple | None = key("point", None, "a point light at [x, y, z], instead of theta/phi/r", **_FAR)
    directional: tuple | None = key("direction", None, "a light at infinity: the direction towards it, instead of "
                                    "theta/phi/r (not with position)", first=True, **_FAR)
    color: tuple = key("vector", (1.0, 1.0, 1.0), "light colour", **_COLOUR)
    ambient: tuple = key("vector", (1.0, 1.0, 1.0), "global ambient", **_COLOUR)


@dataclass(frozen=True)
class CameraSection:
    """[camera]: an orbit around the mesh (scaled to a unit bounding sphere)."""

    theta: float = key("number", 1.2, "orbit polar angle (radians)", **_ANGLE)
    phi: float = key("number", 0.0, "orbit azimuth (radians)", **_ANGLE)
    r: float = key("number", 3.5, "orbit radius (the mesh fits a unit sphere)", **_FAR)
    fov: float = key("number", 40.0, "vertical field of view (degrees)", lo=1.0, hi=170.0)
    auto: bool = key("auto", True, "turn the default view toward a model seen edge-on; default true only when no "
                     "other [camera] key is given", unless=("theta", "phi", "r", "fov"))


@dataclass(frozen=True)
class StyleSection:
    """[style]: how it is drawn (any key but the whole-frame ones may be set per mesh part)."""

    shader: str = key("choice", SHADER.penink, "the shader (renderer.scene.shaders)", choices=SHADER_NAMES)
    atlas: str = key("atlas", PRESET.crosshatch, "tone atlas: a preset or an atlas .json, relative to the scene file",
                     choices=PRESET_NAMES, first=True)
    mode: str = key("choice", "array", "pen-and-ink: seed 5-tile strip, texture array, or threshold texture",
                    choices=MODES)
    lighting: str = key("choice", "fragment", "lighting per vertex or per fragment", choices=LIGHTING)
    highlights: bool = key("boolean", True, "specular term (highlight, specular ramp, paper highlight)")
    silhouettes: bool = key("boolean", True, "outlines at all (false: outline none)")
    blend: bool = key("boolean", True, "array mode: blend the two tones next to the lighting")
    filter: str = key("choice", "trilinear", "atlas minification filter", choices=FILTERS)
    mapping: str = key("choice", "seamless", "atlas coordinates: seamless (a parameterization computed once per mesh "
                       "at stroke_density, continuous over the surface: rings along the height level sets, around "
                       "tubes; with direction surface the object projections), object (projected along the object "
                       "axis the normal faces most, at stroke_density) or uv (the mesh's uv x uv_scale)",
                       choices=MAPPINGS)
    stroke_density: float = key("number", 2.0, "mapping object / seamless: atlas tiles per unit length (the mesh fits a unit "
                                "sphere)", lo=1e-3, hi=1e4)
    stroke_orientation: str = key("choice", "level", "mapping object: hatching along the level sets of the height "
                                  "(rings on tops; projections meet without seams), along each projection's own "
                                  "axes (the earlier default), or the atlas as drawn on every projection, mirrored by "
                                  "the side faced (diagonal cross-hatching: steadier under a turntable, seams where "
                                  "tops meet sides)", choices=STROKE_ORIENTATIONS)
    mapping_level: str = key("choice", "depth", "mapping object, array mode, trilinear: the mip level from the depth "
                             "(texels per pixel facing the camera, raised only at grazing angles: steady under a "
                             "turntable) or the GPU's own from the screen derivatives (moves with the view angle)",
                             choices=MAPPING_LEVELS)
    uv_scale: tuple = key("uv", (1.0, 1.0), "mapping uv: atlas repeats per uv unit: a number or [u, v]", lo=1e-6,
                          hi=1e6, first=True)
    ink: tuple = key("vector", (0.0, 0.0, 0.0), "ink colour", **_UNIT)
    paper: tuple = key("vector", (1.0, 1.0, 1.0), "paper colour", **_UNIT)
    tones: int = key("integer", 5, "tones of a generated atlas", lo=2, hi=16)
    atlas_size: int = key("pow2", 512, "tile side of a generated atlas", lo=4, hi=4096, first=True)
    atlas_seed: int = key("integer", 0, "seed of a generated atlas and of the paper grain", lo=0, hi=2**32 - 1)
    mips: str = key("choice", "strokes", "mip levels of a generated atlas", choices=MIPS)
    texture: str = key("choice", "atlas", "textured shader: the atlas strip or a checker", choices=TEXTURES)
    diffuse_bands: int = key("integer", 2, "toon: diffuse ramp bands", lo=1, hi=256)
    specular_threshold: float = key("number", 0.5, "toon: specular ramp step", **_UNIT)
    edge_threshold: float = key("number", 0.3, "toon and silhouettes: edge ramp width", **_UNIT)
    ramp_softness: float = key("number", 0.0, "toon ramps: 0 hard steps, up to 1 anti-aliased", **_UNIT)
    ramp_width: int = key("integer", 256, "toon ramps: texels", lo=2, hi=4096)
    outline: str = key("choice", "ramp", "outline: N.V edge ramp, screen-space edges, inverted hull, or none",
                       choices=OUTLINES, frame=True)
    outline_width: float = key("number", 2.0, "screen and hull outlines: width in pixels", lo=0.0, hi=64.0,
                               lo_open=True, frame=True)
    crease_angle: float = key("number", 60.0, "screen and hull outlines: normal discontinuities above this many "
                              "degrees are creases", lo=0.0, hi=180.0, frame=True)
    direction: str = key("choice", "uv", "pen-and-ink stroke direction: the mapping's own axes, the mesh's curvature field, or fixed on screen",
                         choices=DIRECTIONS)
    threshold_softness: float = key("number", 1.0, "threshold mode: anti-aliasing width in pixels", lo=0.0, hi=16.0,
                                    lo_open=True)
    threshold_calibration: str = key("choice", "nearest", "threshold mode: nearest (fast, fine strokes) or bilinear "
                                     "(tone exact as drawn, slow)", choices=THRESHOLD_CALIBRATIONS)
    paper_texture: str = key("choice", "none", "paper grain (hatchgen.paper, seeded by atlas_seed)",
                             choices=PAPER_TEXTURES, frame=True)
    paper_strength: float = key("number", 0.12, "grain depth: paper varies in [1 - strength, 1]", frame=True, **_UNIT)
    paper_scale: float = key("number", 1.0, "grain texels per pixel", lo=0.05, hi=64.0, frame=True)


@dataclass(frozen=True)
class GoochSection:
    """[gooch]: Gooch et al. 1998 cool-to-warm: k_cool = cool + alpha Kd, k_warm = warm + beta Kd."""

    cool: tuple = key("vector", (0.0, 0.0, 0.55), "cool colour", **_UNIT)
    warm: tuple = key("vector", (0.3, 0.3, 0.0), "warm colour", **_UNIT)
    alpha: float = key("number", 0.25, "share of the diffuse colour in the cool tone", **_UNIT)
    beta: float = key("number", 0.5, "share of the diffuse colour in the warm tone", **_UNIT)


@dataclass(frozen=True)
class PartSection:
    """Per-part overrides of [style] and [material] keys: ``(key, value)`` pairs as given in the file."""

    name: str
    overrides: tuple = ()


@dataclass(frozen=True)
class OutputSection:
    """[output]: the frame."""

    size: tuple = key("size", (1024, 1024), "frame [width, height] in pixels", lo=1, hi=8192)
    samples: int = key("samples", 4, "MSAA samples (0 = off; llvmpipe supports up to 4)", lo=0, hi=16,
                       choices=SAMPLES)
    aa: str = key("choice", "auto", "anti-aliasing: auto (with samples >= 2: edge for pen-and-ink and toon, msaa "
                  "for the others; none with 0 or 1), msaa, edge (feature-edge resolve) or none", choices=AA_METHODS)
    background: tuple = key("vector", (1.0, 1.0, 1.0), "background colour", **_UNIT)


#: section name -> dataclass, in file order
SECTIONS = {
    "mesh": MeshSection, "material": MaterialSection, "light": LightSection,
    "camera": CameraSection, "style": StyleSection, "output": OutputSection, "gooch": GoochSection,  # registry-ok: the [gooch] section
}
#: the order parse_scene checks the sections in (so that of several bad values the same one is reported)
PARSE_ORDER = ("mesh", "material", "light", "camera", "style", "gooch", "output")  # registry-ok: the [gooch] section
#: [material] keys (a [parts.<group>] key among these overrides [material], any other overrides [style])
MATERIAL_KEYS = tuple(keys_of(MaterialSection))
#: [style] keys that belong to the whole frame, not to one mesh part
FRAME_STYLE_KEYS = tuple(name for name, spec in keys_of(StyleSection).items() if spec.frame)
