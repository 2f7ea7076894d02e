"""Toon ramps: exact hard steps, softness, band counts, validation, properties."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from hatchgen.errors import InputError
from hatchgen.ramps import make_ramp, ramp_params


def centres(width):
    return (np.arange(width) + 0.5) / width


@pytest.mark.parametrize("width", [2, 7, 256, 1000])
def test_diffuse_default_is_two_band_hard_step_at_half(width):
    ramp = make_ramp("diffuse", width=width)
    expected = np.where(centres(width) >= 0.5, 255, 128)
    assert ramp.dtype == np.uint8 and ramp.shape == (width,)
    np.testing.assert_array_equal(ramp, expected)


def test_diffuse_threshold_selectable():
    ramp = make_ramp("diffuse", width=10, threshold=0.25)
    assert ramp.tolist() == [128, 128, 255, 255, 255, 255, 255, 255, 255, 255]  # x_2 = 0.25 >= 0.25


def test_diffuse_bands_evenly_spaced_and_listed():
    assert make_ramp("diffuse", width=8, bands=4).tolist() == [64, 64, 128, 128, 191, 191, 255, 255]
    ramp = make_ramp("diffuse", width=10, bands=3, threshold=[0.1, 0.8])
    assert ramp.tolist() == [85, 170, 170, 170, 170, 170, 170, 170, 255, 255]


def test_specular_and_edge_hard_steps():
    assert make_ramp("specular", width=8).tolist() == [0, 0, 0, 0, 255, 255, 255, 255]
    assert make_ramp("specular", width=8, threshold=0.9).tolist() == [0] * 7 + [255]
    edge = make_ramp("edge", width=100)
    np.testing.assert_array_equal(edge, np.where(centres(100) >= 0.3, 255, 0))
    assert make_ramp("edge", width=4, threshold=0.0).tolist() == [255] * 4
    assert make_ramp("edge", width=4, threshold=1.0).tolist() == [0] * 4


def test_bands_1_and_256():
    assert make_ramp("diffuse", width=64, bands=1).tolist() == [255] * 64
    ramp = make_ramp("diffuse", width=256, bands=256)
    levels = np.floor(255 * np.arange(1, 257) / 256 + 0.5)  # band k = (k+1)/bands, one texel each
    np.testing.assert_array_equal(ramp, levels)
    assert ramp[0] == 1 and ramp[-1] == 255 and len(np.unique(ramp)) == 255  # 256 bands on 255 code values: one pair merges
    ramp = make_ramp("diffuse", width=512, bands=256)
    np.testing.assert_array_equal(ramp, np.repeat(levels, 2))


def test_softness_zero_is_exact_and_one_is_smooth():
    hard = make_ramp("diffuse", width=256, softness=0.0)
    assert set(hard.tolist()) == {128, 255}
    soft = make_ramp("diffuse", width=256, softness=1.0)
    # transition spans [0.25, 0.75]: flat outside, smooth and symmetric inside
    x = centres(256)
    assert (soft[x < 0.25] == 128).all() and (soft[x > 0.75] == 255).all()
    inside = soft[(x > 0.26) & (x < 0.74)]
    assert len(set(inside.tolist())) > 50 and (np.diff(inside.astype(int)) >= 0).all()
    assert abs(int(soft[127]) + int(soft[128]) - (128 + 255)) <= 1  # symmetric around the threshold
    # edge ramp at softness 1: width 0.3, gap 0.3, transition [0.15, 0.45]
    edge = make_ramp("edge", width=100, softness=1.0)
    x = centres(100)
    assert (edge[x < 0.15] == 0).all() and (edge[x > 0.45] == 255).all()
    assert abs(int(edge[29]) + int(edge[30]) - 255) <= 1 and 0 < edge[20] < edge[29] < edge[30] < edge[40] < 255


def test_small_softness_anti_aliases_the_step_texel():
    ramp = make_ramp("specular", width=10, threshold=0.52, softness=0.05)  # transition narrower than a texel
    assert ramp[4] == 0 and ramp[6] == 255 and 0 < ramp[5] < 255


@pytest.mark.parametrize("kwargs, keyword", [
    ({"kind": "toon"}, "kind"),
    ({"kind": "diffuse", "width": 1}, "width"),
    ({"kind": "diffuse", "width": 4097}, "width"),
    ({"kind": "diffuse", "width": 2.5}, "width"),
    ({"kind": "diffuse", "bands": 0}, "bands"),
    ({"kind": "diffuse", "bands": 257}, "bands"),
    ({"kind": "diffuse", "threshold": 1.5}, "threshold"),
    ({"kind": "edge", "threshold": -0.1}, "threshold"),
    ({"kind": "specular", "threshold": float("nan")}, "threshold"),
    ({"kind": "diffuse", "bands": 3, "threshold": 0.5}, "threshold"),
    ({"kind": "diffuse", "bands": 3, "threshold": [0.6, 0.4]}, "threshold"),
    ({"kind": "diffuse", "softness": 1.01}, "softness"),
    ({"kind": "diffuse", "softness": -0.5}, "softness"),
])
def test_validation_names_the_keyword(kwargs, keyword):
    kind = kwargs.pop("kind")
    with pytest.raises(InputError) as exc:
        make_ramp(kind, **kwargs)
    msg = str(exc.value)
    assert msg.startswith(keyword + ":") and "allowed" in msg and "\n" not in msg


def test_ramp_params_canonical():
    assert ramp_params("specular", bands=7) == {"kind": "specular", "width": 256, "bands": 1,
                                                  "thresholds": [0.5], "softness": 0.0}


@settings(max_examples=40, deadline=None)
@given(kind=st.sampled_from(["diffuse", "specular", "edge"]), width=st.integers(2, 600),
       bands=st.integers(1, 12), softness=st.floats(0, 1), threshold=st.floats(0, 1))
def test_properties_monotone_in_range_deterministic(kind, width, bands, softness, threshold):
    kwargs = {"width": width, "bands": bands, "softness": softness}
    if kind != "diffuse" or bands == 2:
        kwargs["threshold"] = threshold
    ramp = make_ramp(kind, **kwargs)
    assert ramp.dtype == np.uint8 and ramp.shape == (width,)
    assert (np.diff(ramp.astype(int)) >= 0).all()  # non-decreasing (index 0 = dark)
    low, high = (round(255 / bands) if kind == "diffuse" else 0), 255
    assert ramp.min() >= low - 1 and ramp.max() <= high
    np.testing.assert_array_equal(ramp, make_ramp(kind, **kwargs))
