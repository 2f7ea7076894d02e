"""Tonal art maps: tone calibration, nesting, mip modes, determinism and input errors."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hatchgen.errors import InputError
from hatchgen.mips import box_chain
from hatchgen.tam import default_targets, make_atlas


def tone_metrics(atlas) -> dict:
    """A small independent measure: darkness table, monotonicity, drift, nesting loss, exact seam check."""
    d = atlas.darkness()
    sides = [atlas.size >> lv for lv in range(atlas.n_levels)]
    steps = np.diff(d, axis=0)
    drift = max(np.abs(d[:, lv] - d[:, 0]).max() for lv in range(atlas.n_levels) if sides[lv] >= 4)
    loss = max(
        float((lv[t + 1].astype(int) > lv[t].astype(int) + 1).mean())
        for lv in atlas.levels for t in range(atlas.tones - 1)
    )
    return {"darkness": d, "margin": float(steps.min()), "drift": float(drift), "nesting_loss": loss}


def seam_vs_interior(tile) -> float:
    """Border difference over the largest interior neighbour-line difference (<= 1: no seam)."""
    t = tile.astype(float)
    worst = []
    for a in (t, t.T):
        lines = np.abs(np.diff(a, axis=1)).mean(axis=0)
        border = np.abs(a[:, 0] - a[:, -1]).mean()
        worst.append(border / max(lines.max(), 1e-9))
    return max(worst)


@pytest.mark.parametrize("style", ["crosshatch", "stipple", "bricks"])
def test_done_criteria_at_64(style):
    a = make_atlas(style, size=64)
    m = tone_metrics(a)
    assert m["margin"] > 0.05, m["darkness"]  # strictly increasing at every level down to 1x1
    assert m["drift"] <= 0.03
    assert m["nesting_loss"] <= 0.01
    assert m["darkness"][0, 0] <= 0.1 and m["darkness"][-1, 0] >= 0.5
    assert np.abs(m["darkness"][:, 0] - np.array(a.targets)).max() < 0.01
    assert max(seam_vs_interior(x) for x in a.levels[0]) <= 1.0


@pytest.mark.slow
@pytest.mark.parametrize("size", [256, 1024])
@pytest.mark.parametrize("style", ["crosshatch", "stipple", "bricks"])
def test_done_criteria_large(style, size):
    a = make_atlas(style, size=size)
    m = tone_metrics(a)
    assert m["margin"] > 0.05 and m["drift"] <= 0.03 and m["nesting_loss"] <= 0.01
    assert m["darkness"][0, 0] <= 0.1 and m["darkness"][-1, 0] >= 0.5
    assert max(seam_vs_interior(x) for x in a.levels[0]) <= 1.0


def test_official_measure_agrees_when_available():
    from hatchgen import measure
    a = make_atlas("crosshatch", size=64)
    m = measure.measure_atlas(a)
    assert m["monotone"] and m["nesting_loss"] <= 0.01 and m["mip_drift_ge4"] <= 0.03


def test_nested_stroke_counts_across_tones_and_levels():
    a = make_atlas("bricks", size=128, tones=6)
    counts = np.array(a.params["strokes_per_tone"])  # (rendered levels, tones)
    assert np.all(np.diff(counts, axis=1) > 0)  # each darker tone adds strokes
    assert np.all(np.diff(counts, axis=0) <= 0)  # a coarser level uses a subset (prefix) of the finer one's
    for lv in a.levels:
        assert np.all(lv[1:].astype(int) <= lv[:-1].astype(int) + 1)  # ink is never lost in a darker tone


def test_levels_shapes_and_coarse_levels_keep_crisp_strokes():
    a = make_atlas("crosshatch", size=128, mips="strokes")
    assert [lv.shape for lv in a.levels] == [(5, 128 >> i, 128 >> i) for i in range(8)]
    b = make_atlas("crosshatch", size=128, mips="box")
    # at 32x32 the strokes level has more pure ink/paper texels than the box-filtered one
    def extreme(x):
        return float(((x < 40) | (x > 215)).mean())
    assert extreme(a.levels[2][2]) > extreme(b.levels[2][2]) + 0.1


def test_box_and_none_modes():
    a = make_atlas("stipple", size=64, mips="box")
    ref = box_chain(a.levels[0])
    assert all(np.array_equal(x, y) for x, y in zip(a.levels, ref)) and a.n_levels == 7
    n = make_atlas("stipple", size=64, mips="none")
    assert n.n_levels == 1 and np.array_equal(n.levels[0], a.levels[0])


def test_same_arguments_same_bytes_other_seed_other_bytes():
    a = make_atlas("crosshatch", size=64, seed=3)
    b = make_atlas("crosshatch", size=64, seed=3)
    c = make_atlas("crosshatch", size=64, seed=4)
    assert all(x.tobytes() == y.tobytes() for x, y in zip(a.levels, b.levels))
    assert a.levels[0].tobytes() != c.levels[0].tobytes()


def test_targets_at_zero_and_one_give_paper_and_ink():
    a = make_atlas("bricks", size=32, tones=3, targets=(0.0, 0.5, 1.0))
    assert (a.levels[0][0] == 255).all() and (a.levels[-1][0] == 255).all()
    assert (a.levels[0][2] == 0).all() and (a.levels[-1][2] == 0).all()


def test_default_targets():
    assert default_targets(5) == (0.04, 0.225, 0.41, 0.595, 0.78)
    t = default_targets(16)
    assert len(t) == 16 and t[0] <= 0.05 and 0.75 <= t[-1] <= 0.8 and np.allclose(np.diff(t), np.diff(t)[0], atol=1e-5)


@pytest.mark.parametrize(
    "kwargs, keyword",
    [
        ({"style": "watercolor"}, "style"),
        ({"size": 100}, "size"),
        ({"size": 16}, "size"),
        ({"size": 8192}, "size"),
        ({"size": 64.0}, "size"),
        ({"tones": 1}, "tones"),
        ({"tones": 17}, "tones"),
        ({"tones": 3, "targets": (0.1, 0.2)}, "targets"),
        ({"tones": 3, "targets": (0.1, 0.1, 0.2)}, "targets"),
        ({"tones": 3, "targets": (0.3, 0.2, 0.4)}, "targets"),
        ({"tones": 2, "targets": (-0.1, 0.5)}, "targets"),
        ({"tones": 2, "targets": (0.5, 1.5)}, "targets"),
        ({"tones": 2, "targets": (0.1, float("nan"))}, "targets"),
        ({"tones": 2, "targets": ("a", "b")}, "targets"),
        ({"mips": "gauss"}, "mips"),
        ({"supersample": 0}, "supersample"),
        ({"supersample": 9}, "supersample"),
        ({"size": 4096, "supersample": 8}, "supersample"),
        ({"seed": -1}, "seed"),
        ({"seed": 1.5}, "seed"),
    ],
)
def test_bad_input_names_the_keyword(kwargs, keyword):
    kwargs = {"style": "crosshatch", "size": 32, **kwargs}
    style = kwargs.pop("style")
    with pytest.raises(InputError) as exc:
        make_atlas(style, **kwargs)
    msg = str(exc.value)
    assert msg.startswith(keyword + ":") and "allowed" in msg and "\n" not in msg


@st.composite
def _targets(draw):
    tones = draw(st.integers(2, 16))
    kind = draw(st.sampled_from(["default", "random", "edges", "close"]))
    if kind == "default":
        return tones, None
    if kind == "close":
        base = draw(st.floats(0.0, 0.8))
        return tones, tuple(base + 1e-4 * i for i in range(tones))
    vals = sorted(set(round(v, 4) for v in draw(st.lists(st.floats(0, 1), min_size=tones, max_size=tones))))
    if kind == "edges":
        vals = sorted(set([0.0, 1.0] + vals))
    vals = vals[:tones]
    if len(vals) < 2:
        vals = [0.0, 1.0]
    return len(vals), tuple(vals)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(style=st.sampled_from(["crosshatch", "stipple", "bricks"]), size=st.sampled_from([32, 64, 128, 256]),
       seed=st.integers(0, 2**31), tt=_targets(), supersample=st.integers(1, 3))
def test_property_monotone_finite_deterministic(style, size, seed, tt, supersample):
    tones, targets = tt
    a = make_atlas(style, size=size, tones=tones, targets=targets, seed=seed, supersample=supersample)
    d = a.darkness()
    assert np.isfinite(d).all() and d.shape == (tones, a.n_levels)
    assert np.all(np.diff(d, axis=0) >= 0)  # never lighter with tone, at every level
    tg = np.array(a.targets)
    if np.diff(tg).min() >= 0.03:
        assert np.all(np.diff(d, axis=0) > 0)  # strictly darker with tone at every level
    # Strictly darker down to the single 8-bit texel of the 1x1 level needs >= 1/255 per tone: targets closer
    # than that cannot all be met (found by hypothesis: 9 targets 1e-4 apart at 32 px, error 8/255 - 8e-4).
    floor = max(0.0, float(np.max(tg[0] + np.arange(tones) / 255.0 - tg)))
    assert np.abs(d[:, 0] - tg).max() < 0.03 + floor
    for lv in a.levels:
        assert np.all(lv[1:].astype(int) <= lv[:-1].astype(int) + 1)
    b = make_atlas(style, size=size, tones=tones, targets=targets, seed=seed, supersample=supersample)
    assert all(x.tobytes() == y.tobytes() for x, y in zip(a.levels, b.levels))
