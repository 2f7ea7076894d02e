"""Float64 reference shading: the singular points of issue 6 and property tests over valid ranges."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hatchgen.errors import InputError
from renderer.scene.camera import orbit_position
from renderer.measure.reference import (
    Material,
    lighting,
    penink_band_margin,
    penink_intensity,
    penink_tone_position,
    penink_tones,
    ramp_lookup,
    seed_band_margin,
    seed_strip_u,
    seed_tile,
    shade_basic,
    shade_toon,
    shading_vectors,
    specular_term,
)

UP = np.array([0.0, 0.0, 1.0])


def _naive_h(l_vec, v_vec):
    with np.errstate(invalid="ignore", divide="ignore"):
        s = l_vec + v_vec
        return s / np.linalg.norm(s, axis=-1, keepdims=True)


def test_light_opposite_viewer_no_nan_spec_zero():
    """L + V = 0: naive normalize(L + V) is 0/0 = NaN (and pow(NaN, s) makes the pixel NaN)."""
    position = np.zeros(3)
    eye, light = np.array([0.0, 0.3, 5.0]), np.array([0.0, -0.3, -5.0])
    assert np.isnan(_naive_h(-position + light, eye - position)).all()
    vec = shading_vectors(position, UP, eye=eye, light=light)
    assert np.isfinite(vec["H"]).all()
    spec = specular_term(vec["n_dot_l"], vec["n_dot_h"], shininess=32.0)
    assert spec == 0.0
    color = shade_basic(position, UP, eye=eye, light=light)
    assert np.isfinite(color).all()


def test_specular_continuous_as_light_passes_opposite_viewer():
    """Sweep the light through the antipode of the eye: specular stays 0 on the whole sweep (no jump)."""
    position = np.zeros((1, 3))
    eye = np.array([0.0, 0.0, 5.0])
    angles = np.linspace(-1e-3, 1e-3, 2001)
    specs = []
    for a in angles:
        light = 5.0 * np.array([np.sin(a), 0.0, -np.cos(a)])
        vec = shading_vectors(position, UP, eye=eye, light=light)
        specs.append(float(specular_term(vec["n_dot_l"], vec["n_dot_h"], shininess=8.0)[0]))
    assert np.all(np.array(specs) == 0.0)


def test_light_and_eye_at_the_surface_point():
    """|L| = 0 or |V| = 0: naive normalize(0) is NaN; the guards fall back to N (head-on)."""
    position = np.array([0.3, 0.2, 0.1])
    vec = shading_vectors(position, UP, eye=[0.0, 0.0, 5.0], light=position)
    assert vec["L"].tolist() == UP.tolist() and vec["n_dot_l"] == 1.0
    vec = shading_vectors(position, UP, eye=position, light=[0.0, 0.0, 5.0])
    assert vec["V"].tolist() == UP.tolist()
    both = shade_basic(position, UP, eye=position, light=position, material=Material(shininess=0.0))
    assert np.isfinite(both).all()
    assert both.tolist() == [1.0, 1.0, 1.0]


def test_directional_light():
    """w = 0: L is the direction itself, the same at every point (naive: lightPos - P gives a point light)."""
    positions = np.array([[0.0, 0.0, 0.0], [100.0, 0.0, 0.0]])
    vec = shading_vectors(positions, np.tile(UP, (2, 1)), eye=[0, 0, 5], light=[0.0, 0.0, 2.0], light_w=0.0)
    assert np.allclose(vec["L"], UP)
    with pytest.raises(InputError, match="direction"):
        shading_vectors(positions, np.tile(UP, (2, 1)), eye=[0, 0, 5], light=[0.0, 0.0, 0.0], light_w=0.0)


def test_light_inside_the_object():
    """A point light at the centre of a sphere seen from outside: N·L < 0 everywhere visible -> only ambient,
    no specular (naive code without the facing factor lights the back through the object)."""
    from renderer.meshes.primitives import sphere

    mesh = sphere(16)
    eye = np.array([0.0, 0.0, 5.0])
    visible = mesh.positions @ eye > 2.5  # the front cap (N·V > 0 needs p_z > 0.2)
    pos, nor = mesh.positions[visible], mesh.normals[visible]
    color = shade_basic(pos, nor, eye=eye, light=[0.0, 0.0, 0.0], material=Material())
    assert np.allclose(color, 0.1)
    vec = shading_vectors(pos, nor, eye=eye, light=[0.0, 0.0, 0.0])
    naive = np.maximum(np.einsum("ij,ij->i", nor, vec["H"]), 0.0) ** 32
    assert naive.max() > 0.0  # what the naive specular (no facing) would add


def test_shininess_zero_and_huge_and_nh_extremes():
    """pow(0, 0): GLSL leaves it undefined (NaN or 1 by driver); shininess <= 0 takes the branch that is 1.
    shininess 1e4: pow(N·H, 1e4) underflows to 0 off the peak and is exactly 1 at N·H = 1."""
    n_dot_l = np.array([0.5, 0.5, 0.5, -0.5])
    n_dot_h = np.array([0.0, 1.0, 0.999, 1.0])
    assert specular_term(n_dot_l, n_dot_h, shininess=0.0).tolist() == [1.0, 1.0, 1.0, 0.0]
    huge = specular_term(n_dot_l, n_dot_h, shininess=1e4)
    assert huge[0] == 0.0 and huge[1] == 1.0 and 0.0 <= huge[2] < 1e-4 and huge[3] == 0.0
    assert np.isfinite(huge).all()
    negative = specular_term(np.array([0.5]), np.array([-0.3]), shininess=2.5)
    assert negative.tolist() == [0.0]  # naive pow(-0.3, 2.5) is NaN


def test_zero_and_nan_normals_fall_back():
    """Zero or NaN G-buffer normal: naive normalize gives NaN; fallback is the face normal (or the view)."""
    positions = np.zeros((3, 3))
    normals = np.array([[0.0, 0.0, 0.0], [np.nan, 0.0, 0.0], [0.0, 0.0, 1e-13]])
    color = shade_basic(positions, normals, eye=[0, 0, 5], light=[0, 0, 5], face_normal=np.tile(UP, (3, 1)))
    assert np.isfinite(color).all() and np.allclose(color, 1.0)
    no_face = shade_basic(positions, normals, eye=[0, 0, 5], light=[0, 0, 5])
    assert np.isfinite(no_face).all()


def test_two_sided_lighting_flips_normal():
    back = shading_vectors(np.zeros(3), -UP, eye=[0, 0, 5], light=[0, 0, 5])
    assert back["N"].tolist() == UP.tolist() and back["n_dot_l"] == 1.0


def test_lighting_and_penink_positions():
    assert lighting(np.array([-1.0, 0.5, 1.0]), light_color=(0.5, 1.0, 1.5)).tolist() == [0.0, 0.5, 1.0]
    p = penink_tone_position(np.array([0.0, 1.0, 0.5]), np.array([0.0, 0.0, 0.2]), tones=5, highlights=True)
    assert np.allclose(p, [4.0, 0.0, 1.0])  # smoothstep(0.1, 0.3, 0.2) = 0.5 halves p
    lo, hi, w = penink_tones(np.array([2.5, 3.999999]), tones=5, blend=False)
    assert lo.tolist() == [3, 4] and w.tolist() == [0.0, 0.0]
    intensity = penink_intensity(np.array([0.0, 4.0, 1.5]), np.array([1.0, 0.8, 0.6, 0.4, 0.2]))
    assert np.allclose(intensity, [1.0, 0.2, 0.7])
    # round(p) flips at half-integers (GLSL floor(p + 0.5)): the margin tells a GL comparison where
    assert penink_tones(np.array([1.5 - 1e-9, 1.5]), tones=5, blend=False)[0].tolist() == [1, 2]
    assert penink_band_margin(np.array([1.5 - 1e-9, 1.5]), blend=False).max() < 1e-8


def test_seed_tiles_on_thresholds():
    """Lighting exactly 0.2, 0.4, 0.6 belongs to the lighter band (GLSL: `< 0.2` picks the darkest);
    the margin is 0 there, so a GL comparison knows to exclude those pixels."""
    light_level = np.array([0.19999999, 0.2, 0.4, 0.6, 0.59999999])
    assert seed_tile(light_level, np.zeros(5)).tolist() == [4, 3, 2, 1, 2]
    assert seed_tile(np.array([0.0, 0.0]), np.array([0.2, 0.2000001])).tolist() == [4, 0]
    assert seed_band_margin(light_level, np.zeros(5)).max() < 1e-7
    assert np.allclose(seed_strip_u(np.array([0.0, 1.0]), np.array([4, 0])), [0.8, 0.2])


def test_ramp_lookup_nearest_clamped():
    ramp = np.arange(4, dtype=np.uint8) * 85
    values = ramp_lookup(ramp, np.array([-1.0, 0.0, 0.2499, 0.25, 0.99, 1.0, 5.0, np.nan]))
    assert (values * 255).round().tolist() == [0, 0, 0, 85, 255, 255, 255, 0]


def test_toon_three_bands_and_edge():
    diffuse = np.array([60, 60, 150, 150, 255, 255], dtype=np.uint8)
    positions = np.zeros((50, 3))
    angles = np.linspace(0, np.pi / 2 - 1e-3, 50)
    normals = np.stack([np.sin(angles), np.zeros(50), np.cos(angles)], 1)
    out = shade_toon(positions, normals, eye=[0, 0, 5], light=[0, 0, 5], diffuse_ramp=diffuse,
                     material=Material(diffuse=(1, 1, 1)))
    assert len(np.unique(out[:, 0])) == 3
    edge = np.array([0, 255], dtype=np.uint8)
    outlined = shade_toon(positions, normals, eye=[0, 0, 5], light=[0, 0, 5], diffuse_ramp=diffuse,
                          edge_ramp=edge)
    assert outlined[-1].tolist() == [0.0, 0.0, 0.0] and outlined[0, 0] > 0


light_angles = st.tuples(st.floats(0.0, np.pi), st.floats(0.0, 2 * np.pi), st.floats(1e-3, 1e4))
rgb = st.tuples(*(st.floats(0.0, 1.0),) * 3)


@settings(max_examples=40, deadline=None)
@given(
    light=light_angles,
    camera=light_angles,
    ke=rgb, ka=rgb, kd=rgb, ks=rgb,
    shininess=st.one_of(st.just(0.0), st.floats(0.0, 1e4)),
    directional=st.booleans(),
    seed=st.integers(0, 2**16),
)
def test_property_reference_finite_in_range_deterministic(light, camera, ke, ka, kd, ks, shininess, directional, seed):
    rng = np.random.default_rng(seed)
    positions = rng.uniform(-1, 1, (64, 3))
    normals = rng.normal(size=(64, 3))
    normals[:4] = 0.0  # include zero normals
    material = Material(ke, ka, kd, ks, shininess)
    kwargs = dict(eye=orbit_position(*camera), light=orbit_position(*light), light_w=0.0 if directional else 1.0,
                  material=material)
    first = shade_basic(positions, normals, **kwargs)
    second = shade_basic(positions, normals, **kwargs)
    assert np.isfinite(first).all() and first.min() >= 0.0 and first.max() <= 1.0
    assert np.array_equal(first, second)
    ramp = np.linspace(0, 255, 7).astype(np.uint8)
    toon = shade_toon(positions, normals, diffuse_ramp=ramp, specular_ramp=ramp, edge_ramp=ramp, **kwargs)
    assert np.isfinite(toon).all() and 0.0 <= toon.min() and toon.max() <= 1.0
    vec = shading_vectors(positions, normals, eye=kwargs["eye"], light=kwargs["light"], light_w=kwargs["light_w"])
    spec = specular_term(vec["n_dot_l"], vec["n_dot_h"], shininess=shininess)
    p = penink_tone_position(lighting(vec["n_dot_l"]), spec, tones=5)
    assert np.isfinite(p).all() and p.min() >= 0.0 and p.max() <= 4.0
    assert set(np.unique(seed_tile(lighting(vec["n_dot_l"]), spec))) <= {0, 1, 2, 3, 4}
