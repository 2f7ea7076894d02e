"""Issue 6 case 11: hypothesis over light, camera and material in their valid scene ranges, on GL.

Each example renders a 32 px sphere (basic Phong, and pen-and-ink array mode on a flat-tone atlas) and checks:
G-buffer finite, frame in [0, 1] (uint8), no NaN-coloured pixel (check_frame), equal to the float64
reference on GL's own G-buffer within the stated tolerance, and byte-identical when rendered twice.

Tolerance, basic: 2/255 + 5e-7 · shininess · specTerm. The second term is the float32 error of N·H
(about 4 ulp = 5e-7) amplified by d/dx x^s = s·x^(s-1): at shininess 1e5 a highlight pixel may move by
0.05 · specTerm. Pen-and-ink: 2/255 (the tone position comes from lighting, whose float32 error is ~1e-7).
"""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from renderer.measure import reference as ref
from test_hardcases_gl import COLOUR_TOL, Checked, flat_tone_atlas, reference_vectors, scene


@pytest.fixture(scope="module")
def gl(gl_session):
    from renderer.gpu.pipeline import Renderer

    with Renderer(gl_session) as r:
        yield Checked(r)


angle = st.floats(-10.0, 10.0)
radius = st.one_of(st.floats(1.3, 30.0), st.floats(-1e6, 1e6))
rgb = st.lists(st.floats(0.0, 1.0), min_size=3, max_size=3)
light = st.one_of(
    st.fixed_dictionaries({"light.theta": angle, "light.phi": angle, "light.r": radius}),
    st.fixed_dictionaries({"light.directional": st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3)
                           .filter(lambda v: sum(x * x for x in v) > 1e-6)}),
    st.fixed_dictionaries({"light.position": st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3)}),
)
camera = st.fixed_dictionaries({"camera.theta": angle, "camera.phi": angle,
                                "camera.r": st.one_of(st.floats(1.3, 12.0), st.floats(-1e6, 1e6))})
material = st.fixed_dictionaries({
    "material.emissive": rgb, "material.ambient": rgb, "material.diffuse": rgb, "material.specular": rgb,
    "material.shininess": st.one_of(st.just(0.0), st.floats(0.0, 200.0), st.floats(0.0, 1e5)),
    "light.color": st.lists(st.floats(0.0, 2.0), min_size=3, max_size=3),
})
SETTINGS = dict(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


@settings(**SETTINGS)
@given(light=light, camera=camera, material=material)
def test_property_basic_matches_reference_finite_deterministic(gl, gl_ctx, light, camera, material):
    s = scene(**{"output.size": [32, 32], **light, **camera, **material})
    image, g, want = gl.frame(s)  # finite G-buffer, no NaN-coloured pixel, background elsewhere
    again = gl.r.render(s)
    assert np.array_equal(image, again)
    mask = g["mask"]
    if not mask.any():  # r large: the sphere is below a pixel; nothing to compare (check_frame saw the background)
        return
    vec = reference_vectors(s, g)
    spec = ref.specular_term(vec["n_dot_l"], vec["n_dot_h"], shininess=s.material.shininess)
    tol = COLOUR_TOL + 5e-7 * s.material.shininess * spec
    diff = np.abs(image / 255.0 - want).max(axis=-1)
    assert (diff[mask] <= tol[mask]).all(), float((diff - tol)[mask].max())
    assert np.abs(ref.lighting(vec["n_dot_l"], light_color=s.light.color) - g["lighting"])[mask].max() <= 1e-5


GREYS = (255, 190, 125, 60, 0)


@settings(**SETTINGS)
@given(light=light, camera=camera, shininess=st.floats(0.0, 1e4), blend=st.booleans(), highlights=st.booleans())
def test_property_penink_tone_matches_reference(gl, gl_ctx, light, camera, shininess, blend, highlights):
    atlas = flat_tone_atlas(GREYS)
    s = scene(**{"output.size": [32, 32], "style.shader": "penink", "style.silhouettes": False,
                 "style.blend": blend, "style.highlights": highlights, "material.shininess": shininess,
                 **light, **camera})
    image, g, _ = gl.frame(s, atlas=atlas)
    assert np.array_equal(image, gl.r.render(s, atlas=atlas))
    vec = reference_vectors(s, g)
    spec = ref.specular_term(vec["n_dot_l"], vec["n_dot_h"], shininess=shininess)
    p = ref.penink_tone_position(ref.lighting(vec["n_dot_l"]), spec, tones=5, highlights=highlights)
    want = ref.penink_intensity(p, np.array(GREYS) / 255.0, blend=blend)
    sure = g["mask"]
    if not blend:
        sure = sure & (ref.penink_band_margin(p, blend=False) > 1e-5 * 4)
    if highlights:  # smoothstep(0.1, 0.3, spec): spec's float32 error x shininess moves p near a highlight
        sure = sure & ((spec < 0.05) | (spec > 0.35) | (shininess < 200))
    diff = np.abs(image[..., 0] / 255.0 - want)[sure]
    assert diff.size == 0 or diff.max() <= COLOUR_TOL, float(diff.max())
