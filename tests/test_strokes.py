"""Stroke primitives and rasterization: outlines, toroidal wrap, nesting, anti-aliasing."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hatchgen.strokes import DOT, LINE, Raster, Strokes, concat, downsample, outlines, render
from hatchgen.styles import line_strokes, make_strokes


def _shifted(s: Strokes, dx: float, dy: float) -> Strokes:
    return Strokes(points=s.points + np.array([dx, dy]), widths=s.widths, kind=s.kind)


def test_outline_of_horizontal_line():
    s = Strokes(points=[[[0.25, 0.5], [0.75, 0.5]]], widths=[[0.1, 0.1]], kind=[LINE])
    poly = outlines(s, 100)
    assert poly.shape == (1, 4, 2)
    assert np.allclose(poly[0, :, 1], [55, 55, 45, 45])
    assert np.allclose(poly[0, :, 0], [25, 75, 75, 25])


def test_outline_clamps_width_to_min_width():
    s = Strokes(points=[[[0.25, 0.5], [0.75, 0.5]]], widths=[[0.001, 0.001]], kind=[LINE])
    poly = outlines(s, 64, min_width=1.0)
    assert np.allclose(np.ptp(poly[0, :, 1]), 1.0)


def test_dot_outline_is_a_circle_of_the_diameter():
    s = Strokes(points=[[[0.5, 0.5]] * 3], widths=[[0.2] * 3], kind=[DOT])
    poly = outlines(s, 100)
    r = np.linalg.norm(poly[0] - 50, axis=1)
    assert poly.shape == (1, 6, 2) and np.allclose(r, 10)


@pytest.mark.parametrize("supersample", [1, 2, 3])
def test_wrap_is_seamless_shifting_by_half_a_tile_rolls_the_image(supersample):
    s = make_strokes("crosshatch", seed=3)[:600]
    a = render(s, 64, supersample=supersample)
    b = render(_shifted(s, 0.5, 0.5), 64, supersample=supersample)
    diff = np.abs(a.astype(int) - np.roll(b, (-32, -32), axis=(0, 1)))
    assert diff.max() <= 3  # fixed-point rounding only; a seam or clipping error gives ~100+


def test_wrap_copies_cover_strokes_far_outside_the_tile():
    s = make_strokes("stipple", seed=0)[:300]
    a = render(s, 32)
    b = render(_shifted(s, -3.0, 7.0), 32)
    assert np.abs(a.astype(int) - b).max() <= 2


def test_adding_strokes_never_lightens_a_pixel():
    s = make_strokes("bricks", seed=1)
    r = Raster(s, 64, supersample=2)
    canvas = r.blank()
    prev = canvas.copy()
    for a, b in [(0, 50), (50, 400), (400, 1500)]:
        r.draw(canvas, a, b)
        assert (canvas <= prev).all() and (canvas < prev).any()
        prev = canvas.copy()


def test_render_is_deterministic_and_supersampling_keeps_darkness():
    s = make_strokes("crosshatch", seed=0)[:400]
    a1, a2 = render(s, 128, supersample=2), render(s, 128, supersample=2)
    assert a1.tobytes() == a2.tobytes()
    d2 = 1 - a1.mean() / 255
    d4 = 1 - render(s, 128, supersample=4).mean() / 255
    assert 0.1 < d2 < 0.9 and abs(d2 - d4) < 0.05


@pytest.mark.parametrize("width", [1.0, 1.5, 3.0])
@pytest.mark.parametrize("supersample", [2, 4])
def test_line_ink_matches_its_width(width, supersample):
    """OpenCV's fill inflates polygons by ~1.4 px; Raster compensates (K >= 2)."""
    inks = []
    for off in np.linspace(0, 1, 5):
        s = line_strokes([[0.5, 0.5 + off / 64]], [[0.9995, 0.03]], [0.8], [width / 64], taper=0.0)
        a = render(s, 64, supersample=supersample, min_width=0.1)
        inks.append((255 - a.astype(float)).sum() / 255 / (0.8 * 64))
    assert abs(np.mean(inks) - width) < 0.25 * width


def test_downsample_is_an_area_average():
    rng = np.random.default_rng(0)
    c = rng.integers(0, 256, (64, 64)).astype(np.uint8)
    d = downsample(c, 16)
    ref = c.reshape(16, 4, 16, 4).astype(float).mean(axis=(1, 3))
    assert d.shape == (16, 16) and np.abs(d - ref).max() <= 0.5 + 1e-9


def test_concat_and_slice_keep_order():
    a = line_strokes([[0.1, 0.1]], [[1.0, 0.0]], [0.1], [0.01])
    b = line_strokes([[0.9, 0.9]], [[0.0, 1.0]], [0.2], [0.02])
    c = concat([a, b, a])
    assert len(c) == 3 and np.allclose(c[1].points, b.points)
    assert np.allclose(c.nominal_area(), [0.001, 0.004, 0.001], rtol=0.15)


def test_strokes_rejects_inconsistent_shapes():
    with pytest.raises(ValueError):
        Strokes(points=np.zeros((2, 3, 2)), widths=np.zeros((2, 4)), kind=np.zeros(2))


@settings(max_examples=30, deadline=None)
@given(x=st.floats(-2, 2), y=st.floats(-2, 2), angle=st.floats(0, 2 * np.pi), length=st.floats(0.01, 0.6),
       width=st.floats(0.0, 0.05), side=st.sampled_from([16, 32, 64]))
def test_single_line_renders_finite_in_range_and_wraps(x, y, angle, length, width, side):
    s = line_strokes([[x, y]], [[np.cos(angle), np.sin(angle)]], [length], [width])
    a = render(s, side)
    assert a.dtype == np.uint8 and a.min() < 255  # at least one texel inked (min width 1 texel)
    b = render(_shifted(s, 1.0, -1.0), side)
    assert np.abs(a.astype(int) - b).max() <= 2
