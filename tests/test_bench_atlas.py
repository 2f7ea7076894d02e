"""hatchgen.bench (atlas accuracy-versus-time sweep) and ``hatchgen bench``."""
from __future__ import annotations

import csv

import numpy as np
import pytest
from PIL import Image

from hatchgen import bench
from hatchgen.atlas import Atlas
from hatchgen.benchkit import STAR, pareto_mask
from hatchgen.cli import main
from hatchgen.mips import box_chain
from hatchgen.tam import make_atlas


def test_magnify_shape_mean_and_identity():
    rng = np.random.default_rng(1)
    tile = rng.integers(0, 256, (8, 8)).astype(np.uint8)
    assert np.array_equal(bench.magnify(tile, 1), tile.astype(np.float32))
    big = bench.magnify(tile, 4)
    assert big.shape == (32, 32)
    assert big.mean() == pytest.approx(tile.mean(), rel=1e-5)  # periodic bilinear keeps the mean
    assert big.min() >= tile.min() and big.max() <= tile.max()
    # texel centres: output pixels 1 and 2 of factor 4 straddle texel 0's centre symmetrically (rows constant)
    col = bench.magnify(np.array([[0, 255, 0, 0]], np.uint8).repeat(4, 0), 4)[0]
    assert col[5] == pytest.approx(col[6]) and col[5] == col.max()
    with pytest.raises(ValueError):
        bench.magnify(tile, 0)


def test_magnify_wraps_around():
    tile = np.zeros((4, 4), np.uint8)
    tile[:, 0] = 255
    big = bench.magnify(tile, 2)
    # the first output column lies left of texel 0's centre: half way towards texel 3 (wrap), not clamped
    assert big[0, 0] == pytest.approx(255 * 0.75)
    assert big[0, -1] == pytest.approx(255 * 0.25)


def test_seen_crispness_levels_and_magnification():
    tiles = np.full((2, 16, 16), 255, np.uint8)
    tiles[1, :, ::2] = 0  # one-texel stripes: crisp at level 0, flat gray at level 1
    a = Atlas(levels=box_chain(tiles), style="bricks", targets=(0.0, 0.5), mips="box", seed=0)
    seen = bench.seen_crispness(a, sides=(8, 16, 32, 64))
    assert seen[0] == pytest.approx(0.0) and seen[1] == pytest.approx(1.0)
    assert seen[2] == pytest.approx(0.5) and seen[3] == pytest.approx(0.5)


def test_error_is_documented_sum_and_strokes_mips_smear_less():
    box = bench.atlas_accuracy(make_atlas("crosshatch", size=64, mips="box", supersample=1))
    strokes = bench.atlas_accuracy(make_atlas("crosshatch", size=64, mips="strokes", supersample=1))
    for acc in (box, strokes):
        expect = acc["target_error"] + acc["mip_drift_ge4"] + acc["nesting_loss"] + bench.SMEAR_WEIGHT * acc["smear"]
        assert acc["error"] == pytest.approx(expect)
        assert 0.0 <= acc["smear"] <= 1.0 and acc["monotone"]
    assert strokes["smear"] < box["smear"] - 0.1
    assert strokes["crispness_seen"] > box["crispness_seen"]


def test_mips_none_is_measured_on_the_drivers_box_chain():
    none = bench.atlas_accuracy(make_atlas("bricks", size=64, mips="none", supersample=1))
    box = bench.atlas_accuracy(make_atlas("bricks", size=64, mips="box", supersample=1))
    assert none == box
    assert none["smear"] > 0.2  # a single level would have given no smear at all


def test_sweep_rows(monkeypatch):
    rows = bench.run_atlas_sweep(styles=("bricks", "crosshatch"), sizes=(32,), mips_modes=("box", "strokes"),
                                 supersamples=(1, 2), repeats=2, progress=False)
    assert [r["config"] for r in rows[:4]] == [
        "bricks size=32 mips=box ss=1", "bricks size=32 mips=box ss=2",
        "bricks size=32 mips=strokes ss=1", "bricks size=32 mips=strokes ss=2"]
    assert len(rows) == 8
    for r in rows:
        assert r["stage"] == "atlas" and r["shader"] == "-" and r["repeats"] == 2
        assert 0 < r["ms_min"] <= r["ms"] <= r["ms_max"]
        assert np.isfinite(r["error"]) and r["error"] >= r["target_error"]
    with pytest.raises(ValueError):
        bench.run_atlas_sweep(styles=("bricks",), sizes=(32,), repeats=0)


def _fake_rows():
    rows = []
    for i, (style, err, ms) in enumerate([("crosshatch", 0.05, 10.0), ("crosshatch", 0.04, 30.0),
                                           ("crosshatch", 0.06, 20.0), ("bricks", 0.09, 50.0),
                                           ("bricks", 0.02, 60.0)]):
        rows.append({"stage": "atlas", "shader": "-", "config": f"{style} size={2 ** (5 + i)} mips=box ss=1",
                     "style": style, "size": 2 ** (5 + i), "mips": "box", "supersample": 1, "repeats": 1,
                     "ms": ms, "error": err, "target_error": err, "mip_drift_ge4": 0.0, "nesting_loss": 0.0,
                     "crispness_seen": 0.5, "smear": 0.0})
    return rows


def test_write_results_files(tmp_path):
    info = {"date": "2030-01-01", "cpu": "Test CPU", "gpu": "none", "renderer": "n/a", "cores": 2, "load": "0"}
    rows, text, paths = bench.write_atlas_results(_fake_rows(), tmp_path, stem="x", info=info)
    assert [r["pareto"] for r in rows] == [1, 1, 0, 1, 1]  # per style: the third crosshatch row is dominated
    with open(paths["csv"], newline="") as fh:
        back = list(csv.DictReader(fh))
    assert tuple(back[0]) == bench.ATLAS_COLUMNS
    assert {"stage", "shader", "config", "error", "ms", "pareto", "renderer", "cpu", "gpu", "date"} <= set(back[0])
    for style in ("crosshatch", "bricks"):
        mine = [r for r in back if r["config"].startswith(style)]
        mask = pareto_mask([float(r["error"]) for r in mine], [float(r["ms"]) for r in mine])
        assert [r["pareto"] for r in mine] == [str(int(m)) for m in mask]
    assert all(r["cpu"] == "Test CPU" and r["date"] == "2030-01-01" and r["renderer"] == "n/a" for r in back)
    md = paths["md"].read_text()
    assert md == text and "Test CPU" in md and "GL_RENDERER: `n/a`" in md and "2030-01-01" in md
    starred = [line for line in md.splitlines() if line.startswith(f"| {STAR} |")]
    assert len(starred) == 4 and not any("size=128" in line for line in starred)
    # table rows of a style are sorted by time
    table = [line for line in md.splitlines() if "crosshatch size=" in line]
    assert [line.split("|")[2].strip().split()[1] for line in table] == ["size=32", "size=128", "size=64"]
    with Image.open(paths["png"]) as im:
        assert im.size == (900, 600)


def test_cli_quick_small(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(bench, "QUICK_SIZES", (32,))
    out = tmp_path / "res"
    assert main(["bench", "--quick", "--styles", "bricks", "--repeats", "1", "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert sorted(p.name for p in out.iterdir()) == [
        "atlas_bench_quick.csv", "atlas_bench_quick.md", "atlas_bench_quick.png"]
    # stdout: the paths written, one per line; the table (for people) on stderr
    assert captured.out.splitlines() == [str(out / f"atlas_bench_quick.{ext}") for ext in ("csv", "md", "png")]
    assert (out / "atlas_bench_quick.md").read_text() in captured.err
    body = [line for line in captured.err.splitlines() if line.startswith("| ") and "bricks size=32" in line]
    assert len(body) == 9 and any(line.startswith(f"| {STAR} |") for line in body)


@pytest.mark.parametrize("args, flag", [
    (["--styles", "charcoal"], "--styles"),
    (["--styles", ","], "--styles"),
    (["--repeats", "0"], "--repeats"),
    (["--seed", "-1"], "--seed"),
])
def test_cli_bad_input(tmp_path, capsys, args, flag):
    out = tmp_path / "res"
    assert main(["bench", "--quick", *args, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and flag in err[0] and "Traceback" not in err[0]
    assert not out.exists()


def test_cli_help_has_examples(capsys):
    assert main(["bench", "--help"]) == 0
    out = capsys.readouterr().out
    assert "Examples:" in out and "hatchgen bench --quick" in out


def test_progress_bar_only_when_asked(capsys):
    bench.run_atlas_sweep(styles=("bricks",), sizes=(32,), mips_modes=("box",), supersamples=(1,), repeats=1,
                          measure=False, progress=True)
    assert "atlas bench" in capsys.readouterr().err
    rows = bench.run_atlas_sweep(styles=("bricks",), sizes=(32,), mips_modes=("box",), supersamples=(1,),
                                 repeats=1, measure=False, progress=False)
    assert capsys.readouterr().err == "" and "error" not in rows[0]
