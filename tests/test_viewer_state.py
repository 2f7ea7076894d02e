"""The viewer's GL-free state machine: keys -> scene changes, drags -> camera/light polar coordinates,
and lazy generation: a style key makes the pipeline generate only the textures that style needs."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from renderer.scene.camera import R_MIN, THETA_MAX, THETA_MIN, orbit_position
from renderer.scene import parse_scene
from renderer.viewer.state import SCENE_R_MAX, ViewerState, help_text

BASE = parse_scene({"output": {"size": [32, 32], "samples": 0}, "camera": {"r": 6.0}})

# written out here, not taken from viewer_state, so a wrong table fails
EXPECTED_STYLE = {
    "b": ("basic", "crosshatch"),
    "t": ("toon", "crosshatch"),
    "p": ("penink", "pencil"),
    "o": ("penink", "crosshatch"),
    "i": ("penink", "comic"),
    "u": ("penink", "bricks"),
    "w": ("wireframe", "crosshatch"),
    "f": ("textured", "crosshatch"),
}


@pytest.mark.parametrize("key", sorted(EXPECTED_STYLE))
def test_style_keys_set_shader_and_atlas(key):
    state, command = ViewerState(BASE).on_key(key)
    assert command is None
    assert (state.scene.style.shader, state.scene.style.atlas) == EXPECTED_STYLE[key]
    assert state.scene.camera == BASE.camera and state.scene.output == BASE.output


def test_uppercase_key_is_the_same_key():
    assert ViewerState(BASE).on_key("T")[0].scene.style.shader == "toon"


@pytest.mark.parametrize("key, dotted, values", [("m", ("style", "mode"), ("array", "seed")),
                                                 ("l", ("style", "lighting"), ("fragment", "vertex"))])
def test_toggles_flip_and_flip_back(key, dotted, values):
    state = ViewerState(BASE)
    seen = []
    for _ in range(3):
        state, command = state.on_key(key)
        assert command is None
        seen.append(getattr(getattr(state.scene, dotted[0]), dotted[1]))
    assert seen == [values[1], values[0], values[1]]


def test_command_keys_and_unknown_keys_change_nothing():
    state = ViewerState(BASE)
    for key, command in (("s", "screenshot"), ("h", "help"), ("escape", "quit"), ("z", None), ("f1", None)):
        new, got = state.on_key(key)
        assert got == command
        assert new is state


def test_left_drag_orbits_camera():
    state = ViewerState(BASE).on_drag("left", 30, -20)  # right and down
    cam = state.scene.camera
    assert cam.phi == pytest.approx(0.0 + 0.3)
    assert cam.theta == pytest.approx(1.2 + 0.2)
    assert cam.r == BASE.camera.r
    assert state.scene.light == BASE.light


def test_left_drag_clamps_theta_and_wraps_phi():
    cam = ViewerState(BASE).on_drag("left", -100, 10_000).scene.camera
    assert cam.theta == THETA_MIN
    assert cam.phi == pytest.approx(2 * math.pi - 1.0)
    assert ViewerState(BASE).on_drag("left", 0, -10_000).scene.camera.theta == THETA_MAX


def test_right_drag_and_wheel_move_r():
    assert ViewerState(BASE).on_drag("right", 0, 100).scene.camera.r == pytest.approx(6.0 - 2.0)
    assert ViewerState(BASE).on_drag("right", 0, -100).scene.camera.r == pytest.approx(8.0)
    assert ViewerState(BASE).on_drag("right", 0, 10_000).scene.camera.r == R_MIN
    assert ViewerState(BASE).on_scroll(1).scene.camera.r == pytest.approx(5.4)
    assert ViewerState(BASE).on_scroll(-1).scene.camera.r == pytest.approx(6.0 / 0.9)


def test_middle_drag_orbits_light_not_camera():
    state = ViewerState(BASE).on_drag("middle", 50, 10)
    li = state.scene.light
    assert (li.theta, li.phi, li.r) == pytest.approx((0.8 - 0.1, 0.5 + 0.5, 10.0))
    assert state.scene.camera == BASE.camera


def test_point_light_by_position_becomes_polar_at_the_same_place():
    scene = BASE.replace(**{"light.position": [3.0, 4.0, -2.0]})
    light = ViewerState(scene).on_drag("middle", 0, 0).scene.light
    assert light.position is None
    np.testing.assert_allclose(orbit_position(light.theta, light.phi, light.r), [3.0, 4.0, -2.0], atol=1e-12)
    moved = ViewerState(scene).on_drag("middle", 20, 0).scene.light
    assert moved.phi == pytest.approx(light.phi + 0.2)


def test_directional_light_stays_directional_and_unit():
    scene = BASE.replace(**{"light.directional": [0.0, 2.0, 0.0]})
    light = ViewerState(scene).on_drag("middle", 0, -50).scene.light
    assert light.directional is not None and light.position is None
    assert np.linalg.norm(light.directional) == pytest.approx(1.0)
    assert math.acos(light.directional[1]) == pytest.approx(0.5)


def test_zoom_out_and_far_lights_stay_within_what_a_scene_accepts():
    assert ViewerState(BASE).on_scroll(-500).scene.camera.r == SCENE_R_MAX
    far = BASE.replace(**{"light.position": [1e6, 1e6, 1e6]})
    assert ViewerState(far).on_drag("middle", 1, 0).scene.light.r == SCENE_R_MAX


def test_unknown_button_changes_nothing():
    state = ViewerState(BASE)
    assert state.on_drag("x1", 10, 10) is state


def test_resize_sets_output_size():
    state = ViewerState(BASE)
    assert state.on_resize(32, 32) is state
    assert state.on_resize(200, 0).scene.output.size == (200, 1)


def test_describe_and_camera_light_report_the_state():
    state = ViewerState(BASE).on_drag("left", 25, 0)
    assert "camera theta=1.2000 phi=0.2500 r=6.0000" in state.describe()
    assert "phi=0.250000" in state.describe(digits=6)
    again = BASE.replace(**state.camera_light())
    assert again.camera == state.scene.camera and again.light == state.scene.light
    assert "left drag" in help_text() and "Esc" in help_text()


events = st.one_of(
    st.tuples(st.sampled_from(["left", "right", "middle"]), st.floats(-5000, 5000), st.floats(-5000, 5000)),
    st.tuples(st.just("wheel"), st.floats(-50, 50), st.just(0.0)),
)


@settings(max_examples=30, deadline=None)
@given(st.lists(events, min_size=1, max_size=12))
def test_any_mouse_sequence_keeps_orbits_in_range(sequence):
    state = ViewerState(BASE)
    for button, a, b in sequence:
        state = state.on_scroll(a) if button == "wheel" else state.on_drag(button, a, b)
    for orbit in (state.scene.camera, state.scene.light):
        assert THETA_MIN <= orbit.theta <= THETA_MAX
        assert 0.0 <= orbit.phi < 2 * math.pi
        assert R_MIN <= abs(orbit.r) <= SCENE_R_MAX
        assert np.isfinite(orbit_position(orbit.theta, orbit.phi, orbit.r)).all()


def test_switching_styles_generates_only_what_each_style_needs(gl_ctx, tmp_path, monkeypatch):
    """Keys through the state, frames through the Renderer, generation seen in hatchgen.presets.GENERATED."""
    from hatchgen import presets
    from renderer.gpu.pipeline import Renderer

    monkeypatch.setenv("HATCHGEN_CACHE", str(tmp_path / "cache"))  # empty cache: every use is a miss
    scene = parse_scene({"output": {"size": [24, 24], "samples": 0}, "style": {"atlas_size": 32}})
    state, _ = ViewerState(scene).on_key("b")
    session_start = len(presets.GENERATED)

    def press(key):
        nonlocal state
        state, _ = state.on_key(key)
        before = len(presets.GENERATED)
        renderer.render(state.scene)
        return [k.rsplit("-", 1)[0] for k in presets.GENERATED[before:]]  # drop the hash

    with Renderer(gl_ctx) as renderer:
        before = len(presets.GENERATED)
        renderer.render(state.scene)
        assert presets.GENERATED[before:] == []                       # basic: no textures
        assert sorted(press("t")) == ["ramp-diffuse", "ramp-edge", "ramp-specular"]
        assert press("w") == []
        assert press("u") == ["atlas-bricks-32"]                      # edge ramp already made for toon
        assert press("p") == []                                       # hand-drawn pencil: read, not generated
        assert press("i") == []                                       # hand-drawn comic
        assert press("o") == ["atlas-crosshatch-32"]
        assert press("u") == []                                       # in the Renderer already
        assert press("f") == []                                       # textured: the bricks strip
        assert press("m") == []                                       # seed mode: the same atlas as a strip
    with Renderer(gl_ctx) as fresh:
        before = len(presets.GENERATED)
        fresh.render(state.scene.replace(**{"style.shader": "penink", "style.atlas": "bricks"}))
        assert presets.GENERATED[before:] == []                       # a new Renderer finds it on disk
    assert not any("stipple" in k for k in presets.GENERATED[session_start:])
