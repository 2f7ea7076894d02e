"""Orbit camera: seed formula, clamping, look_at robust at the poles, finite matrices for extreme r."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hatchgen.errors import InputError
from renderer.scene.camera import (
    R_MAX,
    R_MIN,
    THETA_MAX,
    THETA_MIN,
    clamp_orbit,
    clip_planes,
    look_at,
    orbit_position,
    perspective,
    view_projection,
)


def test_orbit_position_is_the_seed_formula():
    theta, phi, r = 1.2, 0.7, 6.0
    expected = r * np.array([math.sin(theta) * math.cos(phi), math.cos(theta), math.sin(theta) * math.sin(phi)])
    assert orbit_position(theta, phi, r).tolist() == expected.tolist()


def test_clamp_orbit_limits_and_notes():
    theta, phi, r, notes = clamp_orbit(-1.0, 7.0, 0.0)
    assert theta == THETA_MIN and r == R_MIN and phi == pytest.approx(7.0 - 2 * math.pi)
    assert any("camera.r" in n and "clamped" in n for n in notes)
    theta, phi, r, notes = clamp_orbit(4.0, -1e-18, 1e9)
    assert theta == THETA_MAX and 0.0 <= phi < 2 * math.pi and r == R_MAX and len(notes) == 2
    assert clamp_orbit(1.0, 1.0, 5.0)[3] == []
    with pytest.raises(InputError, match="camera.theta"):
        clamp_orbit(float("nan"), 0.0, 1.0)


def _orthonormal_view(view):
    rotation = view[:3, :3]
    return np.allclose(rotation @ rotation.T, np.eye(3), atol=1e-12) and np.isclose(np.linalg.det(rotation), 1.0)


@pytest.mark.parametrize("eye", [[0.0, 5.0, 0.0], [0.0, -5.0, 0.0], [0.0, 1e-3, 0.0], [1e-20, 3.0, 0.0]])
def test_look_at_parallel_to_up(eye):
    """Naive look_at: side = normalize(cross(forward, up)) = 0/0 -> a NaN matrix when looking straight down."""
    forward = -np.asarray(eye) / np.linalg.norm(eye)
    with np.errstate(invalid="ignore"):
        naive_side = np.cross(forward, [0, 1, 0]) / np.linalg.norm(np.cross(forward, [0, 1, 0]))
    assert not np.isfinite(naive_side).all() or np.linalg.norm(np.cross(forward, [0, 1, 0])) < 1e-6
    view = look_at(eye)
    assert np.isfinite(view).all() and _orthonormal_view(view)
    assert np.allclose(view @ [0, 0, 0, 1], [0, 0, -np.linalg.norm(eye), 1])


def test_camera_at_the_poles_after_clamping():
    for theta in (0.0, math.pi):
        t, p, r, _ = clamp_orbit(theta, 0.3, 6.0)
        view = look_at(orbit_position(t, p, r))
        assert np.isfinite(view).all() and _orthonormal_view(view)


@pytest.mark.parametrize("r", [-3.0, 0.0, 1e-9, 1e-3, 1.0, 6.0, 1e4, 1e7, 1e12])
def test_view_projection_finite_and_object_in_depth_range(r):
    """r clamped to [1e-3, 1e7]; near/far bracket the unit sphere; the float32 cast keeps depth usable."""
    matrix, eye, notes = view_projection(1.2, 0.5, r)
    assert np.isfinite(matrix).all()
    clamped = min(max(r, R_MIN), R_MAX)
    assert np.linalg.norm(eye) == pytest.approx(clamped)
    assert (notes != []) == (r != clamped)
    if clamped > 1.5:
        # the centre and the near/far points of the unit sphere project inside the depth range, in float32 too
        towards = eye / np.linalg.norm(eye)
        for point in (np.zeros(3), towards, -towards):
            for m in (matrix, matrix.astype(np.float32)):
                clip = m @ np.append(point, 1.0).astype(m.dtype)
                ndc = clip[:3] / clip[3]
                assert np.isfinite(ndc).all() and -1.0 <= ndc[2] <= 1.0
        # the sphere centre is at the screen centre
        clip = matrix.astype(np.float32) @ np.array([0, 0, 0, 1], dtype=np.float32)
        assert abs(clip[0] / clip[3]) < 1e-3 and abs(clip[1] / clip[3]) < 1e-3


def test_r_1e7_separate_float32_matrices_lose_depth():
    """A shader doing ``proj * (view * p)`` in float32 at r = 1e7 puts a point 0.9 in front of the centre at
    ndc z -0.839 instead of -0.600 (measured); composing P @ V in float64 and casting keeps 1e-4."""
    _, eye, _ = view_projection(1.2, 0.5, 1e7)
    near, far = clip_planes(1e7)
    P, V = perspective(40.0, 1.0, near, far), look_at(eye)
    point = np.append(0.9 * eye / np.linalg.norm(eye), 1.0)
    exact = P @ V @ point
    naive = P.astype(np.float32) @ (V.astype(np.float32) @ point.astype(np.float32))
    good = (P @ V).astype(np.float32) @ point.astype(np.float32)
    depth = exact[2] / exact[3]
    assert abs(naive[2] / naive[3] - depth) > 0.05
    assert abs(good[2] / good[3] - depth) < 1e-4


def test_clip_planes():
    assert clip_planes(6.0) == (4.5, 7.5)
    near, far = clip_planes(1e7)
    assert far / near < 1.0 + 1e-6
    with pytest.raises(InputError):
        clip_planes(0.0)


def test_perspective_validates():
    for args in [(0.0, 1.0, 1.0, 2.0), (180.0, 1.0, 1.0, 2.0), (40.0, 0.0, 1.0, 2.0), (40.0, 1.0, 0.0, 2.0),
                 (40.0, 1.0, 2.0, 2.0), (40.0, 1.0, 1.0, float("inf"))]:
        with pytest.raises(InputError, match="perspective"):
            perspective(*args)


@settings(max_examples=40, deadline=None)
@given(
    theta=st.floats(-10, 10),
    phi=st.floats(-100, 100),
    r=st.floats(-1e8, 1e8),
)
def test_property_finite_and_deterministic(theta, phi, r):
    a, eye, _ = view_projection(theta, phi, r)
    b, _, _ = view_projection(theta, phi, r)
    assert np.isfinite(a).all() and np.array_equal(a, b)
    t, p, rr, _ = clamp_orbit(theta, phi, r)
    assert THETA_MIN <= t <= THETA_MAX and 0.0 <= p < 2 * math.pi and R_MIN <= rr <= R_MAX
