"""Float64 reference shading from G-buffer arrays, following the SHADING DEFINITIONS exactly.

Every function takes arrays (``(..., 3)`` positions and normals) and returns
arrays; options are keyword-only. The guards are the ones the GLSL uses:

- ``safe_normalize(v, fallback)``: ``v/|v|`` if ``|v|² > 1e-24`` else ``fallback``.
- ``N = safe_normalize(normal, face_normal)``, flipped toward the viewer if ``N·V < 0``.
- ``V = safe_normalize(eye − P, N)``; point light ``L = safe_normalize(light − P, N)``
  (light at the surface point: head-on); directional light (``light_w = 0``) ``L = normalize(light)``.
- ``H = safe_normalize(L + V, N)``: L + V = 0 implies N·L = −N·V ≤ 0, so facing = 0 and specular 0.
- ``facing = N·L > 0``; ``specTerm = facing · (shininess ≤ 0 ? 1 : max(N·H, 0)^shininess)``
  (pow(0, 0) never happens: shininess 0 takes the first branch).

Without a ``face_normal`` (a G-buffer that has none) the fallback for a zero
normal is the direction to the eye; GL uses the geometric face normal there.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from hatchgen.errors import InputError
from renderer.meshes.mesh import safe_normalize

__all__ = [
    "Material",
    "safe_normalize",
    "shading_vectors",
    "specular_term",
    "lighting",
    "shade_basic",
    "penink_tone_position",
    "penink_tones",
    "penink_intensity",
    "penink_color",
    "smoothstep",
    "seed_tile",
    "seed_strip_u",
    "SEED_THRESHOLDS",
    "seed_band_margin",
    "penink_band_margin",
    "ramp_lookup",
    "shade_toon",
]

SEED_THRESHOLDS = (0.2, 0.4, 0.6)
SEED_HIGHLIGHT = 0.2


class Material(NamedTuple):
    """Phong material: emissive Ke, ambient Ka, diffuse Kd, specular Ks (RGB), shininess."""

    emissive: tuple = (0.0, 0.0, 0.0)
    ambient: tuple = (0.1, 0.1, 0.1)
    diffuse: tuple = (0.8, 0.8, 0.8)
    specular: tuple = (1.0, 1.0, 1.0)
    shininess: float = 32.0


def _material(material):
    if material is None:
        material = Material()
    if isinstance(material, dict):
        material = Material(**material)
    fields = {}
    for key in ("emissive", "ambient", "diffuse", "specular"):
        value = np.asarray(getattr(material, key), dtype=np.float64)
        if value.shape not in ((3,), ()) or not np.isfinite(value).all():
            raise InputError(f"[material].{key}: {value.tolist()} (allowed: three finite numbers)")
        fields[key] = np.broadcast_to(value, (3,))
    shininess = float(material.shininess)
    if not np.isfinite(shininess):
        raise InputError(f"[material].shininess: {shininess!r} (allowed: a finite number >= 0)")
    return fields, shininess


def _rgb(value, key):
    value = np.broadcast_to(np.asarray(value, dtype=np.float64), (3,))
    if not np.isfinite(value).all():
        raise InputError(f"{key}: {value.tolist()} (allowed: three finite numbers)")
    return value


def _dot(a, b):
    return np.einsum("...i,...i->...", a, b)


def shading_vectors(position, normal, *, eye, light, light_w=1.0, face_normal=None):
    """N, V, L, H (unit, ``(..., 3)``) with every guard of the definitions.

    Parameters
    ----------
    position, normal : array (..., 3)
        World-space G-buffer values.
    eye : array (3,)
    light : array (3,)
        Light position (``light_w = 1``) or the direction towards the light (``light_w = 0``).
    face_normal : array (..., 3), optional
        Geometric normal used where ``normal`` is zero or NaN.

    Examples
    --------
    >>> v = shading_vectors([0.0, 0, 0], [0.0, 0, 1], eye=[0, 0, 5], light=[0, 0, -5])
    >>> v["H"].tolist(), float(v["n_dot_l"])
    ([0.0, 0.0, 1.0], -1.0)
    """
    position = np.asarray(position, dtype=np.float64)
    eye = np.asarray(eye, dtype=np.float64)
    light = np.asarray(light, dtype=np.float64)
    to_eye = eye - position
    if face_normal is None:
        fallback = safe_normalize(to_eye, np.array([0.0, 1.0, 0.0]))
    else:
        fallback = safe_normalize(face_normal, np.array([0.0, 1.0, 0.0]))
    n = safe_normalize(normal, fallback)
    v = safe_normalize(to_eye, n)
    n = np.where((_dot(n, v) < 0.0)[..., None], -n, n)
    if float(light_w) == 0.0:
        length = np.linalg.norm(light)
        if not (np.isfinite(length) and length > 0):
            raise InputError(f"[light].direction: {light.tolist()} (allowed: a nonzero finite vector)")
        l = np.broadcast_to(light / length, n.shape)
    else:
        l = safe_normalize(light - position, n)
    h = safe_normalize(l + v, n)
    return {"N": n, "V": v, "L": l, "H": h, "n_dot_l": _dot(n, l), "n_dot_v": _dot(n, v), "n_dot_h": _dot(n, h)}


def specular_term(n_dot_l, n_dot_h, *, shininess):
    """``facing · (shininess ≤ 0 ? 1 : max(N·H, 0)^shininess)``, facing = N·L > 0.

    Examples
    --------
    >>> specular_term(np.array([0.5, 0.5, -0.1]), np.array([1.0, 0.0, 1.0]), shininess=0.0).tolist()
    [1.0, 1.0, 0.0]
    >>> specular_term(np.array([0.5]), np.array([0.0]), shininess=1e4).tolist()
    [0.0]
    """
    n_dot_l = np.asarray(n_dot_l, dtype=np.float64)
    facing = n_dot_l > 0.0
    if shininess <= 0.0:
        power = np.ones_like(n_dot_l)
    else:
        power = np.power(np.maximum(np.asarray(n_dot_h, dtype=np.float64), 0.0), float(shininess))
    return np.where(facing, power, 0.0)


def lighting(n_dot_l, *, light_color=(1.0, 1.0, 1.0)):
    """The pen-and-ink tone driver ``clamp(max(N·L, 0) · mean(lightColor), 0, 1)``.

    Examples
    --------
    >>> lighting(np.array([-0.5, 0.25, 1.0]), light_color=(2.0, 2.0, 2.0)).tolist()
    [0.0, 0.5, 1.0]
    """
    mean_color = float(np.mean(_rgb(light_color, "[light].color")))
    return np.clip(np.maximum(np.asarray(n_dot_l, dtype=np.float64), 0.0) * mean_color, 0.0, 1.0)


def shade_basic(position, normal, *, eye, light, light_w=1.0, material=None, light_color=(1.0, 1.0, 1.0),
                global_ambient=(1.0, 1.0, 1.0), face_normal=None):
    """Basic Phong: ``Ke + Ka·ambient + Kd·color·max(N·L,0) + Ks·color·specTerm``, clamped to [0, 1].

    Examples
    --------
    >>> c = shade_basic([0.0, 0, 0], [0.0, 0, 1], eye=[0, 0, 5], light=[0, 0, 5])
    >>> c.round(6).tolist()
    [1.0, 1.0, 1.0]
    >>> m = Material(specular=(0, 0, 0))
    >>> shade_basic([0.0, 0, 0], [0.0, 0, 1], eye=[0, 0, 5], light=[0, 0, -5], material=m).tolist()
    [0.1, 0.1, 0.1]
    """
    fields, shininess = _material(material)
    color = _rgb(light_color, "[light].color")
    ambient = _rgb(global_ambient, "[light].ambient")
    vec = shading_vectors(position, normal, eye=eye, light=light, light_w=light_w, face_normal=face_normal)
    diffuse = np.maximum(vec["n_dot_l"], 0.0)[..., None]
    spec = specular_term(vec["n_dot_l"], vec["n_dot_h"], shininess=shininess)[..., None]
    out = fields["emissive"] + fields["ambient"] * ambient + fields["diffuse"] * color * diffuse
    out = out + fields["specular"] * color * spec
    return np.clip(out, 0.0, 1.0)


def smoothstep(edge0, edge1, x):
    """GLSL ``smoothstep``: 0 below ``edge0``, 1 above ``edge1``, Hermite in between.

    >>> smoothstep(0.1, 0.3, np.array([0.0, 0.2, 0.5])).round(12).tolist()
    [0.0, 0.5, 1.0]
    """
    t = np.clip((np.asarray(x, dtype=np.float64) - edge0) / (edge1 - edge0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def penink_tone_position(light_level, spec, *, tones, highlights=True):
    """Tone position ``p = (1 − lighting)·(T − 1)``, times ``1 − smoothstep(0.1, 0.3, spec)`` with highlights.

    Examples
    --------
    >>> penink_tone_position(np.array([0.0, 0.5, 1.0]), np.zeros(3), tones=5).tolist()
    [4.0, 2.0, 0.0]
    >>> penink_tone_position(np.array([0.0]), np.array([1.0]), tones=5).tolist()
    [0.0]
    """
    if int(tones) < 2:
        raise InputError(f"tones: {tones!r} (allowed: >= 2)")
    p = (1.0 - np.asarray(light_level, dtype=np.float64)) * (int(tones) - 1)
    if highlights:
        p = p * (1.0 - smoothstep(0.1, 0.3, spec))
    return p


def penink_tones(p, *, tones, blend=True):
    """``(lower tone, upper tone, weight of upper)`` for tone position ``p``.

    blend on: ``floor(p)`` and ``floor(p) + 1`` mixed by ``fract(p)`` (the upper tone is
    clamped to T−1, where its weight is 0). blend off: ``round(p)`` with weight 0
    (GLSL ``floor(p + 0.5)``: halves round up).

    Examples
    --------
    >>> lo, hi, w = penink_tones(np.array([0.0, 2.25, 4.0]), tones=5)
    >>> lo.tolist(), hi.tolist(), w.tolist()
    ([0, 2, 4], [1, 3, 4], [0.0, 0.25, 0.0])
    """
    p = np.clip(np.asarray(p, dtype=np.float64), 0.0, int(tones) - 1)
    if blend:
        lower = np.floor(p)
        weight = p - lower
        upper = np.minimum(lower + 1, int(tones) - 1)
        return lower.astype(np.int64), upper.astype(np.int64), weight
    nearest = np.floor(p + 0.5).astype(np.int64)
    return nearest, nearest, np.zeros_like(p)


def penink_intensity(p, tone_intensity, *, blend=True):
    """Paper intensity (1 = paper) at tone position ``p`` from per-tone intensities ``(..., T)``.

    ``tone_intensity[..., t]`` is the atlas texel of tone ``t`` (or, for a
    1-pixel object, the mean of tone ``t``'s 1×1 level divided by 255).

    Examples
    --------
    >>> penink_intensity(np.array([0.5]), np.array([1.0, 0.5, 0.0])).tolist()
    [0.75]
    """
    tone_intensity = np.asarray(tone_intensity, dtype=np.float64)
    tones = tone_intensity.shape[-1]
    lower, upper, weight = penink_tones(p, tones=tones, blend=blend)
    table = np.broadcast_to(tone_intensity, np.shape(weight) + (tones,))
    a = np.take_along_axis(table, lower[..., None], axis=-1)[..., 0]
    b = np.take_along_axis(table, upper[..., None], axis=-1)[..., 0]
    return a + (b - a) * weight


def penink_color(intensity, *, ink_color=(0.0, 0.0, 0.0), paper_color=(1.0, 1.0, 1.0), edge=None):
    """``mix(ink, paper, intensity)``, times the edge ramp value when silhouettes are on.

    Examples
    --------
    >>> penink_color(np.array([0.25])).tolist()
    [[0.25, 0.25, 0.25]]
    """
    i = np.asarray(intensity, dtype=np.float64)[..., None]
    ink, paper = _rgb(ink_color, "ink_color"), _rgb(paper_color, "paper_color")
    color = ink + (paper - ink) * i
    if edge is not None:
        color = color * np.asarray(edge, dtype=np.float64)[..., None]
    return color


def seed_tile(light_level, spec, *, highlights=True):
    """The seed's strip tile: 0 where spec > 0.2 (highlight), else 4, 3, 2, 1 for lighting
    < 0.2, [0.2, 0.4), [0.4, 0.6), >= 0.6.

    Examples
    --------
    >>> seed_tile(np.array([0.0, 0.2, 0.39, 0.4, 0.6, 1.0]), np.zeros(6)).tolist()
    [4, 3, 3, 2, 1, 1]
    >>> seed_tile(np.array([0.0]), np.array([0.3])).tolist()
    [0]
    """
    light_level = np.asarray(light_level, dtype=np.float64)
    tile = 4 - np.searchsorted(np.array(SEED_THRESHOLDS), light_level, side="right")
    if highlights:
        tile = np.where(np.asarray(spec, dtype=np.float64) > SEED_HIGHLIGHT, 0, tile)
    return tile.astype(np.int64)


def seed_strip_u(uv_x, tile):
    """Strip coordinate ``uv.x·0.2 + 0.2·tile`` (raw, no wrap: the seed's tile bleeding stays).

    >>> seed_strip_u(np.array([0.5]), np.array([4])).tolist()
    [0.9]
    """
    return np.asarray(uv_x, dtype=np.float64) * 0.2 + 0.2 * np.asarray(tile)


def seed_band_margin(light_level, spec, *, highlights=True):
    """Distance to the nearest band threshold (lighting 0.2/0.4/0.6, spec 0.2).

    GL computes lighting in float32: where the margin is below ~1e-6 GL and
    this reference may pick neighbouring bands; tests exclude those pixels.

    >>> seed_band_margin(np.array([0.2, 0.5]), np.array([0.0, 0.0])).round(12).tolist()
    [0.0, 0.1]
    """
    light_level = np.asarray(light_level, dtype=np.float64)
    margin = np.min(np.abs(light_level[..., None] - np.array(SEED_THRESHOLDS)), axis=-1)
    if highlights:
        margin = np.minimum(margin, np.abs(np.asarray(spec, dtype=np.float64) - SEED_HIGHLIGHT))
    return margin


def penink_band_margin(p, *, blend=True):
    """Distance of tone position ``p`` to where the chosen tone index changes.

    blend off: the nearest tone flips at half-integers; blend on: ``floor(p)``
    changes at integers (the blended colour is continuous there). GL computes
    ``p`` in float32, so pixels with a margin below ~1e-6·(T−1) may differ.

    >>> penink_band_margin(np.array([1.5, 2.25]), blend=False).tolist()
    [0.0, 0.25]
    >>> penink_band_margin(np.array([1.0, 2.25])).tolist()
    [0.0, 0.25]
    """
    p = np.asarray(p, dtype=np.float64)
    shifted = p if blend else p + 0.5
    fraction = shifted - np.floor(shifted)
    return np.minimum(fraction, 1.0 - fraction)


def ramp_lookup(ramp, x):
    """Nearest lookup with clamp: ``ramp[clamp(floor(x·width), 0, width−1)] / 255``.

    Examples
    --------
    >>> ramp_lookup(np.array([0, 128, 255], dtype=np.uint8), np.array([0.0, 0.5, 0.999, 1.0, 2.0])).round(4).tolist()
    [0.0, 0.502, 1.0, 1.0, 1.0]
    """
    ramp = np.asarray(ramp)
    values = ramp.astype(np.float64) / 255.0 if ramp.dtype == np.uint8 else ramp.astype(np.float64)
    x = np.nan_to_num(np.asarray(x, dtype=np.float64), nan=0.0)
    index = np.clip(np.floor(x * len(values)), 0, len(values) - 1).astype(np.int64)
    return values[index]


def _masked_slope(e, mask, axis, normal=None):
    """Per-pixel derivative of ``e`` along ``axis``: central differences, one-sided where a neighbour is off
    ``mask`` or, given ``normal`` (H, W, 3), across a crease (normals more than 20° apart: another primitive,
    whose varyings the GPU's 2 x 2 quad does not see)."""
    fwd = np.roll(e, -1, axis) - e
    bwd = e - np.roll(e, 1, axis)
    has_f = np.roll(mask, -1, axis)
    has_b = np.roll(mask, 1, axis)
    if normal is not None:
        n = np.asarray(normal, np.float64)
        has_f = has_f & (np.einsum("...i,...i->...", n, np.roll(n, -1, axis)) > 0.94)
        has_b = has_b & (np.einsum("...i,...i->...", n, np.roll(n, 1, axis)) > 0.94)
    edge = [slice(None)] * e.ndim
    edge[axis] = -1
    has_f[tuple(edge)] = False
    edge[axis] = 0
    has_b[tuple(edge)] = False
    both = has_f & has_b
    return np.where(both, 0.5 * (fwd + bwd), np.where(has_f, fwd, np.where(has_b, bwd, 0.0)))


def edge_index(n_dot_v, *, threshold, frame_height, mask=None, normal=None):
    """The edge ramp's index (shaders/chunks/edge_pars.glsl): ``max(e, threshold · d / (EDGE_BAND · H))``.

    ``e = max(N·V, 0)`` per pixel (an image), ``d = e / |∇e|`` its linear distance to ``e = 0`` in pixels,
    ``∇`` by central differences within ``mask`` (the object's pixels), one-sided at its rim and, given
    ``normal``, at creases (the GPU takes it per 2 × 2 quad from one primitive's varyings, extrapolated past
    its edges). ``EDGE_BAND`` is :data:`hatchgen.ramps.EDGE_BAND`.

    Examples
    --------
    >>> e = np.tile(np.linspace(0.0, 0.3, 64), (4, 1))            # N.V rising 0.3 over 64 px
    >>> edge_index(e, threshold=0.3, frame_height=100)[0, [1, 32, 63]].round(3).tolist()
    [0.038, 1.2, 2.362]
    >>> bool(edge_index(np.full((4, 4), 0.2), threshold=0.3, frame_height=100).min() > 1)   # a flat face
    True
    """
    e = np.maximum(np.asarray(n_dot_v, np.float64), 0.0)
    mask = np.ones(e.shape, bool) if mask is None else np.asarray(mask, bool)
    gy, gx = _masked_slope(e, mask, 0, normal), _masked_slope(e, mask, 1, normal)
    from hatchgen.ramps import EDGE_BAND

    distance = e / np.maximum(np.hypot(gx, gy), 1e-9)
    return np.maximum(e, threshold * distance / (EDGE_BAND * frame_height))


def shade_toon(position, normal, *, eye, light, light_w=1.0, material=None, diffuse_ramp, specular_ramp=None,
               edge_ramp=None, face_normal=None, edge_band=None):
    """Toon: ``edge(max(N·V,0)) · (Kd·diffuse(max(N·L,0)) + Ks·specular(specTerm))``, clamped to [0, 1].

    ``specular_ramp=None`` (no highlights) drops the specular term; ``edge_ramp=None`` uses 1.
    ``edge_band=(threshold, frame_height, mask)`` reads the edge ramp at :func:`edge_index` of the image
    (the shaders' band along the silhouette); ``None``, at ``max(N·V, 0)`` (the seed's ramp).

    Examples
    --------
    >>> ramp = np.array([0, 255], dtype=np.uint8)
    >>> shade_toon([0.0, 0, 0], [0.0, 0, 1], eye=[0, 0, 5], light=[0, 0, 5], diffuse_ramp=ramp).tolist()
    [0.8, 0.8, 0.8]
    """
    fields, shininess = _material(material)
    vec = shading_vectors(position, normal, eye=eye, light=light, light_w=light_w, face_normal=face_normal)
    color = fields["diffuse"] * ramp_lookup(diffuse_ramp, np.maximum(vec["n_dot_l"], 0.0))[..., None]
    if specular_ramp is not None:
        spec = specular_term(vec["n_dot_l"], vec["n_dot_h"], shininess=shininess)
        color = color + fields["specular"] * ramp_lookup(specular_ramp, spec)[..., None]
    if edge_ramp is not None:
        index = np.maximum(vec["n_dot_v"], 0.0) if edge_band is None else \
            edge_index(vec["n_dot_v"], threshold=edge_band[0], frame_height=edge_band[1], mask=edge_band[2],
                       normal=vec["N"])
        color = color * ramp_lookup(edge_ramp, index)[..., None]
    return np.clip(color, 0.0, 1.0)
