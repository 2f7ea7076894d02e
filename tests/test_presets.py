"""Presets: names, seed keys, paths, the on-disk cache (hits, misses, damage, concurrency)."""
from __future__ import annotations

import json
import subprocess
import sys
import textwrap
import types
from pathlib import Path

import numpy as np
import pytest

from hatchgen import presets
from hatchgen.atlas import Atlas
from hatchgen.errors import InputError
from hatchgen.io.png_json import read_atlas, write_atlas
from hatchgen.mips import box_chain
from hatchgen.ramps import make_ramp

FAKE_TAM = '''
import numpy as np
from hatchgen.atlas import Atlas
from hatchgen.mips import box_chain
GENERATOR_VERSION = "fake-1"
CALLS = []
def make_atlas(style, *, size=256, tones=5, targets=None, mips="strokes", seed=0, supersample=2, progress=False):
    import time
    CALLS.append((style, size, tones, mips, seed))
    time.sleep(DELAY)
    rng = np.random.default_rng(seed)
    ink = rng.random((size, size))
    th = np.linspace(0.02, 0.8, tones)
    tiles = np.stack([np.where(ink < t, 0, 255) for t in th]).astype(np.uint8)
    levels = box_chain(tiles) if mips != "none" else (tiles,)
    return Atlas(levels=levels, style=style, targets=tuple(th), mips=mips, seed=seed)
'''


def fake_tam_module(delay=0.0):
    mod = types.ModuleType("hatchgen.tam")
    exec(FAKE_TAM.replace("DELAY", repr(delay)), mod.__dict__)
    return mod


@pytest.fixture
def fake_tam(monkeypatch):
    mod = fake_tam_module()
    monkeypatch.setitem(sys.modules, "hatchgen.tam", mod)
    return mod


def test_generated_preset_is_cached(fake_tam, tmp_path):
    before = len(presets.GENERATED)
    a = presets.load_atlas("stipple", size=32, tones=3, seed=4, cache_dir=tmp_path)
    assert len(presets.GENERATED) == before + 1 and presets.GENERATED[-1].startswith("atlas-stipple-32-")
    b = presets.load_atlas("stipple", size=32, tones=3, seed=4, cache_dir=tmp_path)
    assert len(presets.GENERATED) == before + 1 and len(fake_tam.CALLS) == 1
    for la, lb in zip(a.levels, b.levels):
        np.testing.assert_array_equal(la, lb)
    entries = [p.name for p in tmp_path.iterdir()]
    assert entries == [presets.GENERATED[-1]]
    assert sorted(p.name for p in (tmp_path / entries[0]).iterdir()) == ["stipple", "stipple.json", "stipple.ktx2",
                                                                        "stipple_strip.png"]
    presets.load_atlas("stipple", size=32, tones=3, seed=5, cache_dir=tmp_path)  # other parameters: a miss
    presets.load_atlas("stipple", size=32, tones=3, seed=4, mips="box", cache_dir=tmp_path)
    assert len(presets.GENERATED) == before + 3 and len(list(tmp_path.iterdir())) == 3


def test_cache_key_depends_on_every_parameter_and_generator_version(fake_tam, monkeypatch):
    base = dict(size=64, tones=5, mips="strokes", seed=0)
    key = presets.atlas_key("crosshatch", **base)
    for change in ({"size": 128}, {"tones": 4}, {"mips": "box"}, {"seed": 1}):
        assert presets.atlas_key("crosshatch", **{**base, **change}) != key
    assert presets.atlas_key("bricks", **base) != key
    monkeypatch.setattr(fake_tam, "GENERATOR_VERSION", "fake-2")
    assert presets.atlas_key("crosshatch", **base) != key


def test_env_cache_dir_and_damaged_entry(fake_tam, tmp_path, monkeypatch):
    monkeypatch.setenv("HATCHGEN_CACHE", str(tmp_path / "env-cache"))
    presets.load_atlas("bricks", size=32, tones=2)
    (entry,) = (tmp_path / "env-cache").iterdir()
    (entry / "bricks.json").write_text("{broken")
    before = len(presets.GENERATED)
    atlas = presets.load_atlas("bricks", size=32, tones=2)
    assert len(presets.GENERATED) == before + 1 and atlas.tones == 2
    assert read_atlas(entry / "bricks.json").tones == 2  # the entry was repaired


def test_cache_follows_xdg_cache_home_and_hatchgen_cache_wins(fake_tam, tmp_path, monkeypatch):
    monkeypatch.delenv("HATCHGEN_CACHE", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    presets.load_atlas("bricks", size=32, tones=2)
    assert presets.cache_root() == tmp_path / "xdg" / "hatchgen"
    assert len(list((tmp_path / "xdg" / "hatchgen").iterdir())) == 1
    monkeypatch.setenv("HATCHGEN_CACHE", str(tmp_path / "mine"))
    assert presets.cache_root() == tmp_path / "mine"
    presets.load_atlas("bricks", size=32, tones=2)
    assert len(list((tmp_path / "mine").iterdir())) == 1
    monkeypatch.delenv("HATCHGEN_CACHE")
    monkeypatch.setenv("XDG_CACHE_HOME", "relative/cache")  # the XDG spec: a relative value is ignored
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert presets.cache_root() == tmp_path / "home" / ".cache" / "hatchgen"


def test_seed_keys_and_handdrawn(fake_tam, tmp_path, monkeypatch):
    atlas = presets.load_atlas("o", size=32, tones=2, cache_dir=tmp_path)
    assert fake_tam.CALLS[-1][0] == "crosshatch" and atlas.style == "crosshatch"
    presets.load_atlas("u", size=32, tones=2, cache_dir=tmp_path)
    assert fake_tam.CALLS[-1][0] == "bricks"
    hand = tmp_path / "hand"
    tiles = np.full((6, 8, 8), 255, np.uint8)
    for t in range(6):
        tiles[t, :, :t] = 0
    write_atlas(Atlas(levels=box_chain(tiles), style="handdrawn", targets=tuple(np.arange(6) / 8), mips="box",
                      seed=0, name="pencil"), hand)
    monkeypatch.setattr(presets, "handdrawn_dir", lambda: hand)
    for spec in ("pencil", "p"):
        got = presets.load_atlas(spec, size=512)
        assert got.style == "handdrawn" and got.tones == 6 and got.size == 8
    with pytest.raises(InputError, match="hand-drawn set 'comic' is not installed"):
        presets.load_atlas("i")


def test_handdrawn_dir_is_in_the_repo():
    assert presets.handdrawn_dir() == Path(__file__).resolve().parents[1] / "assets" / "atlases" / "handdrawn"


def test_path_spec(tmp_path):
    tiles = np.full((2, 8, 8), 255, np.uint8)
    tiles[1, ::2] = 0
    path = write_atlas(Atlas(levels=(tiles,), style="stipple", targets=(0, 0.5), mips="none", seed=0), tmp_path)
    assert presets.load_atlas(str(path)).tones == 2
    assert presets.load_atlas(path).tones == 2
    with pytest.raises(InputError, match="no such atlas file"):
        presets.load_atlas(str(tmp_path / "missing.json"))


@pytest.mark.parametrize("spec, hint", [("crosshach", "crosshatch"), ("stiple", "stipple"), ("pencl", "pencil"),
                                        ("zzz", None)])
def test_unknown_spec_lists_allowed_and_suggests(spec, hint):
    with pytest.raises(InputError) as exc:
        presets.load_atlas(spec, what="[style].atlas")
    msg = str(exc.value)
    assert msg.startswith("[style].atlas:") and "crosshatch, stipple, bricks, pencil, comic" in msg
    assert (f"did you mean '{hint}'" in msg) if hint else ("did you mean" not in msg)


def test_load_ramp_cached(tmp_path):
    before = len(presets.GENERATED)
    ramp = presets.load_ramp("diffuse", bands=3, width=64, cache_dir=tmp_path)
    np.testing.assert_array_equal(ramp, make_ramp("diffuse", bands=3, width=64))
    again = presets.load_ramp("diffuse", bands=3, width=64, cache_dir=tmp_path)
    np.testing.assert_array_equal(ramp, again)
    assert len(presets.GENERATED) == before + 1
    # same canonical parameters spelled differently: a hit
    presets.load_ramp("diffuse", bands=3, width=64, threshold=[1 / 3, 2 / 3], cache_dir=tmp_path)
    assert len(presets.GENERATED) == before + 1
    (npy,) = tmp_path.glob("ramp-diffuse-*.npy")
    npy.write_bytes(b"garbage")
    np.testing.assert_array_equal(presets.load_ramp("diffuse", bands=3, width=64, cache_dir=tmp_path), ramp)
    assert len(presets.GENERATED) == before + 2
    with pytest.raises(InputError, match="^softness:"):
        presets.load_ramp("edge", softness=3, cache_dir=tmp_path)


def test_two_processes_generating_the_same_entry(tmp_path):
    script = textwrap.dedent(f"""
        import sys, types, json
        mod = types.ModuleType("hatchgen.tam")
        exec({FAKE_TAM.replace("DELAY", "0.8")!r}, mod.__dict__)
        sys.modules["hatchgen.tam"] = mod
        from hatchgen import presets
        a = presets.load_atlas("crosshatch", size=64, tones=4, seed=9, cache_dir=sys.argv[1])
        print(json.dumps({{"generated": presets.GENERATED, "dark": a.darkness()[:, 0].round(6).tolist()}}))
    """)
    procs = [subprocess.Popen([sys.executable, "-c", script, str(tmp_path)], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) for _ in range(2)]
    results = [p.communicate(timeout=60) for p in procs]
    assert [p.returncode for p in procs] == [0, 0], [r[1] for r in results]
    docs = [json.loads(out) for out, _ in results]
    assert docs[0]["dark"] == docs[1]["dark"]
    assert all(len(d["generated"]) == 1 for d in docs)  # both missed the cache: the writes really raced
    entries = list(tmp_path.iterdir())
    assert len(entries) == 1 and not entries[0].name.startswith(".")  # one entry, no temporary leftovers
    assert read_atlas(entries[0] / "crosshatch.json").tones == 4


def test_threshold_textures_are_cached_by_atlas_content(tmp_path):
    """A threshold texture is built once per atlas and calibration (the bilinear one takes seconds)."""
    import numpy as np

    from hatchgen import presets
    from hatchgen.tam import make_atlas

    atlas = make_atlas("bricks", size=32)
    start = len(presets.GENERATED)
    first = presets.load_threshold(atlas, cache_dir=tmp_path)
    again = presets.load_threshold(atlas, cache_dir=tmp_path)
    assert len(presets.GENERATED) == start + 1                       # the second call read the file
    assert all(np.array_equal(a, b) for a, b in zip(first, again))
    other = presets.load_threshold(make_atlas("bricks", size=32, seed=1), cache_dir=tmp_path)
    assert len(presets.GENERATED) == start + 2 and not np.array_equal(other[0], first[0])  # content-keyed
    (cached,) = [p for p in tmp_path.iterdir() if p.name.startswith(presets.GENERATED[start])]
    cached.write_bytes(b"not an npz")                                # a corrupt entry is rebuilt, not trusted
    rebuilt = presets.load_threshold(atlas, cache_dir=tmp_path)
    assert len(presets.GENERATED) == start + 3 and np.array_equal(rebuilt[0], first[0])
