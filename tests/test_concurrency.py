"""Two processes generating the same preset into the same cache at once both succeed, leaving one valid entry.

Both processes import hatchgen first, then wait for a "go" file so the generation itself overlaps
(checked: both report a cache miss, i.e. both really generated). Afterwards the cache holds exactly
one entry for the key, no temporary leftovers, and the entry reads back (read_atlas, and
load_atlas as a cache hit) equal to what each process got.
"""
from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

WORKER = r"""
import hashlib, json, os, sys, time
from pathlib import Path
import numpy as np
from hatchgen import presets
go = Path(sys.argv[1])
while not go.exists():
    time.sleep(0.002)
kind = sys.argv[2]
if kind == "atlas":
    atlas = presets.load_atlas("crosshatch", size=int(sys.argv[3]), tones=5, mips="strokes", seed=3)
    digest = hashlib.sha256(b"".join(np.ascontiguousarray(l).tobytes() for l in atlas.levels)).hexdigest()
else:
    ramp = presets.load_ramp("diffuse", width=256, bands=3)
    digest = hashlib.sha256(ramp.tobytes()).hexdigest()
print(json.dumps({"generated": list(presets.GENERATED), "digest": digest}))
"""


def _race(tmp_path: Path, cache: Path, *args) -> list:
    go = tmp_path / f"go-{time.monotonic_ns()}"
    env = {**os.environ, "HATCHGEN_CACHE": str(cache)}
    procs = [subprocess.Popen([sys.executable, "-c", WORKER, str(go), *args], env=env, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) for _ in range(2)]
    time.sleep(0.8)  # both have imported hatchgen and are polling
    go.write_text("go")
    results = []
    for proc in procs:
        out, err = proc.communicate(timeout=120)
        assert proc.returncode == 0, err
        results.append(json.loads(out))
    return results


def _digest(atlas) -> str:
    return hashlib.sha256(b"".join(np.ascontiguousarray(l).tobytes() for l in atlas.levels)).hexdigest()


@pytest.mark.parametrize("round_", range(2))
def test_two_processes_same_atlas_same_cache(tmp_path, round_):
    from hatchgen.io.png_json import read_atlas
    from hatchgen.presets import GENERATED, atlas_key, load_atlas

    cache = tmp_path / "cache"
    results = _race(tmp_path, cache, "atlas", "256")
    key = atlas_key("crosshatch", size=256, tones=5, mips="strokes", seed=3)
    assert all(r["generated"] == [key] for r in results), results  # both missed: a real race
    assert results[0]["digest"] == results[1]["digest"]
    entries = sorted(p.name for p in cache.iterdir())
    assert entries == [key], f"cache holds {entries}"  # one entry, no temp dirs left behind
    atlas = read_atlas(cache / key / "crosshatch.json")
    assert _digest(atlas) == results[0]["digest"]
    before = len(GENERATED)
    again = load_atlas("crosshatch", size=256, tones=5, mips="strokes", seed=3, cache_dir=cache)
    assert len(GENERATED) == before, "the entry was not accepted as a cache hit"
    assert _digest(again) == results[0]["digest"]


def test_two_processes_same_ramp_same_cache(tmp_path):
    from hatchgen.presets import load_ramp

    cache = tmp_path / "cache"
    results = _race(tmp_path, cache, "ramp")
    assert results[0]["digest"] == results[1]["digest"]
    entries = sorted(p.name for p in cache.iterdir())
    assert len(entries) == 1 and entries[0].endswith(".npy"), entries
    ramp = np.load(cache / entries[0], allow_pickle=False)
    assert hashlib.sha256(ramp.tobytes()).hexdigest() == results[0]["digest"]
    assert np.array_equal(load_ramp("diffuse", width=256, bands=3, cache_dir=cache), ramp)


def test_two_cli_processes_write_the_same_atlas_dir_at_once(tmp_path):
    """Two `hatchgen atlas` runs into the same --out: both exit 0, the result is complete and valid."""
    from hatchgen.io.png_json import read_atlas

    bin_dir = Path(sys.executable).parent
    out = tmp_path / "out"
    argv = [str(bin_dir / "hatchgen"), "atlas", "--size", "128", "--out", str(out)]
    procs = [subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for _ in range(2)]
    for proc in procs:
        _, err = proc.communicate(timeout=120)
        assert proc.returncode == 0, err
    atlas = read_atlas(out / "crosshatch.json")
    assert atlas.size == 128 and atlas.tones == 5
    assert sorted(p.name for p in out.iterdir()) == ["crosshatch", "crosshatch.json", "crosshatch.ktx2",
                                                     "crosshatch_strip.png"]
