"""Styles: ordered, deterministic stroke lists with the structure each style promises."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hatchgen.strokes import DOT, LINE
from hatchgen.styles import STYLE_NAMES, lattice_rank, make_strokes, schedule
from hatchgen.styles import bricks, crosshatch, stipple


@pytest.mark.parametrize("style", STYLE_NAMES)
def test_same_seed_same_strokes_other_seed_other_strokes(style):
    a, b, c = make_strokes(style, seed=5), make_strokes(style, seed=5), make_strokes(style, seed=6)
    assert a.points.tobytes() == b.points.tobytes() and a.widths.tobytes() == b.widths.tobytes()
    assert a.points.shape != c.points.shape or not np.array_equal(a.points, c.points)


@pytest.mark.parametrize("style", STYLE_NAMES)
def test_strokes_are_finite_with_positive_area_and_enough_ink(style):
    s = make_strokes(style, seed=0)
    assert np.isfinite(s.points).all() and np.isfinite(s.widths).all()
    assert (s.widths > 0).all() and (s.nominal_area() > 0).all()
    assert s.nominal_area().sum() > 0.8  # can reach dark tones without a wash


def test_unknown_style_is_rejected():
    with pytest.raises(ValueError):
        make_strokes("watercolor")


def _direction(s):
    d = s.points[:, -1] - s.points[:, 0]
    return np.degrees(np.arctan2(d[:, 1], d[:, 0])) % 180


def test_crosshatch_starts_with_one_direction_and_adds_others():
    s = make_strokes("crosshatch", seed=0)
    ang = _direction(s)
    first = ang[:400]
    assert np.all(np.abs(first - 135) < 8)  # "/" in y-down image coordinates
    later = ang[2500:]
    groups = [np.mean(np.abs(later - a) < 8) for a in (135, 45, 0, 90)]
    assert all(g > 0.05 for g in groups[:2]) and (groups[2] + groups[3]) > 0.05


def test_crosshatch_family_lines_are_evenly_spaced_prefixes():
    f = crosshatch.family(np.random.default_rng(0), (0, 1), bits=4)
    y = (f.points[:, :, 1].mean(axis=1)) % 1.0
    # the first lines drawn are far apart: the first 1/4 of strokes use 4 of 16 lines
    first = np.unique(np.round(y[: len(f) // 4] * 16) % 16)
    assert len(first) <= 6


def test_stipple_first_stage_is_a_poisson_disk_set():
    def min_dist(p):
        d = np.abs(p[:, None] - p[None]); d = np.minimum(d, 1 - d)
        return (np.sqrt((d ** 2).sum(-1)) + np.eye(len(p)) * 9).min()

    p1 = stipple.poisson_progressive(np.random.default_rng(1), [0.1])
    p = stipple.poisson_progressive(np.random.default_rng(1), [0.1, 0.05])
    assert len(p1) >= 40 and np.array_equal(p[: len(p1)], p1)  # the later stage only adds dots
    assert min_dist(p1) >= 0.1 and min_dist(p) >= 0.05 and len(p) > 2.5 * len(p1)
    s = make_strokes("stipple", seed=0)
    assert (s.kind == DOT).all()


def test_bricks_start_with_outlines_then_hatching():
    s = make_strokes("bricks", seed=0)
    assert (s.kind == LINE).all()
    ang = _direction(s)
    n_out = 4 * bricks.ROWS * bricks.PER_ROW
    first = ang[: n_out // 2]
    assert np.all((np.minimum(first, 180 - first) < 10))  # bed lines are horizontal
    w = s.widths.max(axis=1)
    assert np.all(w[:n_out] > bricks.OUTLINE_WIDTH * 0.8)
    assert np.median(w[n_out:n_out + 300]) < bricks.OUTLINE_WIDTH


@settings(max_examples=30, deadline=None)
@given(bits=st.integers(1, 10))
def test_lattice_rank_is_a_permutation_with_even_prefixes(bits):
    n = 1 << bits
    rank = lattice_rank(np.arange(n), bits)
    assert sorted(rank.tolist()) == list(range(n))
    order = np.argsort(rank)
    for k in range(1, bits + 1):
        first = np.sort(order[: 1 << k])
        assert np.all(np.diff(first) == n >> k)  # 2**k lines drawn: exactly evenly spaced


def test_schedule_runs_pools_in_turn_then_interleaves():
    a = crosshatch.family(np.random.default_rng(0), (0, 1), bits=3)
    b = crosshatch.family(np.random.default_rng(1), (1, 0), bits=3)
    s = schedule([a, b], [0.01, 0.01])
    ang = _direction(s)
    n_a = int(np.searchsorted(np.cumsum(a.nominal_area()), 0.01, side="right"))
    assert np.all(np.minimum(ang[:n_a], 180 - ang[:n_a]) < 8)
    assert len(s) == len(a) + len(b)
