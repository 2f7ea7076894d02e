"""The N.V edge ramp keeps to a band along the silhouette (shaders/chunks/edge_pars.glsl): a flat face seen at
a grazing angle is hatched, not filled with ink, while a smooth model's outline band stays as the seed drew it."""
from __future__ import annotations

import numpy as np
import pytest

from hatchgen.pixels import brightness
from renderer.meshes import box, sphere
from renderer.scene import parse_scene


def _facing(g):
    """N.V per pixel of a G-buffer."""
    eye = g["eye"] - g["position"]
    return np.einsum("...i,...i->...", g["normal"], eye / np.linalg.norm(eye, axis=-1, keepdims=True))


@pytest.mark.parametrize("shader", ["penink", "toon", "gooch"])
def test_a_flat_face_at_a_grazing_angle_is_not_filled_with_ink(renderer, gl_ctx, shader):
    """The default camera sees the box's top at N.V about 0.3 (below the edge threshold everywhere): the
    seed's ramp inked all of it (mean brightness under 0.05); within the band it keeps its shading."""
    scene = parse_scene({"output": {"size": [384, 384]}, "style": {"shader": shader}})
    mesh = box()
    image, g = brightness(renderer.render(scene, mesh=mesh)), renderer.gbuffer(scene, mesh=mesh)
    top = g["mask"] & (g["normal"][..., 1] > 0.99)
    facing = _facing(g)
    assert top.sum() > 2000 and np.median(facing[top]) < scene.style.edge_threshold   # the case: below the step
    assert image[top].mean() > 0.3, f"{shader}: the top face is {image[top].mean():.3f} bright (inked over)"


def test_a_smooth_models_outline_band_is_kept(renderer, gl_ctx):
    """On the sphere at the default camera the pixels below the edge threshold (N.V < 0.3, the seed's band,
    about 12 px wide at 384²) are still ink, and the outline is not wider than that band."""
    scene = parse_scene({"output": {"size": [384, 384]}})
    mesh = sphere(96)
    image, g = brightness(renderer.render(scene, mesh=mesh)), renderer.gbuffer(scene, mesh=mesh)
    facing = _facing(g)
    band = g["mask"] & (facing < 0.25) & (facing > 0.02)
    inside = g["mask"] & (facing > 0.45) & (facing < 0.6)
    assert band.sum() > 1000
    assert (image[band] < 0.2).mean() > 0.9, "the sphere's outline band lost its ink"
    assert (image[inside] < 0.2).mean() < 0.5, "ink beyond the band"


def test_the_float64_reference_draws_the_same_band(renderer, gl_ctx):
    """renderer.measure.reference.shade_toon with ``edge_band`` matches the toon render on the box within 2 / 255
    (away from the rim, where the slope's estimate differs between 2 x 2 quads and central differences); the
    seed's index (``edge_band=None``) inks the top instead."""
    from hatchgen.presets import load_ramp
    from renderer.measure import reference as ref

    scene = parse_scene({"output": {"size": [256, 256]}, "style": {"shader": "toon", "highlights": False}})
    st, m = scene.style, scene.material
    mesh = box()
    image = renderer.render(scene, mesh=mesh).astype(np.float64) / 255
    g = renderer.gbuffer(scene, mesh=mesh)
    kw = dict(eye=g["eye"], light=g["light"][:3], light_w=g["light"][3],
              material=ref.Material(m.emissive, m.ambient, m.diffuse, m.specular, m.shininess),
              diffuse_ramp=load_ramp("diffuse", width=st.ramp_width, bands=st.diffuse_bands),
              edge_ramp=load_ramp("edge", width=st.ramp_width, threshold=st.edge_threshold))
    args = (g["position"].astype(np.float64), g["normal"].astype(np.float64))
    banded = ref.shade_toon(*args, edge_band=(st.edge_threshold, scene.output.size[1], g["mask"]), **kw)
    seed = ref.shade_toon(*args, **kw)
    inner = g["mask"].copy()
    for axis in (0, 1):
        for step in (-3, 3):
            inner &= np.roll(g["mask"], step, axis)
    top = inner & (g["normal"][..., 1] > 0.99)
    assert top.sum() > 1000
    close = np.abs(image - banded).max(axis=-1) <= 2 / 255
    assert close[inner].mean() > 0.98 and close[top].all()
    assert seed[top].max() < 0.01 and image[top].min() > 0.2
