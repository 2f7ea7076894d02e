"""hatchgen.threshold: per-level calibration of threshold textures against the atlas's darkness."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hatchgen.threshold import target_curve, threshold_darkness, threshold_level, threshold_levels


def _positions(tones):
    return np.arange(2 * tones - 1) / (2 * (tones - 1))      # the tones and their midpoints


def _errors(atlas, levels, model):
    pos = _positions(atlas.tones)
    out = []
    for tiles, level in zip(atlas.levels, levels):
        xs, ys = target_curve(tiles)
        out.append(np.abs(threshold_darkness(level, pos, model=model) - np.interp(pos, xs, ys)).max())
    return np.array(out)


@pytest.mark.parametrize("name", ["crosshatch", "stipple", "bricks", "pencil", "comic"])
def test_every_level_draws_the_atlas_darkness(name):
    """What the GPU draws (bilinear reconstruction) matches each level's darkness at tones and midpoints.

    Before the calibration the middle levels were off by up to 0.25 (bricks) in this model."""
    from hatchgen.presets import load_atlas

    atlas = load_atlas(name, size=128)
    levels = threshold_levels(atlas, calibrate="bilinear")
    error = _errors(atlas, levels, "bilinear")
    assert error.max() < 0.035, np.round(error, 3)
    assert [lv.shape[:2] for lv in levels] == [lv.shape[1:] for lv in atlas.levels]


def test_nearest_calibration_is_exact_for_nested_crisp_tones():
    """Quantile matching: with texel-centre sampling the darkness is the target's piecewise-linear curve."""
    rng = np.random.default_rng(4)
    order = rng.permutation(32 * 32).reshape(32, 32)
    counts = np.array([40, 200, 420, 640, 900])                 # inked texels per tone (nested)
    tiles = np.stack([np.where(order < c, 0, 255) for c in counts]).astype(np.uint8)
    level = threshold_level(tiles, calibrate="nearest")
    pos = np.linspace(0, 1, 33)
    want = np.interp(pos, np.arange(5) / 4, counts / 1024)
    assert np.abs(threshold_darkness(level, pos, model="nearest") - want).max() < 1.5 / 1024
    # and the texels ink in the atlas's order: the tone-1 texels before the others
    theta = level[..., 0]
    assert theta[order < 40].max() < theta[(order >= 40) & (order < 200)].min()


def test_stroke_order_is_kept_at_level_0():
    """At level 0 (crisp strokes) the calibration is monotone: strokes of tone t ink after those of tone t-1."""
    from hatchgen.presets import load_atlas

    atlas = load_atlas("crosshatch", size=128)
    theta = threshold_levels(atlas)[0][..., 0]
    tiles = atlas.levels[0]
    groups = [theta[(tiles[t] < 64) & ((tiles[t - 1] > 191) if t else True)] for t in range(atlas.tones)]
    medians = [np.median(g) for g in groups]
    assert all(a < b for a, b in zip(medians, medians[1:])), medians
    for earlier, later in zip(groups, groups[1:]):      # mostly in order (thresholds of one stroke spread)
        assert np.mean(later > np.median(earlier)) > 0.8


def test_deterministic_and_rejects_bad_input():
    from hatchgen.presets import load_atlas

    atlas = load_atlas("stipple", size=64)
    a, b = threshold_levels(atlas), threshold_levels(atlas)
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    with pytest.raises(ValueError, match="calibrate 'cubic'"):
        threshold_level(atlas.levels[0], calibrate="cubic")
    with pytest.raises(ValueError, match="model 'box'"):
        threshold_darkness(a[0], [0.5], model="box")


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), side=st.sampled_from([1, 2, 4, 8, 16]), tones=st.integers(2, 6),
       calibrate=st.sampled_from(["bilinear", "nearest"]))
def test_drawn_darkness_is_finite_monotone_and_in_range(seed, side, tones, calibrate):
    rng = np.random.default_rng(seed)
    grey = np.sort(rng.integers(0, 256, (tones, side, side)), axis=0)[::-1].astype(np.uint8)  # nested, darker
    level = threshold_level(grey, calibrate=calibrate)
    assert np.isfinite(level).all() and (level[..., 1] >= 0).all()
    dark = threshold_darkness(level, np.linspace(0, 1, 21), model=calibrate)
    assert (np.diff(dark) >= -1e-9).all() and (dark >= 0).all() and (dark <= 1 + 1e-9).all()
    xs, ys = target_curve(grey)
    # Bilinear reconstruction couples a texel with its neighbours: on random (non-stroke) levels of 8 px
    # or less the fixed-point calibration misses tone 0 by up to 2.6 texels (measured over 300 seeds x
    # tones 2..6: 2.64 at 4 px, 2.06 at 8 px, 5.1 at 16 px = 0.020); nearest is exact.
    slack = 3.0 if calibrate == "bilinear" and side <= 8 else 0.5
    assert abs(dark[0] - ys[xs.searchsorted(0.0)]) < slack / side ** 2 + 0.02 or side <= 2
