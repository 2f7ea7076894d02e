"""``hatchgen import``: the export contract, the report, and bad sources (exit 2, one line, no output)."""
from __future__ import annotations

import json
import os
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from hatchgen.cli import main

CORPUS = Path(__file__).parent / "corpus" / "images"
GOOD = CORPUS / "mixed" / "tone0.png"
SHARED = Path("/work/shared/data/handdrawn")


def _tones(tmp_path, count=4, side=32):
    folder = tmp_path / "tones"
    folder.mkdir()
    rng = np.random.default_rng(0)
    for k in range(count):
        ink = rng.random((side, side)) < 0.1 + 0.2 * k
        Image.fromarray(np.where(ink, 0, 255).astype(np.uint8)).save(folder / f"tone{k}.png")
    return folder


def _run(capsys, *args):
    rc = main(["import", *map(str, args)])
    out, err = capsys.readouterr()
    return rc, out, err


def test_import_writes_the_atlas_contract_and_reports_json(tmp_path, capsys):
    from hatchgen.io.png_json import read_atlas
    from hatchgen.measure import measure_atlas

    src = _tones(tmp_path)
    rc, out, err = _run(capsys, src, "--name", "mine", "--tones", "3", "--out", tmp_path / "out", "--json")
    assert rc == 0, err
    report = json.loads(out)
    assert [t["tone"] for t in report["tones"]] == [0, 1, 2]
    assert {"order_was_monotone", "resampled", "nesting_loss_before", "nesting_loss_after", "level_drift",
            "fixed"} <= set(report)
    out_dir = tmp_path / "out"
    names = sorted(p.name for p in out_dir.iterdir())
    assert names == ["mine", "mine.json", "mine.ktx2", "mine_strip.png"]
    assert len(list((out_dir / "mine").iterdir())) == 3 * 6          # 3 tones × levels 32..1
    atlas = read_atlas(out_dir / "mine.json")
    assert atlas.style == "handdrawn" and atlas.tones == 3
    assert atlas.params["sources"] == ["tone0.png", "tone1.png", "tone2.png", "tone3.png"]
    assert measure_atlas(atlas)["monotone"]


def test_human_report_goes_to_stderr_and_the_path_to_stdout(tmp_path, capsys):
    rc, out, err = _run(capsys, _tones(tmp_path), "--name", "h", "--out", tmp_path / "o", "--tones", "3")
    assert rc == 0 and out == f"{tmp_path / 'o' / 'h.json'}\n"
    assert "nesting loss" in err and "tone drift per level" in err and "seam before -> after" in err


def test_import_is_byte_deterministic(tmp_path, capsys):
    src = _tones(tmp_path)
    for d in ("a", "b"):
        assert _run(capsys, src, "--name", "x", "--out", tmp_path / d, "--contrast-levels")[0] == 0
    files_a = sorted(p.relative_to(tmp_path / "a") for p in (tmp_path / "a").rglob("*") if p.is_file())
    files_b = sorted(p.relative_to(tmp_path / "b") for p in (tmp_path / "b").rglob("*") if p.is_file())
    assert files_a == files_b and len(files_a) == 3 + 5 * 6
    for rel in files_a:
        assert (tmp_path / "a" / rel).read_bytes() == (tmp_path / "b" / rel).read_bytes(), rel


G = "mixed/tone0.png"
BAD = [  # (corpus files, options, what the message names, the problem)
    (["corrupt.png", G], [], "corrupt.png", "not an image"),
    (["truncated.png", G], [], "truncated.png", "truncated"),
    (["empty.png", G], [], "empty.png", "not an image"),
    (["zero.png", G], [], "zero.png", "0×0"),
    (["thin.png", G], [], "thin.png", "1×100000"),
    (["bomb.png", G], [], "bomb.png", "too large"),
    (["animated.gif", G], [], "animated.gif", "animated"),
    (["notes.png", G], [], "notes.png", "not an image"),
    (["notes.txt", G], [], "notes.txt", "not an image"),
    (["one"], [], "one/tone0.png", "found 1 tone image"),
    (["none"], [], "none", "no images"),
    (["mixed"], [], "mixed/tone1.png", "differs from"),
    (["missing.png", G], [], "missing.png", "no such file"),
    (["strip7.png"], ["--split", "4"], "--split", "does not divide the width 70"),
    (["strip7.png", G], ["--split", "7"], "--split", "exactly one strip"),
    (["strip7.png"], ["--split", "1"], "--split", "too few"),
    ([G, G], ["--size", "100"], "--size", "power of two"),
    ([G, G], ["--tones", "1"], "--tones", "2..16"),
    ([G, G], ["--tones", "3", "--targets", "0.5,0.2,0.9"], "--targets", "increasing"),
    ([G, G], ["--targets", "a,b"], "--targets", "numbers"),
    ([G, G], ["--name", "../evil"], "--name", "not a valid file name"),
]


@pytest.mark.parametrize("files,options,names,problem", BAD, ids=[f"{b[0][0]}{b[1][:1]}" for b in BAD])
def test_bad_sources_exit_2_with_one_line_and_no_output(tmp_path, capsys, files, options, names, problem):
    argv = [str(CORPUS / f) for f in files] + options
    if "--name" not in argv:
        argv += ["--name", "x"]
    out_dir = tmp_path / "out"
    rc, out, err = _run(capsys, *argv, "--out", out_dir)
    assert rc == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert names in lines[0] and problem in lines[0], lines[0]
    assert "Traceback" not in err
    assert not out_dir.exists()


def test_unreadable_file_is_named(tmp_path, capsys):
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        pytest.skip("running as root: file permissions do not stop reads")
    locked = tmp_path / "locked.png"
    shutil.copy(GOOD, locked)
    locked.chmod(0)
    rc, out, err = _run(capsys, locked, GOOD, "--name", "x", "--out", tmp_path / "out")
    assert rc == 2 and "locked.png" in err and "not readable" in err and not (tmp_path / "out").exists()


def test_permission_denied_is_named_even_as_root(tmp_path, capsys, monkeypatch):
    import PIL.Image

    real_open = PIL.Image.open

    def deny(path, *a, **k):
        if Path(path).name == "tone1.png":
            raise PermissionError(13, "Permission denied", str(path))
        return real_open(path, *a, **k)

    monkeypatch.setattr(PIL.Image, "open", deny)
    src = _tones(tmp_path)
    rc, out, err = _run(capsys, src, "--name", "x", "--out", tmp_path / "out")
    assert rc == 2 and "tone1.png: file is not readable" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_a_failed_import_leaves_existing_outputs_untouched(tmp_path, capsys):
    src = _tones(tmp_path)
    out_dir = tmp_path / "out"
    assert _run(capsys, src, "--name", "keep", "--out", out_dir)[0] == 0
    before = {p: p.read_bytes() for p in out_dir.rglob("*") if p.is_file()}
    rc, _, err = _run(capsys, CORPUS / "truncated.png", GOOD, "--name", "keep", "--out", out_dir)
    assert rc == 2
    assert {p: p.read_bytes() for p in out_dir.rglob("*") if p.is_file()} == before


def test_output_into_the_source_folder_is_refused(tmp_path, capsys):
    src = _tones(tmp_path)
    rc, _, err = _run(capsys, src, "--name", "x", "--out", src)
    assert rc == 2 and "source folder" in err
    assert sorted(p.name for p in src.iterdir()) == [f"tone{k}.png" for k in range(4)]


def test_unwritable_out_is_refused(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    rc, _, err = _run(capsys, _tones(tmp_path), "--name", "x", "--out", blocker)
    assert rc == 2 and "--out" in err and len(err.strip().splitlines()) == 1


def test_strip_split_imports(tmp_path, capsys):
    rc, out, err = _run(capsys, CORPUS / "strip7.png", "--split", "7", "--name", "s", "--out", tmp_path / "o",
                        "--json")
    assert rc == 0, err
    report = json.loads(out)
    assert report["resampled"]["from"] == [10, 10] and report["size"] == 32
    assert len(report["sources"]) == 7 and report["sources"][3]["file"] == "strip7.png#3"


def test_corpus_script_regenerates_identical_bytes(tmp_path):
    sys.path.insert(0, str(CORPUS.parent))
    try:
        import make_images
    finally:
        sys.path.pop(0)
    written = make_images.make(tmp_path / "images")
    assert len(written) >= 13
    for path in written:
        rel = path.relative_to(tmp_path / "images")
        assert (CORPUS / rel).read_bytes() == path.read_bytes(), rel


@pytest.mark.parametrize("name", ["pencil", "comic"])
def test_shipped_handdrawn_sets_are_monotone_tileable_and_match_a_fresh_import(tmp_path, capsys, name):
    from hatchgen.io.png_json import read_atlas
    from hatchgen.measure import measure_atlas

    shipped = Path(__file__).resolve().parents[1] / "assets" / "atlases" / "handdrawn" / f"{name}.json"
    atlas = read_atlas(shipped)
    m = measure_atlas(atlas)
    assert atlas.style == "handdrawn" and atlas.tones == 5 and atlas.size == 256
    assert m["monotone"] and m["seam_ratio"] <= 1.6 and m["target_error"] < 0.005
    if not (SHARED / name).is_dir():
        pytest.skip(f"{SHARED / name} not available")
    rc, _, err = _run(capsys, SHARED / name, "--name", name, "--size", "256", "--tones", "5",
                      "--licence", atlas.params["licence"], "--out", tmp_path)
    assert rc == 0, err
    for rel in [f"{name}.json", f"{name}_strip.png", f"{name}.ktx2"]:
        assert (tmp_path / rel).read_bytes() == (shipped.parent / rel).read_bytes(), rel
