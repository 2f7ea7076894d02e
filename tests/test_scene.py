"""renderer.scene: TOML -> validated dataclasses, defaults, errors naming [section].key, effects()."""
from __future__ import annotations

from pathlib import Path

import pytest

from hatchgen.errors import InputError
from renderer.scene import effects, load_scene, parse_scene

SCENES = sorted((Path(__file__).resolve().parents[1] / "assets" / "scenes").glob("*.toml"))


def test_empty_scene_is_penink_array_teapot(tmp_path):
    path = tmp_path / "empty.toml"
    path.write_text("")
    s = load_scene(path)
    assert (s.mesh.source, s.style.shader, s.style.mode, s.style.atlas) == ("teapot", "penink", "array", "crosshatch")
    default = load_scene(None)
    assert (default.mesh, default.style, default.output) == (s.mesh, s.style, s.output)
    assert effects(s) == {"SHADER_PENINK", "MODE_ARRAY", "FRAGMENT_LIGHTING", "HIGHLIGHTS", "SILHOUETTES",
                          "BLEND", "MIPMAP", "AA_EDGE", "MAPPING_SEAMLESS", "MAPPING_LEVEL"}   # pen-and-ink defaults to edge anti-aliasing


@pytest.mark.parametrize("data, message", [
    ({"style": {"shadr": "toon"}}, r"\[style\]\.shadr: unknown key \(did you mean 'shader'\?\)"),
    ({"stlye": {}}, r"\[stlye\]: unknown section \(did you mean \[style\]\?\)"),
    ({"style": {"shader": "phong"}}, r"\[style\]\.shader: 'phong' .*allowed: basic, toon, penink, wireframe, textured"),
    ({"style": {"highlights": "yes"}}, r"\[style\]\.highlights: 'yes' is not a boolean"),
    ({"material": {"shininess": -1}}, r"\[material\]\.shininess: -1 is out of range"),
    ({"material": {"diffuse": [1, 1]}}, r"\[material\]\.diffuse: \[1, 1\] is not a list of 3 numbers"),
    ({"output": {"size": [0, 10]}}, r"\[output\]\.size: 0 is out of range"),
    ({"output": {"samples": 3}}, r"\[output\]\.samples: 3 is not a sample count"),
    ({"style": {"atlas_size": 100}}, r"\[style\]\.atlas_size: 100 is not a power of two"),
    ({"style": {"tones": 1}}, r"\[style\]\.tones: 1 is out of range"),
    ({"style": {"filter": "aniso8"}}, r"\[style\]\.filter: 'aniso8' .*nearest, bilinear, trilinear, aniso4, aniso16"),
    ({"light": {"position": [0, 1, 0], "directional": [0, 1, 0]}}, r"both given"),
    ({"light": {"directional": [0, 0, 0]}}, r"\[light\]\.directional: .*zero length"),
    ({"camera": {"fov": float("nan")}}, r"\[camera\]\.fov: nan is not a finite number"),
    ({"style": {"atlas": "crosshatched"}}, r"\[style\]\.atlas: 'crosshatched' is not a known atlas"),
    ({"mesh": {"source": "cube"}}, r"\[mesh\]\.source: 'cube' is not a built-in mesh"),
])
def test_bad_values_name_the_key(data, message):
    with pytest.raises(InputError, match=message):
        parse_scene(data)


def test_paths_resolve_relative_to_the_scene_file(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "m.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    (tmp_path / "sub" / "a.json").write_text("{}")
    scene_file = tmp_path / "sub" / "s.toml"
    scene_file.write_text('[mesh]\nsource = "m.obj"\n[style]\natlas = "a.json"\n')
    s = load_scene(scene_file)
    assert s.mesh.source == str((tmp_path / "sub" / "m.obj").resolve())
    assert s.style.atlas == str((tmp_path / "sub" / "a.json").resolve())
    # replace keeps resolved paths valid
    assert s.replace(**{"style.shader": "toon"}).mesh.source == s.mesh.source
    (tmp_path / "t.toml").write_text('[mesh]\nsource = "missing.obj"\n')
    with pytest.raises(InputError, match=r"\[mesh\]\.source: .*missing\.obj' does not exist"):
        load_scene(tmp_path / "t.toml")


def test_bad_toml_and_missing_file(tmp_path):
    (tmp_path / "bad.toml").write_text("[style\n")
    with pytest.raises(InputError, match="not valid TOML"):
        load_scene(tmp_path / "bad.toml")
    with pytest.raises(InputError, match="does not exist"):
        load_scene(tmp_path / "nope.toml")


def test_replace_validates_and_overrides():
    s = parse_scene({})
    t = s.replace(**{"style.shader": "toon", "style.highlights": False, "light.position": [1, 2, 3]})
    assert t.style.shader == "toon" and t.light.position == (1.0, 2.0, 3.0) and s.style.shader == "penink"
    assert "HIGHLIGHTS" not in effects(t) and "SILHOUETTES" in effects(t) and "BLEND" not in effects(t)
    with pytest.raises(InputError, match=r"\[style\]\.mode"):
        s.replace(**{"style.mode": "tiles"})
    # uv_scale: a number becomes (u, v)
    assert s.replace(**{"style.uv_scale": 3}).style.uv_scale == (3.0, 3.0)


@pytest.mark.parametrize("changes, present, absent", [
    ({"style.shader": "basic"}, {"SHADER_BASIC", "HIGHLIGHTS"}, {"SILHOUETTES", "MIPMAP", "MODE_ARRAY"}),
    ({"style.mode": "seed"}, {"MODE_SEED", "MIPMAP"}, {"BLEND", "MODE_ARRAY"}),
    ({"style.blend": False, "output.samples": 0}, {"MODE_ARRAY"}, {"BLEND", "MSAA"}),
    ({"style.filter": "bilinear"}, set(), {"MIPMAP", "ANISOTROPY"}),
    ({"style.filter": "aniso16"}, {"MIPMAP", "ANISOTROPY"}, set()),
    ({"style.lighting": "vertex"}, set(), {"FRAGMENT_LIGHTING"}),
    ({"style.shader": "textured", "style.texture": "checker"}, {"CHECKER"}, {"MIPMAP", "HIGHLIGHTS"}),
    ({"style.shader": "wireframe"}, {"SHADER_WIREFRAME"}, {"HIGHLIGHTS", "SILHOUETTES", "FRAGMENT_LIGHTING"}),
])
def test_effects_follow_the_scene(changes, present, absent):
    fx = effects(parse_scene({}).replace(**changes))
    assert present <= fx and not (absent & fx)


@pytest.mark.parametrize("path", SCENES, ids=[p.name for p in SCENES])
def test_example_scenes_load(path):
    s = load_scene(path)
    assert s.style.shader in ("basic", "toon", "penink", "wireframe", "textured", "gooch")


def test_default_scene_file_exists_and_matches_issue_keys():
    names = {p.name for p in SCENES}
    assert {"teapot_penink.toml", "sphere_tone.toml"} <= names
    s = load_scene(SCENES[[p.name for p in SCENES].index("teapot_penink.toml")])
    assert s.output.size == (1024, 1024) and s.output.samples == 4 and s.style.mode == "array"
