"""What a scene holds: the allowed values of its choice keys and one frozen dataclass per TOML section.

Each field's default is the value an empty scene file gets; :mod:`renderer.scene`
validates a file's values into these dataclasses.

Examples
--------
>>> StyleSection().shader, OutputSection().size, SECTIONS["gooch"]().alpha
('penink', (1024, 1024), 0.25)
>>> import dataclasses
>>> MATERIAL_KEYS == tuple(f.name for f in dataclasses.fields(MaterialSection))
True
"""
from __future__ import annotations

from dataclasses import dataclass

__all__ = ["SHADERS", "MODES", "OUTLINES", "DIRECTIONS", "PAPER_TEXTURES", "THRESHOLD_CALIBRATIONS", "FRAME_STYLE_KEYS", "LIGHTING", "FILTERS",
           "MIPS", "TEXTURES", "BUILTIN_MESHES", "ATLAS_PRESETS", "SAMPLES", "AA_METHODS", "AA_EDGE_SHADERS", "MeshSection", "MaterialSection",
           "LightSection", "CameraSection", "StyleSection", "GoochSection", "PartSection", "OutputSection",
           "SECTIONS", "MATERIAL_KEYS", "NORMAL_SOURCES"]

SHADERS = ("basic", "toon", "penink", "wireframe", "textured", "gooch", "flat")
MODES = ("seed", "array", "threshold")
OUTLINES = ("ramp", "screen", "hull", "none")      # silhouettes: N.V ramp, screen-space edges, inverted hull
DIRECTIONS = ("uv", "surface", "screen")            # stroke direction: mesh uv, surface field, fixed on screen
PAPER_TEXTURES = ("none", "grain")
THRESHOLD_CALIBRATIONS = ("nearest", "bilinear")
NORMAL_SOURCES = ("file", "computed")             # [mesh].normals: the file's where it has them / always computed  # threshold mode: fast and fine / tone-exact as drawn
#: [style] keys that belong to the whole frame, not to one mesh part
FRAME_STYLE_KEYS = ("outline", "outline_width", "crease_angle", "paper_texture", "paper_strength", "paper_scale")
LIGHTING = ("vertex", "fragment")
FILTERS = ("nearest", "bilinear", "trilinear", "aniso4", "aniso16")
MIPS = ("strokes", "box", "none")
TEXTURES = ("atlas", "checker")
BUILTIN_MESHES = ("teapot", "sphere", "torus")
ATLAS_PRESETS = ("crosshatch", "stipple", "bricks", "pencil", "comic", "p", "o", "i", "u")
SAMPLES = (0, 1, 2, 4, 8, 16)
#: [output].aa: "auto" = with samples >= 2 edge for penink and toon, msaa for the others; none with 0 or 1
#: (renderer.scene.effects.aa_method)
AA_METHODS = ("auto", "msaa", "edge", "none")
#: the shaders "auto" anti-aliases with the edge resolve
AA_EDGE_SHADERS = ("penink", "toon")


@dataclass(frozen=True)
class MeshSection:
    source: str = "teapot"          # built-in name or a mesh file path (absolute after loading)
    tessellation: int = 12          # teapot / primitive subdivision
    crease_angle: float = 60.0      # degrees [0, 180]: files without normals split vertex normals at sharper edges
    normals: str = "file"           # file: a file's own normals where it has them | computed: ignore them (crease-aware)


@dataclass(frozen=True)
class MaterialSection:
    emissive: tuple = (0.0, 0.0, 0.0)
    ambient: tuple = (0.1, 0.1, 0.1)
    diffuse: tuple = (0.8, 0.8, 0.8)
    specular: tuple = (1.0, 1.0, 1.0)
    shininess: float = 32.0


@dataclass(frozen=True)
class LightSection:
    theta: float = 0.8
    phi: float = 0.5
    r: float = 10.0
    position: tuple | None = None       # point light at [x, y, z] (overrides theta/phi/r)
    directional: tuple | None = None    # light at infinity: direction towards the light
    color: tuple = (1.0, 1.0, 1.0)
    ambient: tuple = (1.0, 1.0, 1.0)    # global ambient


@dataclass(frozen=True)
class CameraSection:
    theta: float = 1.2
    phi: float = 0.0
    r: float = 3.5                      # the mesh is scaled to a unit bounding sphere
    fov: float = 40.0
    auto: bool = True                   # turn the default view toward a model seen edge-on; false once any other
                                        # [camera] key (or --theta/--phi/--r) is given, unless auto = true is given


@dataclass(frozen=True)
class StyleSection:
    shader: str = "penink"
    atlas: str = "crosshatch"           # preset name or an atlas .json path
    mode: str = "array"
    lighting: str = "fragment"
    highlights: bool = True
    silhouettes: bool = True
    blend: bool = True
    filter: str = "trilinear"
    uv_scale: tuple = (1.0, 1.0)        # a number or [u, v] in the file
    ink: tuple = (0.0, 0.0, 0.0)
    paper: tuple = (1.0, 1.0, 1.0)
    tones: int = 5                      # generated atlases
    atlas_size: int = 512
    atlas_seed: int = 0
    mips: str = "strokes"
    texture: str = "atlas"              # textured shader: atlas strip or checker
    diffuse_bands: int = 2              # toon ramps
    specular_threshold: float = 0.5
    edge_threshold: float = 0.3
    ramp_softness: float = 0.0
    ramp_width: int = 256
    outline: str = "ramp"               # ramp | screen | hull | none (silhouettes = false: none)
    outline_width: float = 2.0          # pixels (screen, hull)
    crease_angle: float = 60.0          # degrees: normal discontinuities above it are creases (screen, hull)
    direction: str = "uv"               # uv | surface | screen (penink stroke direction)
    threshold_softness: float = 1.0     # threshold mode: anti-aliasing width in pixels
    threshold_calibration: str = "nearest"  # nearest: fast, fine strokes | bilinear: tone exact as drawn, slow
    paper_texture: str = "none"         # none | grain (hatchgen.paper, seeded by atlas_seed)
    paper_strength: float = 0.12        # grain depth: paper varies in [1 - strength, 1]
    paper_scale: float = 1.0            # grain texels per pixel


@dataclass(frozen=True)
class GoochSection:
    """Gooch et al. 1998 cool-to-warm: k_cool = cool + alpha Kd, k_warm = warm + beta Kd."""

    cool: tuple = (0.0, 0.0, 0.55)
    warm: tuple = (0.3, 0.3, 0.0)
    alpha: float = 0.25
    beta: float = 0.5


@dataclass(frozen=True)
class PartSection:
    """Per-part overrides of [style] and [material] keys: ``(key, value)`` pairs as given in the file."""

    name: str
    overrides: tuple = ()


@dataclass(frozen=True)
class OutputSection:
    size: tuple = (1024, 1024)
    samples: int = 4                    # MSAA sample count (aa = "msaa")
    aa: str = "auto"                    # auto | msaa | edge | none (renderer.scene.effects.aa_method)
    background: tuple = (1.0, 1.0, 1.0)


#: section name -> dataclass, in file order
SECTIONS = {
    "mesh": MeshSection, "material": MaterialSection, "light": LightSection,
    "camera": CameraSection, "style": StyleSection, "output": OutputSection, "gooch": GoochSection,
}
#: [material] keys (a [parts.<group>] key among these overrides [material], any other overrides [style])
MATERIAL_KEYS = ("emissive", "ambient", "diffuse", "specular", "shininess")
