"""``hatchgen export``: file sets, determinism, bad input (exit 2, one line, nothing written)."""
from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

from hatchgen.cli import main as hatchgen
from hatchgen.presets import load_atlas


@pytest.mark.parametrize("engine", ["three", "blender"])
def test_export_is_deterministic_and_holds_hatchgens_levels(engine, tmp_path, capsys):
    for run in ("a", "b"):
        assert hatchgen(["export", "pencil", "--engine", engine, "--out", str(tmp_path / run)]) == 0
    files = sorted(p.relative_to(tmp_path / "a") for p in (tmp_path / "a").rglob("*") if p.is_file())
    assert files == sorted(p.relative_to(tmp_path / "b") for p in (tmp_path / "b").rglob("*") if p.is_file())
    assert all((tmp_path / "a" / f).read_bytes() == (tmp_path / "b" / f).read_bytes() for f in files)
    atlas = load_atlas("pencil")
    if engine == "three":
        manifest = json.loads((tmp_path / "a" / "pencil.hatching.json").read_text())
        data = np.fromfile(tmp_path / "a" / manifest["data"], np.uint8)
        level = manifest["levels"][3]
        side = level["side"]
        layer1 = data[level["offset"] + side * side * 4:level["offset"] + level["bytes"]].reshape(side, side, 4)
        assert np.array_equal(layer1[..., 1], atlas.levels[3][4])   # tone 4 = layer 1, channel 1
        ramp = np.asarray(Image.open(tmp_path / "a" / "ramps" / "toon_diffuse_2.png"))
        assert ramp.shape == (1, 256) and ramp[0, :192].tolist() == [128] * 192 and ramp[0, 192:].min() == 255
    else:
        png = np.asarray(Image.open(tmp_path / "a" / "pencil" / "layer0_level2.png"))
        assert png.shape[-1] == 4 and np.array_equal(png[::-1, :, 2], atlas.levels[2][2])
        assert "build_material" in (tmp_path / "a" / "pencil_material.py").read_text()


@pytest.mark.parametrize("argv, needle", [
    (["export", "crosshach", "--engine", "three"], "ATLAS: 'crosshach'"),
    (["export", "stipple", "--engine", "three", "--bands", "0,2"], "--bands: '0,2'"),
    (["export", "stipple", "--engine", "blender", "--size", "100"], "--size: 100"),
])
def test_bad_input_is_one_line_and_writes_nothing(argv, needle, tmp_path, capsys):
    out = tmp_path / "out"
    assert hatchgen(argv + ["--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1 and "Traceback" not in err
    assert not out.exists()
