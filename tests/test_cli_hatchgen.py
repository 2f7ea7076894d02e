"""hatchgen ramp / atlas / measure command lines: outputs, help, and every bad-input path
(exit 2, one stderr line naming the parameter, no traceback, no files)."""
from __future__ import annotations

import json
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from hatchgen.cli import main
from hatchgen.ramps import make_ramp

REPO = Path(__file__).resolve().parents[1]
HATCHGEN = REPO / ".venv" / "bin" / "hatchgen"


def tree(root: Path) -> list:
    return sorted(str(p.relative_to(root)) for p in root.rglob("*")) if root.exists() else []


def one_error_line(capsys, flag):
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert flag in lines[0] and "Traceback" not in captured.err
    return lines[0]


# ------------------------------------------------------------------ ramp

def test_ramp_writes_png_and_sidecar(tmp_path, capsys):
    assert main(["ramp", "--kind", "diffuse", "--bands", "3", "--softness", "0.2", "--width", "64",
                 "--out", str(tmp_path)]) == 0
    assert capsys.readouterr().out.strip() == str(tmp_path / "diffuse.png")
    with Image.open(tmp_path / "diffuse.png") as im:
        assert im.mode == "L" and im.size == (64, 1)
        np.testing.assert_array_equal(np.asarray(im)[0], make_ramp("diffuse", bands=3, softness=0.2, width=64))
    doc = json.loads((tmp_path / "diffuse.json").read_text())
    assert doc["format"] == "hatchgen-ramp" and doc["version"] == 1 and doc["file"] == "diffuse.png"
    assert doc["sampling"] == {"filter": "nearest", "wrap": "clamp-to-edge", "color_space": "linear",
                               "mipmaps": False}
    assert (doc["kind"], doc["width"], doc["bands"], doc["softness"]) == ("diffuse", 64, 3, 0.2)
    assert doc["thresholds"] == [0.333333, 0.666667]


def test_ramp_thresholds_and_name(tmp_path):
    assert main(["ramp", "--kind", "diffuse", "--bands", "3", "--threshold", "0.2,0.7", "--name", "d3",
                 "--out", str(tmp_path)]) == 0
    assert main(["ramp", "--kind", "edge", "--threshold", "0.25", "--width", "8", "--out", str(tmp_path)]) == 0
    assert json.loads((tmp_path / "d3.json").read_text())["thresholds"] == [0.2, 0.7]
    with Image.open(tmp_path / "edge.png") as im:
        assert np.asarray(im)[0].tolist() == [0, 0, 255, 255, 255, 255, 255, 255]


def test_help_texts_have_examples(capsys):
    for cmd in ("ramp", "atlas", "measure"):
        assert main([cmd, "--help"]) == 0
        out = capsys.readouterr().out
        assert "Examples:" in out and f"hatchgen {cmd}" in out
    assert main(["ramp", "--help"]) == 0
    out = capsys.readouterr().out
    assert "gradientMap" in out and "Godot" in out and "Unity" in out and "NEAREST" in out
    assert main(["measure", "--help"]) == 0
    out = capsys.readouterr().out
    assert "Exit codes:" in out and "3  not monotone" in out


@pytest.mark.parametrize("args, flag", [
    (["--kind", "toon"], "--kind"),
    (["--kind", "diffuse", "--width", "1"], "--width"),
    (["--kind", "diffuse", "--width", "9000"], "--width"),
    (["--kind", "diffuse", "--width", "abc"], "--width"),
    (["--kind", "diffuse", "--bands", "0"], "--bands"),
    (["--kind", "diffuse", "--bands", "300"], "--bands"),
    (["--kind", "specular", "--threshold", "1.2"], "--threshold"),
    (["--kind", "specular", "--threshold", "x"], "--threshold"),
    (["--kind", "diffuse", "--bands", "3", "--threshold", "0.7,0.2"], "--threshold"),
    (["--kind", "edge", "--softness", "2"], "--softness"),
    (["--kind", "edge", "--name", "../x"], "--name"),
    ([], "--kind"),
])
def test_ramp_bad_input(tmp_path, capsys, args, flag):
    out = tmp_path / "out"
    assert main(["ramp", *args, "--out", str(out)]) == 2
    one_error_line(capsys, flag)
    assert not out.exists()


def test_ramp_out_is_a_file(tmp_path, capsys):
    (tmp_path / "f").write_text("x")
    assert main(["ramp", "--kind", "edge", "--out", str(tmp_path / "f")]) == 2
    assert "is a file" in one_error_line(capsys, "--out")
    assert main(["ramp", "--kind", "edge", "--out", str(tmp_path / "f" / "sub")]) == 2
    assert "not a directory" in one_error_line(capsys, "--out")
    assert tree(tmp_path) == ["f"]


# ------------------------------------------------------------------ atlas

@pytest.fixture
def fast_tam(monkeypatch):
    """A stand-in generator so these CLI tests do not depend on the stroke renderer's speed."""
    mod = types.ModuleType("hatchgen.tam")

    def make_atlas(style, *, size=256, tones=5, targets=None, mips="strokes", seed=0, supersample=2, progress=False):
        from hatchgen.atlas import Atlas
        from hatchgen.mips import box_chain

        th = targets or tuple(np.linspace(0.04, 0.78, tones))
        ink = np.random.default_rng(seed).random((size, size))
        tiles = np.stack([np.where(ink < t, 0, 255) for t in th]).astype(np.uint8)
        mod.calls.append(dict(style=style, size=size, tones=tones, targets=targets, mips=mips, seed=seed,
                              supersample=supersample, progress=progress))
        return Atlas(levels=box_chain(tiles) if mips != "none" else (tiles,), style=style, targets=th, mips=mips,
                     seed=seed)

    mod.calls = []
    mod.make_atlas = make_atlas
    monkeypatch.setitem(sys.modules, "hatchgen.tam", mod)
    return mod


def test_atlas_cli_writes_the_contract(tmp_path, capsys, fast_tam):
    rc = main(["atlas", "--style", "bricks", "--size", "32", "--tones", "3", "--targets", "0.05,0.3,0.6",
               "--mips", "box", "--seed", "7", "--supersample", "3", "--name", "b", "--out", str(tmp_path)])
    assert rc == 0
    captured = capsys.readouterr()
    assert captured.out.strip() == str(tmp_path / "b.json")
    assert len(captured.err.strip().splitlines()) == 1 and "3 tones × 6 levels" in captured.err
    assert fast_tam.calls == [dict(style="bricks", size=32, tones=3, targets=(0.05, 0.3, 0.6), mips="box", seed=7,
                                   supersample=3, progress=False)]
    assert set(tree(tmp_path)) == {"b", "b.json", "b.ktx2", "b_strip.png"} | {
        f"b/tone{t}_level{lv}.png" for t in range(3) for lv in range(6)}
    assert main(["measure", str(tmp_path / "b.json")]) == 0


@pytest.mark.parametrize("args, flag", [
    (["--size", "0"], "--size"),
    (["--size", "100"], "--size"),
    (["--size", "16"], "--size"),
    (["--size", "8192"], "--size"),
    (["--size", "-64"], "--size"),
    (["--tones", "1"], "--tones"),
    (["--tones", "99"], "--tones"),
    (["--style", "hatch"], "--style"),
    (["--mips", "trilinear"], "--mips"),
    (["--seed", "-1"], "--seed"),
    (["--supersample", "0"], "--supersample"),
    (["--tones", "3", "--targets", "0.1,0.5,0.3"], "--targets"),
    (["--tones", "3", "--targets", "0.1,0.5,1.3"], "--targets"),
    (["--tones", "3", "--targets", "-0.1,0.5,0.7"], "--targets"),
    (["--tones", "3", "--targets", "0.1,0.5"], "--targets"),
    (["--tones", "3", "--targets", "a,b,c"], "--targets"),
    (["--name", "a/b"], "--name"),
    (["--size", "abc"], "--size"),
])
def test_atlas_bad_input(tmp_path, capsys, fast_tam, args, flag):
    out = tmp_path / "out"
    assert main(["atlas", *args, "--out", str(out)]) == 2
    msg = one_error_line(capsys, flag)
    assert "allowed" in msg or "Invalid value" in msg or "did you mean" in msg
    assert not out.exists() and fast_tam.calls == []


def test_atlas_style_suggestion(tmp_path, capsys, fast_tam):
    assert main(["atlas", "--style", "stiple", "--out", str(tmp_path / "o")]) == 2
    assert "did you mean 'stipple'" in one_error_line(capsys, "--style")


def test_atlas_out_is_a_file_or_unwritable(tmp_path, capsys, fast_tam):
    (tmp_path / "f").write_text("x")
    assert main(["atlas", "--size", "32", "--out", str(tmp_path / "f")]) == 2
    assert "is a file" in one_error_line(capsys, "--out")
    assert main(["atlas", "--size", "32", "--out", "/proc/hatchgen-test-out"]) == 2
    one_error_line(capsys, "--out")
    assert tree(tmp_path) == ["f"]


# ------------------------------------------------------------------ real processes

def run(*args, cwd):
    return subprocess.run([str(HATCHGEN), *args], cwd=cwd, capture_output=True, text=True, timeout=60)


@pytest.mark.parametrize("args, flag", [
    (["atlas", "--style", "crosshatch", "--size", "100", "--out", "out"], "--size"),
    (["atlas", "--tones", "4", "--targets", "0.5,0.4,0.6,0.7", "--out", "out"], "--targets"),
    (["ramp", "--kind", "rim", "--out", "out"], "--kind"),
    (["measure", "out/missing.json"], "no such atlas file"),
])
def test_subprocess_errors(tmp_path, args, flag):
    proc = run(*args, cwd=tmp_path)
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1 and flag in lines[0], proc.stderr
    assert "Traceback" not in proc.stderr and proc.stdout == ""
    assert tree(tmp_path) == []


def test_subprocess_corrupt_atlas_json(tmp_path):
    (tmp_path / "a.json").write_text('{"format": "hatchgen-atlas", "version": 1, "size": 64, "tones": 2}')
    proc = run("measure", "a.json", cwd=tmp_path)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr
    assert "a.json: missing key 'style'" in proc.stderr
    assert tree(tmp_path) == ["a.json"]


def test_real_atlas_byte_identical_across_processes(tmp_path):
    for d in ("a", "b"):
        proc = run("atlas", "--style", "crosshatch", "--size", "64", "--seed", "3", "--out", d, cwd=tmp_path)
        assert proc.returncode == 0, proc.stderr
    files_a, files_b = tree(tmp_path / "a"), tree(tmp_path / "b")
    assert files_a == files_b and len(files_a) == 4 + 5 * 7
    for rel in files_a:
        pa, pb = tmp_path / "a" / rel, tmp_path / "b" / rel
        if pa.is_file():
            assert pa.read_bytes() == pb.read_bytes(), rel
    proc = run("measure", "a/crosshatch.json", "--json", cwd=tmp_path)
    assert proc.returncode == 0 and json.loads(proc.stdout)["monotone"] is True

