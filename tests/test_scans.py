"""Scan clean-up of ``hatchgen import``: degraded scans of clean sets against the import of the clean set.

The scans are made deterministically (seeded) by :func:`hatchgen.handdrawn.degrade.simulate_set` from
the shipped pencil and comic sets and from a set drawn with hatchgen's own crosshatch strokes: skew
−3°..+3°, light falloff 0–25 % in any direction, paper grey 0.75–1.0, noise up to 0.03, JPEG quality
down to 70, a paper frame and a black lid strip. ``bench/bench_scans.py suite`` runs more cases and
writes every figure; this file runs a representative grid (the hardest corner per set, and seeded
random cases) so a 2-core CI stays fast.
"""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hatchgen.errors import InputError
from hatchgen.handdrawn import import_tones
from hatchgen.handdrawn.border import border_mask, largest_clean_square
from hatchgen.handdrawn.continuity import stroke_continuity, tile_gradient, tile_orientation
from hatchgen.handdrawn.degrade import random_case, simulate_scan, simulate_set
from hatchgen.handdrawn.deskew import set_orientation, skew_rotation
from hatchgen.handdrawn.flatfield import flatten_set, paper_field
from hatchgen.handdrawn.level import level_tone
from hatchgen.handdrawn.scan_checks import compare_imports, source_sets

HARDEST = {"skew": -3.0, "falloff": 0.25, "direction": 30.0, "paper": 0.75, "noise": 0.03, "quality": 70,
           "frame": 24, "lid": 10, "seed": 99}
MIRROR = dict(HARDEST, skew=3.0, direction=210.0, seed=98, lid=0)


@pytest.fixture(scope="module")
def sets():
    return source_sets(256)


@pytest.fixture(scope="module")
def clean_imports(sets):
    return {name: import_tones(tiles, tones=5, size=256, name=name) for name, tiles in sets.items()}


CASES = [(name, case) for name in ("pencil", "comic", "crosshatch") for case in (HARDEST, MIRROR)] + \
        [("pencil", random_case(3)), ("comic", random_case(4)), ("crosshatch", random_case(5))]


@pytest.mark.parametrize("name,case", CASES, ids=[f"{n}-{c['seed']}" for n, c in CASES])
def test_a_degraded_scan_imports_like_the_clean_set(sets, clean_imports, name, case):
    atlas, report = import_tones(simulate_set(sets[name], case), tones=5, size=256, name=name)
    f = compare_imports(atlas, report, *clean_imports[name][:1], clean_report=clean_imports[name][1])
    assert f["darkness_error"] <= 0.01                      # each tone on its target
    assert f["monotone"] and f["nesting_loss"] == 0.0 and f["seam_ratio"] <= 1.2
    assert f["deskewed_vs_clean"] <= 0.5                     # the strokes right after deskew
    assert f["orientation_vs_clean"] <= 0.5                  # on the imported tiles
    assert f["gradient_abs"] <= 0.02 and f["gradient_vs_clean"] <= 0.02
    assert max(f["breaks_wrap"], f["breaks_cuts"]) <= 1.0   # no stroke breaks worse than an interior line
    assert report["scan"]["flat_field"]["paper_level"] == pytest.approx(case["paper"], abs=0.03)
    assert all(report["scan"]["flat_field"]["flattened"])


def test_without_clean_up_the_same_scan_keeps_its_falloff_and_skew(sets, clean_imports):
    scans = simulate_set(sets["pencil"], dict(HARDEST, frame=0, lid=0))
    atlas, report = import_tones(scans, tones=5, size=256, flat_field=False, deskew=False, crop_border=False,
                                 level=False)
    raw = compare_imports(atlas, report, clean_imports["pencil"][0])
    fixed = compare_imports(*import_tones(scans, tones=5, size=256), clean_imports["pencil"][0])
    assert raw["orientation_vs_clean"] > 2.0 > fixed["orientation_vs_clean"]
    assert raw["gradient_abs"] > 2 * fixed["gradient_abs"]
    assert report["scan"]["deskew"] == {"enabled": False} and report["scan"]["flat_field"] == {"enabled": False}


def test_a_clean_set_is_left_alone(sets):
    tiles = sets["pencil"]
    on, rep = import_tones(tiles, tones=5, size=256)
    off, _ = import_tones(tiles, tones=5, size=256, flat_field=False, deskew=False, crop_border=False)
    for a, b in zip(on.levels, off.levels):
        np.testing.assert_array_equal(a, b)
    assert rep["scan"]["deskew"]["rotation"] == 0.0 and not any(rep["scan"]["flat_field"]["flattened"])
    assert not any(rep["scan"]["crop_border"]["squares"])


@settings(max_examples=6, deadline=None)
@given(falloff=st.floats(0.0, 0.25), direction=st.floats(0.0, 360.0), paper=st.floats(0.75, 1.0))
def test_the_paper_field_follows_any_smooth_falloff(falloff, direction, paper):
    tile = np.ones((128, 128))
    tile[::7] = 0.1
    tile[:, ::11] = 0.2
    scan = simulate_scan(tile, falloff=falloff, direction=direction, paper=paper) / 255.0
    truth = simulate_scan(np.ones((128, 128)), falloff=falloff, direction=direction, paper=paper) / 255.0
    field = paper_field(scan)
    assert np.abs(field / truth - 1.0)[8:-8, 8:-8].max() < 0.03


@settings(max_examples=5, deadline=None)
@given(skew=st.floats(-3.0, 3.0), seed=st.integers(0, 50))
def test_deskew_reads_the_skew_of_a_scan(sets, skew, seed):
    tiles = sets["crosshatch"][:2]
    case = {"skew": skew, "noise": 0.02, "quality": 80, "seed": seed}
    clean = set_orientation(tiles)["skew"]
    scans, _ = flatten_set([s / 255.0 for s in simulate_set(tiles, case)])
    got = set_orientation(scans)["skew"]
    assert abs((got - clean - skew + 45.0) % 90.0 - 45.0) < 0.5


def test_the_border_and_lid_are_cropped_and_the_drawing_kept():
    tile = np.ones((200, 200))
    tile[::6] = 0.0
    scan = simulate_scan(tile, frame=20, lid=8, paper=0.9) / 255.0
    (flat,), _ = flatten_set([scan])
    bad = border_mask(flat)
    top, left, side = largest_clean_square(bad)
    assert bad[:, :8].all() and bad[:12].all()              # lid strip and frame found
    assert 20 <= top <= 24 and 20 <= left <= 24 and 192 <= side <= 200
    assert not bad[30:210, 30:210].any()                    # nothing inside the drawing


def test_stroke_breaks_are_measured_at_the_wrap():
    tile = np.ones((64, 64))
    tile[::8] = 0.0
    assert stroke_continuity(tile)["worst"] <= 1.0
    slanted = np.ones((64, 64))                              # slope 1/8: continuous inside, 8 px off at the wrap
    for c in range(0, 64, 16):
        slanted[(c + np.arange(64) // 8) % 64, np.arange(64)] = 0.0
    assert stroke_continuity(slanted)["worst"] > 1.0
    assert tile_gradient(tile) == (0.0, 0.0)


def test_skew_rotation_snaps_to_the_axes_or_the_angle_asked_for():
    assert skew_rotation({"skew": 1.5, "direction": 1.5}, side=512) == -1.5
    assert skew_rotation({"skew": 44.0, "direction": 44.0}, side=512) == 1.0
    assert skew_rotation({"skew": 2.0, "direction": 92.0}, side=512, angle=0.0) == 88.0   # mod 180: 88, not -92
    assert skew_rotation({"skew": 2.0, "direction": 2.0}, side=512, angle=30.0) == 28.0
    assert skew_rotation({"skew": 0.05, "direction": 0.05}, side=512) == 0.0


def test_a_photo_crop_and_bad_crops_and_angles(sets):
    page = np.ones((300, 320))
    page[40:296, 50:306] = sets["pencil"][0]
    photos = [page.copy(), page.copy()]
    photos[1][40:296, 50:306] = sets["pencil"][3]
    atlas, report = import_tones(photos, tones=2, size=256, crops=["50,40,256,256"])
    assert report["scan"]["crop"] == [[50, 40, 256, 256]] and atlas.size == 256
    for crops, match in [(["1,2,3"], "^crop: '1,2,3' is not a rectangle"),
                         (["0,0,400,100"], "^crop: 0,0,400,100 does not fit"),
                         (["0,0,50,50", "0,0,50,50", "0,0,50,50"], "^crop: 3 rectangles given for 2 images")]:
        with pytest.raises(InputError, match=match):
            import_tones(photos, tones=2, crops=crops)
    with pytest.raises(InputError, match=r"^angle: 120.0 is out of range \(allowed: degrees in -90..90\)"):
        import_tones(photos, tones=2, angle=120.0)


def _uneven_set(sets):
    """The pencil set drawn denser at the left: darkness × (1.3 → 0.7) across the tile (wraps: a cosine)."""
    x = np.arange(256)
    gain = 1.0 + 0.3 * np.cos(2 * np.pi * x / 256)[None, :]
    return [1.0 - np.clip((1.0 - t) * gain, 0.0, 1.0) for t in sets["pencil"]]


def test_levelling_removes_a_density_gradient_and_keeps_targets_nesting_and_strokes(sets):
    tiles = _uneven_set(sets)
    plain, plain_report = import_tones(tiles, tones=5, size=256, level=False)
    levelled, report = import_tones(tiles, tones=5, size=256)
    assert all(t["level"] is None for t in plain_report["tones"])
    worst = lambda a: max(np.abs(tile_gradient(t)).max() for t in a.levels[0])   # noqa: E731
    assert worst(plain) > 0.06 and worst(levelled) <= 0.02
    assert all(t["level"]["gradient_after"] < t["level"]["gradient_before"] for t in report["tones"][1:])
    assert np.abs(levelled.darkness()[:, 0] - np.asarray(levelled.targets)).max() <= 0.01
    assert report["nesting_loss_after"] == 0.0 and report["monotone_every_level"]
    def edges(a):                                            # mean gradient magnitude: stroke edge sharpness
        return float(np.mean([np.hypot(*np.gradient(t / 255.0)).mean() for t in a.levels[0]]))
    assert edges(levelled) >= 0.97 * edges(plain)            # strokes stay as crisp (no greyed ink)


@pytest.mark.parametrize("side", [128, 512])     # 512: Newton steps on the 256² reduced coverage
def test_level_tone_evens_coverage_under_a_ceiling(side):
    rng = np.random.default_rng(2)
    ramp = np.cos(2 * np.pi * np.arange(side) / side)[None, :] * 0.25
    src = np.clip(rng.random((side, side)) + ramp, 0, 1)
    ceiling = np.where(rng.random((side, side)) < 0.1, 0.0, 1.0)
    out, info = level_tone(src, 0.5, ceiling=ceiling)
    assert (out <= ceiling).all() and abs(1 - out.mean() - 0.5) < 0.002
    assert info["spread_after"] < 0.25 * info["spread_before"] and info["gradient_after"] <= 0.02


def test_tile_orientation_reads_a_rotation_and_ignores_a_tone_curve(sets):
    from skimage.transform import rotate

    from hatchgen.handdrawn.calibrate import levels_curve

    tiles = sets["comic"][:2]
    base = tile_orientation(tiles)
    assert abs(tile_orientation([levels_curve(t, 0.4) for t in tiles]) - base) < 0.1
    turned = [rotate(np.tile(t, (3, 3)), 1.5, order=3)[256:512, 256:512] for t in tiles]
    assert abs(tile_orientation(turned) - base - 1.5) < 0.3


@pytest.mark.parametrize("width", [96, 170, 256])
def test_a_wide_seam_cut_is_found_coarse_to_fine_closed_and_near_the_exact_cut(width):
    from scipy.ndimage import gaussian_filter

    from hatchgen.handdrawn.seams import closed_min_cut

    rng = np.random.default_rng(width)
    cost = gaussian_filter(rng.random((384, width)), 3, mode="wrap") * 10 + rng.random((384, width))
    rows = np.arange(cost.shape[0])
    exact = closed_min_cut(cost, exact_width=width)          # every start column tried
    fast = closed_min_cut(cost)                              # coarse to fine: band wider than 64
    for path in (exact, fast):
        assert np.abs(np.diff(path)).max() <= 1 and abs(int(path[0]) - int(path[-1])) <= 1
        assert path.min() >= 0 and path.max() < width
    assert cost[rows, fast].sum() <= 1.01 * cost[rows, exact].sum()
    flat = closed_min_cut(np.ones((8, width)))               # nothing to choose: still a closed path
    assert abs(int(flat[0]) - int(flat[-1])) <= 1
