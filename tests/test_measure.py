"""Tone measurements on crafted atlases with known answers, and the measure CLI's exit codes."""
from __future__ import annotations

import json

import numpy as np
import pytest

from hatchgen.atlas import Atlas
from hatchgen.cli import main
from hatchgen.io.png_json import write_atlas
from hatchgen.measure import crispness, measure_atlas, seam_ratios
from hatchgen.mips import box_chain


def stripes_atlas(size=16, inked_columns=(0, 2, 4, 6), mips="box"):
    """Tone t inks the first t entries of inked_columns' column sets: nested, seamless vertical stripes."""
    tones = len(inked_columns) + 1
    tiles = np.full((tones, size, size), 255, np.uint8)
    period = 8
    for t in range(1, tones):
        for c in inked_columns[:t]:
            tiles[t:, :, c::period] = 0
    levels = box_chain(tiles) if mips == "box" else (tiles,)
    return Atlas(levels=levels, style="crosshatch", targets=tuple(np.arange(tones) / 8), mips=mips, seed=0)


def test_known_darkness_margin_drift_targets_nesting():
    m = measure_atlas(stripes_atlas())
    d = np.array(m["darkness"])
    # tone t inks t of every 8 columns: darkness t/8 at every level down to the 8 px period
    np.testing.assert_allclose(d[:, 0], np.arange(5) / 8)
    assert m["monotone"] and m["monotonicity_margin"] == pytest.approx(min(np.diff(d, axis=0).min(), 0.125))
    assert m["target_error"] == pytest.approx(0.0, abs=1e-12)
    assert m["nesting_loss"] == 0.0
    # level with side 2/1: averaged columns -> rounding only; drift is what rint(127.5) etc. give
    assert m["mip_drift"] == pytest.approx(np.abs(d - d[:, :1]).max())
    assert m["mip_drift_ge4"] <= m["mip_drift"]
    assert m["crispness"][0] == pytest.approx(1.0) and m["crispness"][-1] == pytest.approx(0.0, abs=1e-9)


def test_non_monotone_and_nesting_loss_detected():
    tiles = np.full((3, 8, 8), 255, np.uint8)
    tiles[1, :, :4] = 0  # darkness 0.5
    tiles[2, :, 4:6] = 0  # darkness 0.25, and loses all of tone 1's ink
    m = measure_atlas(Atlas(levels=(tiles,), style="bricks", targets=(0, 0.5, 0.6), mips="none", seed=0))
    assert not m["monotone"] and m["monotonicity_margin"] == pytest.approx(-0.25)
    assert m["worst_step"] == [1, 0]
    assert m["nesting_loss"] == pytest.approx(0.5)  # 32 of 64 pixels go from ink to paper
    assert m["target_error"] == pytest.approx(0.35)


def test_nesting_tolerance_ignores_rounding():
    tiles = np.full((2, 4, 4), 200, np.uint8)
    tiles[1] = 199
    tiles[1, 0, 0] = 201  # one pixel 1 code value lighter
    atlas = Atlas(levels=(tiles,), style="bricks", targets=(0.2, 0.3), mips="none", seed=0)
    assert measure_atlas(atlas)["nesting_loss"] == 0.0
    assert measure_atlas(atlas, nesting_tolerance=0)["nesting_loss"] == pytest.approx(1 / 16)


def test_seam_ratio_known_values():
    seamless = np.tile(np.array([0, 255, 255, 0], np.uint8), (4, 4))  # border falls between two 0 columns
    rx, ry, rank_x, _, worst_x, _ = seam_ratios(seamless)
    assert rx == 0.0 and ry == 1.0 and rank_x == 0.0 and worst_x == 0.0
    ramp = np.tile(np.arange(0, 256, 32, dtype=np.uint8), (8, 1))  # wraps 224 -> 0 across the border
    rx, ry, rank_x, _, worst_x, worst_y = seam_ratios(ramp)
    assert rx == pytest.approx(7.0) and ry == 1.0 and rank_x == 1.0 and worst_x == pytest.approx(7.0)
    # a tile made seamful by shifting half of it: the seam shows up in the atlas measurement
    rng = np.random.default_rng(1)
    smooth = np.cumsum(rng.normal(0, 4, (64, 64)), axis=1)
    smooth = np.clip(128 + smooth - smooth.mean(), 0, 255).astype(np.uint8)
    tiles = np.stack([np.full((64, 64), 255, np.uint8), smooth])
    m = measure_atlas(Atlas(levels=(tiles,), style="stipple", targets=(0, 0.5), mips="none", seed=0))
    assert m["seam_ratio"] == m["seam_ratio_x"] > 3 and m["seam_ratio_y"] < 1.5


def test_structured_seamless_tile_border_matches_an_interior_line():
    m = measure_atlas(stripes_atlas(size=32))
    # tone 1 inks column 0 of every 8: the border pair (31, 0) is an edge like (7, 8), (15, 16), (23, 24);
    # against the mean interior line it looks 31/7 times worse, against the worst interior line it is equal
    assert m["seam_ratio_x"] == pytest.approx(31 / 7) and m["seam_vs_worst_line"] == pytest.approx(1.0)


def test_crispness_definition():
    assert crispness(np.array([[0, 255]], np.uint8)) == 1.0
    assert crispness(np.full((4, 4), 191, np.uint8)) == pytest.approx(0.0, abs=1e-9)
    assert crispness(np.full((4, 4), 255, np.uint8)) is None
    half = np.array([[0, 255, 128, 128]], np.uint8)  # darkness ~0.5: half binary, half gray
    assert 0.45 < crispness(half) < 0.55


def test_measure_cli_exit_codes(tmp_path, capsys):
    good = write_atlas(stripes_atlas(), tmp_path / "good")
    assert main(["measure", str(good)]) == 0
    out = capsys.readouterr().out
    assert "monotone             yes" in out and "seam ratio" in out and "tone  target" in out
    assert main(["measure", str(good), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["monotone"] is True and len(doc["darkness"]) == 5 and len(doc["crispness"]) == 5
    tiles = np.full((2, 8, 8), 255, np.uint8)
    tiles[0, :, :2] = 0
    bad = write_atlas(Atlas(levels=box_chain(tiles), style="stipple", targets=(0.1, 0.2), mips="box", seed=0),
                      tmp_path / "bad")
    assert main(["measure", str(bad), "--json"]) == 3
    captured = capsys.readouterr()
    assert json.loads(captured.out)["monotone"] is False
    err = captured.err.strip().splitlines()
    assert len(err) == 1 and "not monotone" in err[0] and "Traceback" not in captured.err


@pytest.mark.parametrize("content, problem", [
    (None, "no such atlas file"),
    ("{not json", "not valid JSON"),
    ('{"format": "hatchgen-atlas", "version": 7}', "version is 7"),
])
def test_measure_cli_bad_input(tmp_path, capsys, content, problem):
    path = tmp_path / "a.json"
    if content is not None:
        path.write_text(content)
    assert main(["measure", str(path)]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and problem in lines[0] and str(path) in lines[0] and captured.out == ""
