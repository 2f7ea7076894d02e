"""Atlas PNG + JSON export: round trip, determinism, atomicity and validation of what is read."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from hatchgen.atlas import Atlas
from hatchgen.errors import InputError
from hatchgen.io import png_json
from hatchgen.io.png_json import read_atlas, write_atlas
from hatchgen.mips import box_chain



def synthetic_atlas(size=16, tones=3, seed=0, name="", mips="box"):
    rng = np.random.default_rng(seed)
    ink = rng.random((size, size))
    thresholds = np.linspace(0.0, 0.7, tones)
    tiles = np.stack([np.where(ink < th, 0, 255) for th in thresholds]).astype(np.uint8)
    levels = box_chain(tiles) if mips == "box" else (tiles,)
    return Atlas(levels=levels, style="stipple", targets=tuple(thresholds), mips=mips, seed=seed, name=name,
                 params={"supersample": 2, "note": "synthetic", "ratio": 1 / 3})


def assert_same_atlas(a, b):
    assert (a.style, a.mips, a.seed, a.name, a.tones, a.n_levels) == (b.style, b.mips, b.seed, b.name, b.tones,
                                                                      b.n_levels)
    assert a.targets == pytest.approx(b.targets, abs=1e-6)
    for la, lb in zip(a.levels, b.levels):
        np.testing.assert_array_equal(la, lb)


def test_round_trip_and_layout(tmp_path):
    atlas = synthetic_atlas(size=16, tones=3)
    path = write_atlas(atlas, tmp_path / "out")
    assert path == tmp_path / "out" / "stipple.json"
    back = read_atlas(path)
    assert_same_atlas(atlas, back)
    assert back.params == {"note": "synthetic", "ratio": round(1 / 3, 6), "supersample": 2}
    doc = json.loads(path.read_text())
    assert list(doc)[:2] == ["format", "version"] and doc["format"] == "hatchgen-atlas" and doc["version"] == 1
    assert (doc["size"], doc["tones"], doc["levels"], doc["mips"], doc["seed"]) == (16, 3, 5, "box", 0)
    assert doc["files"]["levels"][2][4] == "stipple/tone2_level4.png"
    assert doc["files"]["strip"] == "stipple_strip.png" and doc["files"]["ktx2"] == "stipple.ktx2"
    np.testing.assert_allclose(doc["darkness"], atlas.darkness(), atol=1e-6)
    for t in range(3):
        for lv in range(5):
            with Image.open(tmp_path / "out" / "stipple" / f"tone{t}_level{lv}.png") as im:
                assert im.mode == "L" and im.size == (16 >> lv, 16 >> lv)
                np.testing.assert_array_equal(np.asarray(im), atlas.levels[lv][t])
    with Image.open(tmp_path / "out" / "stipple_strip.png") as im:
        assert im.mode == "L" and im.size == (48, 16)
        np.testing.assert_array_equal(np.asarray(im), np.concatenate(list(atlas.levels[0]), axis=1))
    from hatchgen.io.ktx2 import read_ktx2

    levels, _ = read_ktx2(tmp_path / "out" / "stipple.ktx2")
    for la, lb in zip(levels, atlas.levels):
        np.testing.assert_array_equal(la, lb)
    # nothing else left behind (no staging directories)
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["stipple", "stipple.json", "stipple.ktx2",
                                                                     "stipple_strip.png"]


def test_name_option_and_level0_only(tmp_path):
    atlas = synthetic_atlas(mips="none", name="mine")
    path = write_atlas(atlas, tmp_path, name="other")
    back = read_atlas(path)
    assert path.name == "other.json" and back.name == "other" and back.n_levels == 1


def file_bytes(root: Path) -> dict:
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


def test_byte_identical_same_and_separate_process(tmp_path):
    write_atlas(synthetic_atlas(size=32, tones=4, seed=5), tmp_path / "a")
    write_atlas(synthetic_atlas(size=32, tones=4, seed=5), tmp_path / "b")
    code = ("import sys; sys.path.insert(0, sys.argv[2]); from test_io import synthetic_atlas; "
            "from hatchgen.io.png_json import write_atlas; write_atlas(synthetic_atlas(size=32, tones=4, seed=5), sys.argv[1])")
    subprocess.run([sys.executable, "-c", code, str(tmp_path / "c"), str(Path(__file__).parent)], check=True)
    a, b, c = (file_bytes(tmp_path / d) for d in "abc")
    assert len(a) == 4 * 6 + 3 and a == b == c


def test_overwrite_replaces_old_levels(tmp_path):
    write_atlas(synthetic_atlas(size=32, tones=4), tmp_path)
    write_atlas(synthetic_atlas(size=8, tones=2, seed=1), tmp_path)
    assert sorted(p.name for p in (tmp_path / "stipple").iterdir()) == [
        f"tone{t}_level{lv}.png" for t in range(2) for lv in range(4)]
    assert_same_atlas(read_atlas(tmp_path / "stipple.json"), synthetic_atlas(size=8, tones=2, seed=1))


def test_failure_leaves_no_partial_output(tmp_path, monkeypatch):
    write_atlas(synthetic_atlas(size=8), tmp_path)
    before = file_bytes(tmp_path)
    import hatchgen.io.ktx2 as ktx2

    def boom(atlas):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(ktx2, "encode_ktx2", boom)
    with pytest.raises(InputError, match="No space left"):
        write_atlas(synthetic_atlas(size=16, seed=3), tmp_path)
    assert file_bytes(tmp_path) == before
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_write_errors(tmp_path):
    (tmp_path / "file").write_text("x")
    with pytest.raises(InputError, match="^out_dir: "):
        write_atlas(synthetic_atlas(), tmp_path / "file")
    with pytest.raises(InputError, match="^name: "):
        write_atlas(synthetic_atlas(), tmp_path, name="../evil")
    with pytest.raises(InputError, match="^name: "):
        write_atlas(synthetic_atlas(), tmp_path, name=".hidden")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


@pytest.fixture
def written(tmp_path):
    path = write_atlas(synthetic_atlas(size=8, tones=2), tmp_path)
    return path, json.loads(path.read_text())


def rewrite(path, doc):
    path.write_text(json.dumps(doc))
    return path


@pytest.mark.parametrize("mutate, problem", [
    (lambda d: d.update(format="other"), "format"),
    (lambda d: d.update(version=2), "version"),
    (lambda d: d.update(size=12), "size"),
    (lambda d: d.update(tones=3), "3 numbers, one per tone"),
    (lambda d: d.pop("style"), "style"),
    (lambda d: d.update(targets=[0.1]), "targets"),
    (lambda d: d.update(levels=2), "levels"),
    (lambda d: d["files"]["levels"][1].pop(), "files.levels[1]"),
    (lambda d: d["files"]["levels"][0].__setitem__(0, "../outside.png"), "leaves"),
    (lambda d: d["files"]["levels"][0].__setitem__(0, "/etc/passwd"), "absolute"),
    (lambda d: d["files"]["levels"][0].__setitem__(0, "stipple/missing.png"), "missing"),
    (lambda d: d["files"]["levels"][0].__setitem__(1, "stipple/tone0_level0.png"), "expected 4×4"),
    (lambda d: d["files"].__setitem__("strip", "../../x.png"), "files.strip"),
    (lambda d: d["files"].__setitem__("ktx2", "C:/x.ktx2"), "files.ktx2"),
])
def test_read_rejects_bad_index(written, mutate, problem):
    path, doc = written
    mutate(doc)
    with pytest.raises(InputError) as exc:
        read_atlas(rewrite(path, doc))
    msg = str(exc.value)
    assert msg.startswith(str(path)) and problem in msg and "\n" not in msg


def test_read_rejects_bad_files(written, tmp_path):
    path, doc = written
    path.write_text('{"format": "hatchgen-atlas", ')
    with pytest.raises(InputError, match=r"not valid JSON \(line 1"):
        read_atlas(path)
    path.write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(InputError, match="UTF-8"):
        read_atlas(path)
    path.write_text("[1, 2]")
    with pytest.raises(InputError, match="expected an object"):
        read_atlas(path)
    rewrite(path, doc)
    png = tmp_path / "stipple" / "tone1_level0.png"
    Image.new("RGB", (8, 8)).save(png)
    with pytest.raises(InputError, match="mode RGB"):
        read_atlas(path)
    png.write_bytes(b"\x89PNG\r\n\x1a\n" + b"\0" * 20)
    with pytest.raises(InputError, match="not a readable PNG"):
        read_atlas(path)
    Image.new("L", (8, 8)).save(png.with_suffix(".jpg"), format="JPEG")
    os.replace(png.with_suffix(".jpg"), png)
    with pytest.raises(InputError, match="JPEG, not PNG"):
        read_atlas(path)
    with pytest.raises(InputError, match="no such atlas file"):
        read_atlas(tmp_path / "nope.json")
    with pytest.raises(InputError, match="is not a file"):
        read_atlas(tmp_path)


def test_read_refuses_symlink_escape(written, tmp_path_factory):
    path, doc = written
    outside = tmp_path_factory.mktemp("outside")
    Image.new("L", (8, 8), 255).save(outside / "t.png")
    (path.parent / "link.png").symlink_to(outside / "t.png")
    doc["files"]["levels"][0][0] = "link.png"
    with pytest.raises(InputError, match="outside the JSON's directory"):
        read_atlas(rewrite(path, doc))


def test_jsonable_fixed_float_format():
    assert png_json.jsonable({"z": 1, "a": [np.float64(0.1234567891), -0.0]}) == {"a": [0.123457, 0.0], "z": 1}
    assert png_json.dumps_json({"b": 1, "a": 2}) == b'{\n  "b": 1,\n  "a": 2\n}\n'
