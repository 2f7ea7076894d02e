"""Contact sheets, compare on a tiny scene, and the compare / tone-curve CLIs (exit codes, no partial files)."""
from __future__ import annotations

import json

import numpy as np
import pytest

from hatchgen.atlas import Atlas
from hatchgen.mips import box_chain
from renderer.measure.contact import LINE_HEIGHT, contact_sheet, label_height


def gray_atlas(darkness, *, size=16, name="gray"):
    """An atlas of flat gray tiles with the given darkness per tone (any order)."""
    tiles = np.stack([np.full((size, size), round(255 * (1 - d)), np.uint8) for d in darkness])
    return Atlas(levels=box_chain(tiles), style="bricks", targets=tuple(sorted(darkness)), mips="box", seed=0,
                 name=name)


def striped_atlas(*, size=32, name="stripes"):
    """Nested vertical ink stripes, 1..4 px of every 8, over a paper tone 0."""
    tiles = np.full((5, size, size), 255, np.uint8)
    col = np.arange(size) % 8
    for t in range(1, 5):
        tiles[t][:, col < t] = 0
    return Atlas(levels=box_chain(tiles), style="bricks", targets=(0.0, 0.125, 0.25, 0.375, 0.5), mips="box",
                 seed=0, name=name)


# -- contact sheet ---------------------------------------------------------
def test_contact_sheet_layout_and_determinism():
    frames = [np.full((20, 30, 3), v, np.uint8) for v in (0, 100, 200)]
    labels = [["zero", "line two"], ["hundred"], "two hundred"]
    a = contact_sheet(frames, labels, columns=2, pad=4)
    b = contact_sheet(frames, labels, columns=2, pad=4)
    assert np.array_equal(a, b)
    text_h = label_height(2)
    assert a.shape == (4 + 2 * (20 + text_h + 4), 4 + 2 * (30 + 4), 3)
    # frames land in their cells: row 0 col 1 and row 1 col 0
    assert (a[4:24, 38:68] == 100).all()
    assert (a[4 + 20 + text_h + 4:4 + 20 + text_h + 4 + 20, 4:34] == 200).all()
    # labels are drawn (ink under the first frame, in the first and second line)
    top = 24 + 2  # label lines start 2 px under the frame
    first = a[top:top + LINE_HEIGHT, 4:34]
    second = a[top + LINE_HEIGHT:top + 2 * LINE_HEIGHT, 4:34]
    assert (first < 128).any() and (second < 128).any()
    # a cell without a second line has none
    assert (a[top + LINE_HEIGHT + 2:top + 2 * LINE_HEIGHT, 38:68] == 255).all()
    # labels never spill into the next cell: "line two" is wider than 30 px and is cut
    assert (a[top:top + 2 * LINE_HEIGHT, 34:38] == 255).all()
    c = contact_sheet(frames, [["zer0", "line two"], ["hundred"], "two hundred"], columns=2, pad=4)
    assert not np.array_equal(a, c)


def test_contact_sheet_title_and_errors():
    frames = [np.zeros((8, 8), np.uint8)]
    with_title = contact_sheet(frames, columns=1, pad=2, title="T")
    without = contact_sheet(frames, columns=1, pad=2)
    assert with_title.shape[0] == without.shape[0] + label_height(1)
    with pytest.raises(ValueError):
        contact_sheet([], columns=1)
    with pytest.raises(ValueError):
        contact_sheet(frames, ["a", "b"], columns=1)


# -- compare on a tiny scene -------------------------------------------------
def tiny_sphere(size=64):
    from renderer.measure.compare import tone_scene

    return tone_scene(overrides={"output.size": [size, size], "output.samples": 0})


def test_compare_tiny_scene_two_atlases(renderer):
    from renderer.measure.compare import compare, format_table, metrics_json

    scene = tiny_sphere(64)
    ordered = gray_atlas([0.0, 0.2, 0.4, 0.6, 0.8], name="ordered")
    shuffled = gray_atlas([0.0, 0.6, 0.2, 0.8, 0.4], name="shuffled")
    entries = compare(scene, [ordered, shuffled], modes=("array", "seed"), renderer=renderer,
                      tone=tiny_sphere(96), window=3)
    assert [(e["atlas"], e["mode"]) for e in entries] == [("ordered", "array"), ("ordered", "seed"),
                                                           ("shuffled", "array"), ("shuffled", "seed")]
    ordered_array, _, shuffled_array, _ = entries
    assert ordered_array["tone"]["monotone"] and ordered_array["tone"]["spearman"] > 0.99
    assert not shuffled_array["tone"]["monotone"] and shuffled_array["tone"]["reversal"] > 0.1
    assert ordered_array["atlas_monotone"] and not shuffled_array["atlas_monotone"]
    assert shuffled_array["monotonicity_margin"] < 0
    # flat gray tiles: the frame equals its supersampled version up to the silhouette pixels
    assert 0.0 <= ordered_array["artifact"] < 0.03
    assert ordered_array["frame"].shape == (64, 64, 3)
    text = metrics_json(entries, meta={"scene": "tiny"})
    again = metrics_json(compare(scene, [ordered, shuffled], modes=("array", "seed"), renderer=renderer,
                                 tone=tiny_sphere(96), window=3), meta={"scene": "tiny"})
    assert text == again
    data = json.loads(text)
    assert "frame" not in data["entries"][0] and data["scene"] == "tiny"
    table = format_table(entries)
    assert table.splitlines()[0].split()[:2] == ["atlas", "mode"] and len(table.splitlines()) == 5


def test_artifact_sees_aliasing_of_fine_stripes(renderer):
    from renderer.measure.compare import compare

    scene = tiny_sphere(64).replace(**{"style.filter": "nearest", "style.uv_scale": [4.0, 4.0]})
    flat = gray_atlas([0.0, 0.125, 0.25, 0.375, 0.5], size=32, name="flat")
    stripes = striped_atlas()
    e_flat, e_stripes = compare(scene, [flat, stripes], renderer=renderer, tone=False)
    assert e_flat["tone"] is None
    assert e_stripes["artifact"] > 3 * e_flat["artifact"] and e_stripes["artifact"] > 0.05


def test_downsample_is_area_mean():
    from renderer.measure.compare import downsample

    img = np.arange(64, dtype=float).reshape(8, 8)
    assert downsample(img, 4)[0, 0] == img[:4, :4].mean()
    with pytest.raises(ValueError):
        downsample(np.zeros((6, 6)), 4)


# -- CLIs -------------------------------------------------------------------
def run(args):
    from renderer.cli import main

    return main(args)


@pytest.fixture
def atlas_files(tmp_path):
    from hatchgen.io.png_json import write_atlas

    good = write_atlas(gray_atlas([0.0, 0.2, 0.4, 0.6, 0.8], size=16), tmp_path / "atlases", name="good")
    bad = write_atlas(gray_atlas([0.0, 0.6, 0.2, 0.8, 0.4], size=16), tmp_path / "atlases", name="bad")
    return good, bad


@pytest.fixture
def small_sphere_toml(tmp_path):
    path = tmp_path / "sphere.toml"
    path.write_text('[mesh]\nsource = "sphere"\n[light]\ndirectional = [1.0, 0.3, 0.6]\n'
                    '[camera]\ntheta = 1.5707963\nphi = 0.0\nr = 3.2\n'
                    '[style]\nshader = "penink"\natlas = "crosshatch"\natlas_size = 64\nhighlights = false\n'
                    'silhouettes = false\n[output]\nsize = [128, 128]\nsamples = 0\n')
    return path


def test_tone_curve_cli_exit_3_on_non_monotone_atlas_and_0_on_crosshatch(tmp_path, atlas_files, small_sphere_toml,
                                                                          capsys):
    good, bad = atlas_files
    out = tmp_path / "bad.png"
    assert run(["tone-curve", str(small_sphere_toml), "--atlas", str(bad), "--out", str(out)]) == 3
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"  # the plot is written: it shows why
    assert "not monotone" in capsys.readouterr().err
    out2 = tmp_path / "ch.png"
    assert run(["tone-curve", str(small_sphere_toml), "--out", str(out2), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["atlas"] == "crosshatch" and data["monotone"] is True and data["spearman"] >= 0.95
    assert len(data["curve"]) == data["bins"] == 32
    out3 = tmp_path / "ch2.png"
    assert run(["tone-curve", str(small_sphere_toml), "--out", str(out3)]) == 0
    assert out2.read_bytes() == out3.read_bytes()


@pytest.mark.parametrize("args, message", [
    (["--atlas", "crosshach"], "--atlas"),
    (["--size", "8x8"], "--size"),
    (["--window", "4"], "--window"),
])
def test_tone_curve_cli_bad_input_exit_2_no_file(tmp_path, small_sphere_toml, capsys, args, message):
    out = tmp_path / "x.png"
    assert run(["tone-curve", str(small_sphere_toml), *args, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1
    assert not out.exists() and list(tmp_path.glob(".x.png*")) == []


def test_compare_cli_sheet_and_metrics_deterministic(tmp_path, atlas_files, capsys):
    good, bad = atlas_files
    args = ["compare", "--atlas", str(good), "--atlas", str(bad), "--mode", "array", "--size", "48x48"]
    sheet, metrics = tmp_path / "s.png", tmp_path / "m.json"
    assert run([*args, "--out", str(sheet), "--metrics", str(metrics)]) == 0
    captured = capsys.readouterr()  # stdout: the paths written; the table is for people, on stderr
    assert captured.out.splitlines() == [str(sheet), str(metrics)]
    assert "good" in captured.err and "bad" in captured.err
    data = json.loads(metrics.read_text())
    assert [e["atlas"] for e in data["entries"]] == ["good", "bad"] and data["size"] == [48, 48]
    assert data["entries"][0]["tone"]["monotone"] and not data["entries"][1]["tone"]["monotone"]
    first = (sheet.read_bytes(), metrics.read_bytes())
    assert run([*args, "--out", str(sheet), "--metrics", str(metrics)]) == 0
    assert (sheet.read_bytes(), metrics.read_bytes()) == first
    from PIL import Image

    w, h = Image.open(sheet).size
    assert w == 8 + 56 and h > 2 * 48  # one column (one mode), two rows


@pytest.mark.parametrize("extra, message", [
    (["--atlas", "nope"], "--atlas"),
    (["--atlas", "comic", "--size", "4000x10"], "--size"),
    (["--atlas", "comic", "--out", "/nonexistent-dir/s.png"], "--out"),
    (["--atlas", "comic", "--metrics", "m.txt"], "--metrics"),
    (["--atlas", "comic", "--out", "."], "--out"),
    (["--atlas", "comic", "--mode", "seed", "--atlas", "six.json"], "--atlas"),
])
def test_compare_cli_bad_input_exit_2_no_files(tmp_path, capsys, monkeypatch, extra, message):
    monkeypatch.chdir(tmp_path)
    if "six.json" in extra:  # a 6-tone atlas cannot be drawn in seed mode
        from hatchgen.io.png_json import write_atlas

        write_atlas(gray_atlas([0.0, 0.1, 0.2, 0.3, 0.4, 0.5]), tmp_path / "a", name="six")
        extra = [x.replace("six.json", str(tmp_path / "a" / "six.json")) for x in extra]
    before = sorted(p.name for p in tmp_path.iterdir())
    args = ["compare", *extra]
    if "--out" not in extra:
        args += ["--out", str(tmp_path / "s.png")]
    assert run(args) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_compare_cli_unwritable_out(tmp_path, capsys):
    import os

    locked = tmp_path / "locked"
    locked.mkdir()
    os.chmod(locked, 0o500)
    try:
        if os.access(locked, os.W_OK):
            pytest.skip("running as a user who can write anywhere")
        assert run(["compare", "--atlas", "comic", "--out", str(locked / "s.png")]) == 2
        assert "--out" in capsys.readouterr().err
        assert list(locked.iterdir()) == []
    finally:
        os.chmod(locked, 0o700)
