"""Tone-curve math on synthetic arrays with known answers (no GL)."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from renderer.measure import tonecurve as tc


def ramp(h=48, w=96):
    return np.tile(np.linspace(0.0, 1.0, w), (h, 1))


def test_monotone_ramp_gives_spearman_one_and_no_reversal():
    x = ramp()
    s = tc.tone_curve(x, 0.1 + 0.8 * x, np.ones_like(x, bool), window=5, bins=16, min_count=1)
    assert s["spearman"] == pytest.approx(1.0)
    assert s["reversal"] == 0.0 and s["reversal_from"] is None
    assert s["monotone"] is True
    kept = [v for v in s["curve"] if not math.isnan(v)]
    assert s["tonal_range"] == pytest.approx(max(kept) - min(kept))


def test_decreasing_ramp_is_not_monotone():
    x = ramp()
    s = tc.tone_curve(x, 1.0 - x, np.ones_like(x, bool), window=1, bins=16, min_count=1)
    assert s["spearman"] == pytest.approx(-1.0)
    assert s["monotone"] is False


def test_planted_reversal_of_005_is_detected_with_its_position():
    x = np.tile(np.linspace(0.0, 0.999, 200), (10, 1))
    step = np.floor(x * 20)
    b = 0.04 * step
    b[step == 12] = 0.04 * 11 - 0.05  # bin 12 sits 0.05 below bin 11
    s = tc.tone_curve(x, b, np.ones_like(x, bool), window=1, bins=20, min_count=1)
    assert s["reversal"] == pytest.approx(0.05, abs=1e-9)
    assert s["reversal_from"] == pytest.approx(11.5 / 20) and s["reversal_to"] == pytest.approx(12.5 / 20)
    assert s["spearman"] > 0.95  # the rank order is nearly intact: only the reversal bound catches it
    assert s["monotone"] is False


def test_reversal_below_bound_passes():
    x = np.tile(np.linspace(0.0, 0.999, 200), (10, 1))
    step = np.floor(x * 20)
    b = 0.04 * step
    b[step == 12] = 0.04 * 11 - 0.02
    s = tc.tone_curve(x, b, np.ones_like(x, bool), window=1, bins=20, min_count=1)
    assert s["reversal"] == pytest.approx(0.02, abs=1e-9) and s["monotone"] is True


def test_window_average_turns_a_stroke_pattern_into_its_duty_cycle():
    # vertical ink stripes with period 8 px; ink width k px -> brightness 1 - k/8
    h, w = 32, 64
    image = np.ones((h, w))
    image[:, (np.arange(w) % 8) < 3] = 0.0
    mask = np.ones((h, w), bool)
    avg, cov = tc.box_average(image, mask, window=9)
    inner = cov >= 1.0
    # a 9-px box holds 9 columns: one full period plus one extra column (ink or paper)
    assert set(np.unique(np.round(avg[inner] * 9)).tolist()) <= {5.0, 6.0}
    raw = tc.tone_curve(np.full((h, w), 0.5), image, mask, window=1, bins=4, min_count=1)
    assert raw["curve"][2] == pytest.approx(5 / 8)


def test_box_average_matches_brute_force_and_ignores_masked_pixels():
    rng = np.random.default_rng(3)
    values = rng.random((13, 17))
    mask = rng.random((13, 17)) > 0.3
    avg, cov = tc.box_average(values, mask, window=5)
    for y, x in [(0, 0), (6, 8), (12, 16), (3, 14)]:
        ys, xs = slice(max(y - 2, 0), y + 3), slice(max(x - 2, 0), x + 3)
        m = mask[ys, xs]
        assert cov[y, x] == pytest.approx(m.sum() / 25)
        assert avg[y, x] == pytest.approx(values[ys, xs][m].mean() if m.any() else 0.0)
    values2 = values.copy()
    values2[~mask] = 99.0  # masked-out pixels must not matter
    assert np.allclose(tc.box_average(values2, mask, window=5)[0], avg)


def test_pixels_whose_window_leaves_the_object_are_not_used():
    x = ramp(40, 40)
    mask = np.zeros_like(x, bool)
    mask[10:30, 10:30] = True
    s = tc.tone_curve(x, x, mask, window=5, bins=8, min_count=1)
    assert s["pixels"] == 16 * 16


def test_box_average_rejects_even_window():
    with pytest.raises(ValueError, match="odd"):
        tc.box_average(np.zeros((4, 4)), np.ones((4, 4), bool), window=4)


def test_flat_curve_is_not_monotone():
    x = ramp()
    s = tc.tone_curve(x, np.full_like(x, 0.5), np.ones_like(x, bool), window=1, bins=8, min_count=1)
    assert math.isnan(s["spearman"]) and s["monotone"] is False and s["tonal_range"] == 0.0


def test_sparse_bins_are_left_out():
    x = ramp(4, 100)
    x[:, :50] = 0.05  # everything below 0.5 piles into one bin
    s = tc.tone_curve(x, x, np.ones_like(x, bool), window=1, bins=10, min_count=5)
    assert math.isnan(s["curve"][2]) and s["counts"][0] == 200


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(0, 1, allow_nan=False), min_size=1, max_size=30))
def test_largest_reversal_equals_brute_force(values):
    drop, i, j = tc.largest_reversal(values)
    brute = max([values[a] - values[b] for a in range(len(values)) for b in range(a + 1, len(values))] + [0.0])
    assert drop == pytest.approx(brute, abs=1e-9)
    if drop > 0:
        assert i < j and values[i] - values[j] == pytest.approx(drop, abs=1e-9)


@settings(max_examples=25, deadline=None)
@given(st.lists(st.floats(0, 1, allow_nan=False), min_size=4, max_size=12, unique=True)
       .filter(lambda v: np.diff(sorted(v)).min() > 1e-9))  # 1-ulp neighbours tie after bin means
def test_sorted_curve_is_monotone(values):
    values = sorted(values)
    x = np.tile(np.linspace(0, 0.999, 12 * len(values)), (3, 1))
    b = np.asarray(values)[np.floor(x * len(values)).astype(int)]
    s = tc.tone_curve(x, b, np.ones_like(x, bool), window=1, bins=len(values), min_count=1)
    assert s["reversal"] == 0.0 and s["spearman"] == pytest.approx(1.0)


def test_stroke_period_and_window_from_texel_density():
    tile = np.full((64, 64), 255, np.uint8)
    tile[:, (np.arange(64) % 16) < 2] = 0
    assert tc.stroke_period(tile) == 16.0
    assert math.isnan(tc.stroke_period(np.full((8, 8), 200, np.uint8)))
    v, u = np.mgrid[0:256, 0:256] / 256.0  # 1 texel of a 64-tile per 4 px: period 16 texels = 64 px
    uv = np.dstack([u, v])
    mask = np.ones((256, 256), bool)
    assert tc.texels_per_pixel(uv, mask, size=64) == pytest.approx(0.25)
    assert tc.stroke_window(tile[None], [0.2], uv, mask, lo=3, hi=99) == 65
    assert tc.stroke_window(tile[None], [0.2], uv, mask, lo=3) == 15  # clamped to 256 // 16, made odd
    assert tc.stroke_window(tile[None], [0.2], uv * 8, mask, lo=9) == 9  # 8 px period -> lower clamp


def test_texels_per_pixel_skips_uv_seams():
    v, u = np.mgrid[0:32, 0:32] / 32.0
    u = (u * 2) % 1.0  # a seam in the middle
    assert tc.texels_per_pixel(np.dstack([u, v]), np.ones((32, 32), bool), size=32) == pytest.approx(np.sqrt(2))


def test_curve_json_is_plain_and_rounded():
    out = tc.curve_json({"a": np.float32(0.1234567), "b": [np.nan, np.int64(3)], "c": np.bool_(True)})
    assert out == {"a": 0.123457, "b": [None, 3], "c": True}
