"""Same inputs and seed -> byte-identical PNG, JSON and KTX2 files, across separate processes.

Each command runs twice, in two separate processes with separate (cold) caches, into two
directories; every file of the two trees must be byte-identical. A different seed must change
the bytes (so the comparison can fail), and PNGs carry no metadata chunks (no time, no text).
"""
from __future__ import annotations

import os
import struct
import subprocess
import sys
from pathlib import Path

import pytest

BIN = Path(sys.executable).parent
CORPUS = Path(__file__).resolve().parent / "corpus"
PNG_CHUNKS_ALLOWED = {b"IHDR", b"PLTE", b"IDAT", b"IEND"}


def _tree(root: Path) -> dict:
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


def _run_twice(tmp_path: Path, argv_for, *, cwd=None, sequential=False) -> tuple[dict, dict]:
    """Start the command for run a and run b (in parallel unless ``sequential``); return both trees."""
    trees, procs = [], []
    for tag in ("a", "b"):
        out = tmp_path / tag
        out.mkdir()
        env = {**os.environ, "HATCHGEN_CACHE": str(tmp_path / f"cache-{tag}")}
        argv = argv_for(out)
        proc = subprocess.Popen([str(BIN / argv[0]), *argv[1:]], env=env, cwd=cwd or out,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if sequential:
            proc.wait()
        procs.append(proc)
    for proc in procs:
        out, err = proc.communicate(timeout=120)
        assert proc.returncode == 0, err
    for tag in ("a", "b"):
        trees.append(_tree(tmp_path / tag))
    return trees[0], trees[1]


def _png_chunks(data: bytes) -> list:
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, kinds = 8, []
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        kinds.append(kind)
        pos += 12 + length
    return kinds


def _assert_identical(a: dict, b: dict, *, expect: set):
    assert a, "nothing was written"
    assert set(a) == set(b), f"different files: {sorted(set(a) ^ set(b))}"
    differ = sorted(k for k in a if a[k] != b[k])
    assert not differ, f"bytes differ between processes: {differ}"
    suffixes = {Path(k).suffix for k in a}
    assert expect <= suffixes, f"expected {expect} files, got {suffixes}"
    for name, data in a.items():
        if name.endswith(".png"):
            extra = set(_png_chunks(data)) - PNG_CHUNKS_ALLOWED
            assert not extra, f"{name} carries metadata chunks {extra}"


@pytest.mark.parametrize("style", ["crosshatch", "stipple", "bricks"])
def test_atlas_is_byte_identical_across_processes(tmp_path, style):
    argv = lambda out: ["hatchgen", "atlas", "--style", style, "--size", "64", "--seed", "7", "--out", str(out)]
    a, b = _run_twice(tmp_path, argv)
    _assert_identical(a, b, expect={".png", ".json", ".ktx2"})
    assert len([k for k in a if k.endswith(".png")]) == 5 * 7 + 1  # 5 tones × 64..1 levels + strip


def test_atlas_seed_changes_the_bytes(tmp_path):
    trees = []
    for seed in (7, 8):
        out = tmp_path / str(seed)
        subprocess.run([str(BIN / "hatchgen"), "atlas", "--size", "64", "--seed", str(seed), "--out", str(out)],
                       check=True, capture_output=True)
        trees.append(_tree(out))
    assert trees[0]["crosshatch.ktx2"] != trees[1]["crosshatch.ktx2"]
    assert trees[0]["crosshatch/tone2_level0.png"] != trees[1]["crosshatch/tone2_level0.png"]


@pytest.mark.parametrize("kind,extra", [("diffuse", ["--bands", "3", "--softness", "0.2"]),
                                        ("specular", ["--threshold", "0.6"]), ("edge", ["--width", "64"])])
def test_ramp_is_byte_identical_across_processes(tmp_path, kind, extra):
    argv = lambda out: ["hatchgen", "ramp", "--kind", kind, *extra, "--out", str(out)]
    a, b = _run_twice(tmp_path, argv)
    _assert_identical(a, b, expect={".png", ".json"})


@pytest.mark.parametrize("mode", ["rgba", "i16"])
def test_import_is_byte_identical_across_processes(tmp_path, mode):
    argv = lambda out: ["hatchgen", "import", str(CORPUS / "modes" / mode), "--name", "drawn", "--tones", "3",
                        "--out", str(out)]
    a, b = _run_twice(tmp_path, argv)
    _assert_identical(a, b, expect={".png", ".json", ".ktx2"})


@pytest.mark.parametrize("shader", ["penink", "toon", "basic"])
def test_render_is_byte_identical_across_processes(tmp_path, shader):
    """Run b starts after run a; a uses a cold atlas cache, b a cold one too (separate dirs)."""
    argv = lambda out: ["hatchrender", "render", "--shader", shader, "--size", "96x64", "--samples", "4",
                        "--out", str(out / "frame.png")]
    a, b = _run_twice(tmp_path, argv)
    _assert_identical(a, b, expect={".png"})


def test_render_from_warm_cache_matches_cold(tmp_path):
    """The second process reads the atlas back from the cache the first one wrote: same frame bytes."""
    env = {**os.environ, "HATCHGEN_CACHE": str(tmp_path / "cache")}
    frames = []
    for tag in ("cold", "warm"):
        out = tmp_path / f"{tag}.png"
        proc = subprocess.run([str(BIN / "hatchrender"), "render", "--shader", "penink", "--atlas", "stipple",
                               "--size", "96x64", "--out", str(out)], env=env, capture_output=True, text=True)
        assert proc.returncode == 0, proc.stderr
        frames.append(out.read_bytes())
    assert frames[0] == frames[1]
    assert len([p for p in (tmp_path / "cache").iterdir() if p.name.startswith("atlas-stipple")]) == 1
