"""hatchgen.handdrawn: import of hand-drawn tone sets (loading, calibration, seams, nesting, mips)."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

from hatchgen.errors import InputError
from hatchgen.handdrawn import import_tones
from hatchgen.handdrawn.calibrate import (calibrate_tone, choose_sources, darkness, enforce_level_order,
                                          levels_curve, nesting_loss)
from hatchgen.handdrawn.load import load_sources, to_luminance
from hatchgen.handdrawn.seams import make_tileable, resample_periodic, seam_ratio
from hatchgen.measure import measure_atlas


def stroke_set(seed=0, side=64, count=6):
    """``count`` tone images of random strokes, drawn independently (not nested), cut at the border and
    with a darker band on one side (so not seamless), returned out of order."""
    rng = np.random.default_rng(seed)
    yy, xx = np.mgrid[0:side, 0:side].astype(float)
    out = []
    for k in range(count):
        img = np.ones((side, side))
        for _ in range(4 + 10 * k):
            angle = (0.0 if k < 3 else rng.choice([0.0, np.pi / 2])) + rng.normal(0, 0.08)
            cx, cy = rng.uniform(0, side, 2)
            length = rng.uniform(0.3, 0.9) * side
            along = (xx - cx) * np.cos(angle) + (yy - cy) * np.sin(angle)
            across = -(xx - cx) * np.sin(angle) + (yy - cy) * np.cos(angle)
            ink = (np.abs(along) < length / 2) & (np.abs(across) < 0.9)
            img[ink] = np.minimum(img[ink], rng.uniform(0.0, 0.3))
        img[:, : side // 6] *= 0.85
        out.append(np.clip(img, 0, 1))
    return [out[i] for i in (2, 0, 1, 3, 5, 4)]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_six_unnested_seamy_images_give_a_monotone_tileable_five_tone_atlas(seed):
    images = stroke_set(seed)
    assert max(seam_ratio(x) for x in images) > 1.6                 # the inputs do have seams
    atlas, report = import_tones(images, tones=5, name="syn")
    m = measure_atlas(atlas)
    assert atlas.tones == 5 and atlas.size == 64 and atlas.style == "handdrawn"
    assert m["monotone"] and m["monotonicity_margin"] > 0.1          # darkness rises with tone at every level
    assert np.all(np.diff(atlas.darkness(), axis=0) > 0)
    assert m["seam_ratio"] <= 1.6
    assert m["target_error"] < 0.005
    assert m["nesting_loss"] == 0.0 and report["nesting_loss_before"] > 0.05
    assert report["order_was_monotone"] is False
    fixed = " ".join(report["fixed"])
    assert "reordered" in fixed and "tileable" in fixed and "nested" in fixed and "calibrated" in fixed
    assert any(t["seam_fixed"] for t in report["tones"])
    assert all(t["seam_ratio_before"] > t["seam_ratio_after"] for t in report["tones"] if t["seam_fixed"])
    assert len(report["level_drift"]) == atlas.n_levels and max(report["level_drift"]) < 0.01


def test_without_fixes_the_same_set_keeps_its_seams_and_nesting_loss():
    atlas, report = import_tones(stroke_set(0), name="raw", seamless=False, nested=False)
    m = measure_atlas(atlas)
    assert m["seam_ratio"] > 1.6 and m["nesting_loss"] > 0.05
    assert not any(t["seam_fixed"] for t in report["tones"])
    assert m["monotone"]


def _rgb_tile(side=32, seed=0, density=0.3):
    rng = np.random.default_rng(seed)
    ink = rng.random((side, side)) < density
    return ink


def _save(image, path):
    image.save(path)
    return path


MODES = ["1", "L", "LA", "RGB", "RGBA", "P", "P-transparency", "I;16", "I", "CMYK", "F"]


def _image_in_mode(mode, ink):
    """An image whose ink pixels are black and paper white (for alpha modes: paper is transparent black)."""
    gray = np.where(ink, 0, 255).astype(np.uint8)
    if mode == "1":
        return Image.fromarray(gray).convert("1"), ".png"
    if mode == "L":
        return Image.fromarray(gray), ".png"
    if mode == "LA":
        return Image.fromarray(np.stack([np.zeros_like(gray), 255 - gray], -1), "LA"), ".png"
    if mode == "RGB":
        return Image.fromarray(np.stack([gray] * 3, -1)), ".png"
    if mode == "RGBA":
        rgba = np.zeros(gray.shape + (4,), np.uint8); rgba[..., 3] = 255 - gray
        return Image.fromarray(rgba), ".png"
    if mode == "P":
        return Image.fromarray(gray).convert("P"), ".png"
    if mode == "P-transparency":
        im = Image.fromarray(np.where(ink, 1, 0).astype(np.uint8), "P")
        im.putpalette([255, 0, 0, 0, 0, 0] + [0] * 762)       # index 0: red but transparent, 1: black
        im.info["transparency"] = 0
        return im, ".png"
    if mode == "I;16":
        return Image.fromarray(np.where(ink, 0, 65535).astype(np.uint16)), ".png"
    if mode == "I":
        return Image.fromarray(np.where(ink, 0, 65535).astype(np.int32), "I"), ".tif"
    if mode == "CMYK":
        return Image.fromarray(np.stack([gray] * 3, -1)).convert("CMYK"), ".tif"
    if mode == "F":
        return Image.fromarray(np.where(ink, 0.0, 1.0).astype(np.float32), "F"), ".tif"
    raise AssertionError(mode)


@pytest.mark.parametrize("mode", MODES)
def test_every_mode_loads_as_paper_white_luminance(tmp_path, mode):
    inks = [_rgb_tile(seed=s, density=d) for s, d in ((0, 0.2), (1, 0.5))]
    paths = []
    for k, ink in enumerate(inks):
        image, suffix = _image_in_mode(mode, ink)
        paths.append(_save(image, tmp_path / f"tone{k}{suffix}"))
        with Image.open(paths[-1]) as reread:
            expected_mode = "P" if mode == "P-transparency" else mode
            assert reread.mode == expected_mode
    images, infos, _ = load_sources([tmp_path])
    for ink, lum in zip(inks, images):
        np.testing.assert_allclose(lum, np.where(ink, 0.0, 1.0), atol=0.01)
    atlas, report = import_tones([tmp_path], tones=3, name="m")
    assert report["sources"][0]["mode"] == mode.split("-")[0]
    assert np.all(np.diff(atlas.darkness(), axis=0) > 0)


def test_sixteen_bit_keeps_its_gray_levels():
    value = to_luminance(Image.fromarray(np.array([[0, 257, 32768, 65535]], np.uint16)))
    np.testing.assert_allclose(value, [[0.0, 257 / 65535, 32768 / 65535, 1.0]])


def test_alpha_is_composited_over_white_paper():
    rgba = np.array([[[0, 0, 0, 0], [0, 0, 0, 255], [0, 0, 0, 128], [255, 255, 255, 255]]], np.uint8)
    np.testing.assert_allclose(to_luminance(Image.fromarray(rgba)), [[1.0, 0.0, 1 - 128 / 255, 1.0]], atol=1e-9)


def test_a_strip_split_equals_the_separate_tiles(tmp_path):
    tiles = stroke_set(3, side=32)[:4]
    strip = np.concatenate(tiles, axis=1)
    Image.fromarray(np.rint(strip * 255).astype(np.uint8)).save(tmp_path / "strip.png")
    for k, tile in enumerate(tiles):
        Image.fromarray(np.rint(tile * 255).astype(np.uint8)).save(tmp_path / f"t{k}.png")
    a, _ = import_tones([tmp_path / "strip.png"], split=4, tones=3, name="s")
    b, _ = import_tones([tmp_path / f"t{k}.png" for k in range(4)], tones=3, name="s")
    for la, lb in zip(a.levels, b.levels):
        np.testing.assert_array_equal(la, lb)
    with pytest.raises(InputError, match="^split: 3 does not divide the width 128"):
        import_tones([tmp_path / "strip.png"], split=3)


def test_odd_sizes_are_resampled_to_a_power_of_two_and_said_so():
    images = stroke_set(4, side=48)
    atlas, report = import_tones(images, name="r")            # 48 is nearer 64 than 32 (log scale)
    assert atlas.size == 64 and report["resampled"] == {"from": [48, 48], "to": [64, 64], "filter": "lanczos, periodic"}
    assert any("resampled 48×48 to 64×64" in f for f in report["fixed"])
    narrow = [x[:, :40] for x in images]                       # 40×48: sqrt(40·48) = 43.8 -> 32
    atlas32, report32 = import_tones(narrow, name="r")
    assert atlas32.size == 32 and report32["resampled"]["from"] == [40, 48]
    assert import_tones(narrow, name="r", size=128)[0].size == 128
    assert measure_atlas(atlas)["monotone"] and measure_atlas(atlas)["seam_ratio"] <= 1.6


def test_periodic_resampling_does_not_add_a_seam():
    rng = np.random.default_rng(5)
    from scipy.ndimage import gaussian_filter

    tile = gaussian_filter(rng.random((40, 40)), 2.0, mode="wrap")      # seamless
    assert seam_ratio(tile) < 1.3
    assert seam_ratio(resample_periodic(tile, 64)) < 1.3


def test_fewer_sources_than_tones_are_derived_by_curves():
    atlas, report = import_tones(stroke_set(5)[:3], tones=5, name="few")
    assert np.all(np.diff(atlas.darkness(), axis=0) > 0)
    assert any("fewer sources than tones" in n for n in report["notes"])
    assert measure_atlas(atlas)["target_error"] < 0.005


def test_contrast_levels_keep_strokes_visible_and_darkness_on_target():
    images = stroke_set(6)
    plain, _ = import_tones(images, name="p")
    stretched, report = import_tones(images, name="p", contrast_levels=True)
    def tone_std(atlas, level):
        return np.mean([atlas.tile(t, level).std() for t in range(atlas.tones)])

    for level, gain in ((1, 1.02), (2, 1.05), (3, 1.1), (4, 1.1)):
        assert tone_std(stretched, level) > tone_std(plain, level) * gain
    assert max(report["level_drift"]) < 0.01
    assert measure_atlas(stretched)["monotone"]


def test_imports_are_deterministic():
    a, ra = import_tones(stroke_set(7), name="d")
    b, rb = import_tones(stroke_set(7), name="d")
    assert ra == rb
    assert all(np.array_equal(x, y) for x, y in zip(a.levels, b.levels))


def test_calibrate_tone_keeps_strokes_and_hits_the_target():
    rng = np.random.default_rng(8)
    ink = rng.random((64, 64)) < 0.3
    tile = np.where(ink, rng.uniform(0, 0.5, ink.shape), 1.0)
    for target in (0.1, 0.2, 0.5):
        out, info = calibrate_tone(tile, target)
        assert abs(darkness(out) - target) < 0.002
        assert np.all(out[~ink] == 1.0) or target > darkness(tile)        # lightening never adds ink to paper
        assert np.all(np.diff(np.sort(out[ink].ravel())) >= 0)
    binary = np.where(ink, 0.0, 1.0)
    out, info = calibrate_tone(binary, 0.2)
    assert info["blur"] > 0 and abs(darkness(out) - 0.2) < 0.002        # binary: sub-pixel thinning


def test_levels_curve_is_monotone_and_fixes_paper_and_ink():
    v = np.linspace(0, 1, 101)
    for s in (-0.9, -0.3, 0.0, 0.3, 0.9):
        out = levels_curve(v, s)
        assert np.all(np.diff(out) >= 0) and out[0] == 0.0 and out[-1] == 1.0


def test_choose_sources_drops_the_farthest_and_keeps_order():
    assert choose_sources([0.1, 0.12, 0.5, 0.9], [0.1, 0.5, 0.9]) in ([0, 2, 3], [1, 2, 3])
    assert choose_sources([0.05, 0.3, 0.31, 0.8], [0.05, 0.3, 0.8]) in ([0, 1, 3], [0, 2, 3])


def test_nesting_loss_matches_measure_atlas():
    atlas, _ = import_tones(stroke_set(0), name="n", nested=False)
    level0 = atlas.levels[0] / 255.0
    assert nesting_loss(list(level0)) == pytest.approx(measure_atlas(atlas)["nesting_loss_per_level"][0])


def test_shared_cut_keeps_pixelwise_nesting():
    rng = np.random.default_rng(9)
    light = np.where(rng.random((64, 64)) < 0.2, 0.0, 1.0)
    dark = np.minimum(light, np.where(rng.random((64, 64)) < 0.4, 0.0, 1.0))
    light[:, :5] *= 0.7
    stack = make_tileable(np.stack([light, np.minimum(dark, light)]))
    assert np.all(stack[1] <= stack[0] + 1e-12)
    assert seam_ratio(stack[0]) < seam_ratio(light)


def test_enforce_level_order_makes_every_level_strictly_increasing():
    lv0 = np.stack([np.full((4, 4), 200), np.full((4, 4), 200), np.full((4, 4), 60)]).astype(np.uint8)
    levels, notes = enforce_level_order((lv0, lv0[:, :2, :2]))
    for lv in levels:
        d = 1 - lv.reshape(3, -1).mean(axis=1) / 255
        assert np.all(np.diff(d) > 0)
    assert len(notes) == 2


@settings(max_examples=20, deadline=None)
@given(st.integers(2, 6), st.integers(2, 6), st.integers(0, 10_000), st.booleans())
def test_any_binary_set_gives_a_monotone_atlas(n_images, tones, seed, contrast):
    rng = np.random.default_rng(seed)
    images = [np.where(rng.random((32, 32)) < rng.uniform(0.02, 0.95), 0.0, 1.0) for _ in range(n_images)]
    atlas, report = import_tones(images, tones=tones, contrast_levels=contrast, name="h")
    assert np.all(np.diff(atlas.darkness(), axis=0) > 0)
    assert report["monotone_every_level"]
    assert measure_atlas(atlas)["seam_ratio"] <= 1.6


def test_bad_options_raise_input_errors():
    images = stroke_set(0)
    for kwargs, match in [({"tones": 1}, "^tones:"), ({"size": 100}, "^size:"), ({"size": 8}, "^size:"),
                          ({"targets": (0.1, 0.2)}, "^targets:"), ({"tones": 2, "targets": (0.5, 0.2)}, "^targets:")]:
        with pytest.raises(InputError, match=match):
            import_tones(images, **kwargs)
    with pytest.raises(InputError, match="found 1 tone image"):
        import_tones([images[0]])
    with pytest.raises(InputError, match="differs from"):
        import_tones([images[0], images[1][:32, :32]])
    with pytest.raises(InputError, match="NaN"):
        import_tones([images[0], np.full((64, 64), np.nan)])


def test_blank_sources_cannot_be_calibrated_and_are_refused():
    """A blank (all-paper) set used to import "successfully" with target error 0.75 and fudged levels."""
    import numpy as np
    import pytest

    from hatchgen.errors import InputError
    from hatchgen.handdrawn import import_tones

    blank = [np.full((64, 64), 255, np.uint8) for _ in range(3)]
    with pytest.raises(InputError, match="cannot be calibrated"):
        import_tones(blank, tones=3)
