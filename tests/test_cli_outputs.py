"""Outputs never overwrite inputs and empty output paths are refused (found by an external review)."""
from __future__ import annotations

import hashlib

import pytest

from hatchgen.cli import main as hatchgen
from renderer.cli import main as hatchrender


def _digest(paths):
    return {p: hashlib.sha256(p.read_bytes()).hexdigest() for p in paths}


@pytest.fixture(scope="module")
def small_atlas(tmp_path_factory):
    out = tmp_path_factory.mktemp("atlas")
    assert hatchgen(["atlas", "--size", "32", "--tones", "2", "--name", "t2", "--out", str(out)]) == 0
    return out


@pytest.mark.parametrize("argv", [
    ["tone-curve", "--atlas", "{a}/t2.json", "--out", "{a}/t2/tone0_level0.png"],
    ["tone-curve", "--atlas", "{a}/t2.json", "--out", "{a}/t2_strip.png"],
    ["compare", "--atlas", "{a}/t2.json", "--out", "{a}/t2/tone1_level0.png"],
    ["compare", "--atlas", "{a}/t2.json", "--out", "{a}/sheet.png", "--metrics", "{a}/t2.json"],
], ids=["tone-curve-level", "tone-curve-strip", "compare-level", "compare-metrics-json"])
def test_outputs_equal_to_an_input_atlas_file_are_refused(small_atlas, argv, capsys):
    """Before the fix these exited 0 and overwrote the atlas (measure then failed: 'format is None')."""
    files = sorted(p for p in small_atlas.rglob("*") if p.is_file())
    before = _digest(files)
    argv = [a.format(a=small_atlas) for a in argv]
    assert hatchrender(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "is also an input" in err[0]
    assert _digest(files) == before and not (small_atlas / "sheet.png").exists()


@pytest.mark.parametrize("argv", [
    ["atlas", "--size", "32", "--tones", "2", "--out", ""],
    ["ramp", "--kind", "diffuse", "--out", ""],
    ["import", "x.png", "y.png", "--name", "q", "--out", ""],
])
def test_empty_out_is_refused_not_the_current_directory(argv, tmp_path, monkeypatch, capsys):
    """``Path('')`` is '.', so an empty --out used to write into the working directory with exit 0."""
    monkeypatch.chdir(tmp_path)
    assert hatchgen(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--out" in err[0] and "empty" in err[0]
    assert list(tmp_path.iterdir()) == []


def test_import_targets_with_a_trailing_comma_are_refused():
    from hatchgen.cli.import_ import parse_targets
    from hatchgen.errors import InputError

    with pytest.raises(InputError, match="--targets"):
        parse_targets("0.1,0.4,0.7,")
