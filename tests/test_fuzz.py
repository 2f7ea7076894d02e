"""Bounded fuzzing (hypothesis): scene files, CLI arguments, the mesh loader and the image loader.

Property everywhere: the result is a valid value or an InputError (exit code 2 on the CLI) —
never another exception, never a traceback. Budgets are small (max_examples 40-80, no deadline)
so the whole file stays well under 30 s; raise ``HATCHGEN_FUZZ_EXAMPLES`` for a longer run.
"""
from __future__ import annotations

import io
import json
import math
import os
import tempfile
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from hatchgen.errors import InputError

CORPUS = Path(__file__).resolve().parent / "corpus"
SCALE = float(os.environ.get("HATCHGEN_FUZZ_EXAMPLES", "1"))
FUZZ = dict(deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
            derandomize=os.environ.get("HATCHGEN_FUZZ_RANDOM") != "1")


def budget(n: int) -> int:
    return max(1, int(n * SCALE))


# ------------------------------------------------------------------ a tiny TOML writer
def toml_key(key: str) -> str:
    bare = key and all(c.isalnum() or c in "-_" for c in key) and key.isascii()
    return key if bare else json.dumps(key)


def toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # JSON string escapes are valid TOML basic-string escapes
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{toml_key(k)} = {toml_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(type(value))


def dump_toml(doc: dict) -> str:
    """``{section: {key: value}}`` (plus top-level scalars) -> TOML text.

    Examples
    --------
    >>> import tomllib
    >>> tomllib.loads(dump_toml({"camera": {"fov": 40, "x y": [1.0, "a"]}}))
    {'camera': {'fov': 40, 'x y': [1.0, 'a']}}
    """
    lines = [f"{toml_key(k)} = {toml_value(v)}" for k, v in doc.items() if not isinstance(v, dict)]
    for section, table in doc.items():
        if isinstance(table, dict):
            lines.append(f"[{toml_key(section)}]")
            lines += [f"{toml_key(k)} = {toml_value(v)}" for k, v in table.items()]
    return "\n".join(lines) + "\n"


def test_toml_writer_round_trips():
    import tomllib

    doc = {"a": {"b": [1, 2.5, "x\n\"y\""], "c d": True, "e": float("inf")}, "top": -3}
    assert tomllib.loads(dump_toml(doc)) == doc


# ------------------------------------------------------------------ scenes
def _scene_keys():
    import dataclasses

    from renderer.scene.sections import SECTIONS

    return {name: [f.name for f in dataclasses.fields(cls)] for name, cls in SECTIONS.items()}


scalars = st.one_of(
    st.booleans(), st.integers(-(2**63), 2**63 - 1), st.integers(-5, 5000),
    st.floats(allow_nan=True, allow_infinity=True), st.floats(-10, 10),
    st.text(max_size=12),
    st.sampled_from(["teapot", "sphere", "torus", "crosshatch", "stipple", "pencil", "penink", "toon", "basic",
                     "seed", "array", "vertex", "fragment", "trilinear", "strokes", "checker", "x.obj", "a.json",
                     "../atlases/escape_dotdot.json", "/etc/passwd", "", "../meshes/good.obj"]),
)
values = st.one_of(scalars, st.lists(scalars, max_size=4), st.lists(st.floats(-2, 20), min_size=2, max_size=3),
                   st.dictionaries(st.text(max_size=4), scalars, max_size=2))


@st.composite
def scene_docs(draw):
    keys = _scene_keys()
    doc = {}
    for section in draw(st.lists(st.sampled_from(sorted(keys)), max_size=6, unique=True)):
        valid = draw(st.lists(st.sampled_from(keys[section]), max_size=5, unique=True))
        table = {k: draw(values) for k in valid}
        if draw(st.integers(0, 4)) == 0:  # a junk key now and then
            table[draw(st.text(min_size=1, max_size=8))] = draw(values)
        doc[section] = table
    if draw(st.integers(0, 6)) == 0:  # a junk section or top-level value
        doc[draw(st.text(min_size=1, max_size=8))] = draw(st.one_of(values, st.just({})))
    return doc


@settings(max_examples=budget(80), **FUZZ)
@given(doc=scene_docs())
def test_fuzz_scene_files_give_a_scene_or_input_error(doc):
    from renderer.scene import Scene, load_scene

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "scene.toml"
        path.write_text(dump_toml(doc), encoding="utf-8")
        try:
            scene = load_scene(path)
        except InputError as exc:
            event("InputError")
            message = str(exc)
            assert message and "\n" not in message
            return
    event("Scene")
    assert isinstance(scene, Scene)
    w, h = scene.output.size
    assert 1 <= w <= 8192 and 1 <= h <= 8192
    assert all(math.isfinite(v) for v in (scene.camera.theta, scene.camera.phi, scene.camera.r, scene.camera.fov))


@settings(max_examples=budget(60), **FUZZ)
@given(text=st.one_of(st.text(max_size=200), st.binary(max_size=200).map(lambda b: b.decode("latin-1"))))
def test_fuzz_scene_text_gives_a_scene_or_input_error(text):
    from renderer.scene import Scene, load_scene

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "scene.toml"
        path.write_bytes(text.encode("utf-8", "surrogatepass"))
        try:
            assert isinstance(load_scene(path), Scene)
        except InputError as exc:
            assert "\n" not in str(exc)


# ------------------------------------------------------------------ CLI arguments (in-process: same code path)
def _pick(draw, valid, invalid):
    """A valid value three times in four, else an invalid one."""
    return draw(valid) if draw(st.integers(0, 3)) else draw(invalid)


JUNK = st.sampled_from(["", "abc", "nan", "inf", "-1", "1e309", "0x10", "1,2,", " ", "\u00e9"])


@st.composite
def atlas_args(draw):
    options = {
        "--style": (st.sampled_from(["crosshatch", "stipple", "bricks"]), st.sampled_from(["crosshach", "CROSSHATCH"])),
        "--size": (st.sampled_from(["32", "64"]), st.sampled_from(["48", "0", "-32", "8192", "16", "3e1"])),
        "--tones": (st.integers(2, 8).map(str), st.integers(-3, 40).map(str)),
        "--mips": (st.sampled_from(["strokes", "box", "none"]), st.sampled_from(["bx", "STROKES"])),
        "--seed": (st.integers(0, 2**63 - 1).map(str), st.integers(-2**70, 2**70).map(str)),
        "--supersample": (st.integers(1, 3).map(str), st.integers(-2, 12).map(str)),
        "--targets": (st.just("0.05,0.2,0.4,0.6,0.8"),
                      st.lists(st.floats(-0.5, 1.5), max_size=6).map(lambda v: ",".join(map(repr, v)))),
        "--name": (st.sampled_from(["n", "ok_name"]), st.sampled_from(["../up", "a/b", ".hidden", "x" * 300])),
    }
    chosen = draw(st.lists(st.sampled_from(sorted(options)), max_size=5, unique=True))
    args = []
    for flag in chosen:
        args += [flag, _pick(draw, options[flag][0], st.one_of(options[flag][1], JUNK))]
    if "--size" not in chosen:
        args += ["--size", "32"]
    tail = draw(st.integers(0, 15))
    if tail == 0:
        args.append("--tones")  # a flag missing its value
    elif tail == 1:
        args += ["--bogus", "1"]  # an unknown flag
    return args


@st.composite
def ramp_args(draw):
    options = {
        "--kind": (st.sampled_from(["diffuse", "specular", "edge"]), st.sampled_from(["difuse", "Edge"])),
        "--width": (st.integers(2, 512).map(str), st.integers(-3, 10**6).map(str)),
        "--bands": (st.integers(1, 6).map(str), st.integers(-3, 1000).map(str)),
        "--threshold": (st.floats(0, 1).map(repr), st.floats(allow_nan=True).map(repr)),
        "--softness": (st.floats(0, 1).map(repr), st.floats(allow_nan=True).map(repr)),
        "--name": (st.sampled_from(["r", "ok"]), st.sampled_from(["../up", "", "a/b"])),
    }
    chosen = draw(st.lists(st.sampled_from(sorted(options)), max_size=5, unique=True))
    args = ["--kind", "diffuse"] if "--kind" not in chosen else []
    for flag in chosen:
        args += [flag, _pick(draw, options[flag][0], st.one_of(options[flag][1], JUNK))]
    return args


def _cli_exit(args, tmp_path):
    from hatchgen.cli import main

    out = tmp_path / f"out{len(list(tmp_path.iterdir()))}"
    return main([*args, "--out", str(out)]), out


def _check_cli(command, args, tmp_path, capsys, written):
    """Exit 0 with every ``written`` glob present, or exit 2 with one stderr line and no files left."""
    code, out = _cli_exit([command, *args], tmp_path)
    _, err = capsys.readouterr()
    event(f"exit {code}")
    assert code in (0, 2), err
    if code == 2:
        assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
        assert not out.exists() or not any(out.iterdir()), "a failed run left files"
    else:
        assert all(any(out.glob(pattern)) for pattern in written)


@settings(max_examples=budget(50), **FUZZ)
@given(args=atlas_args())
def test_fuzz_atlas_cli_exits_0_or_2(args, tmp_path, capsys):
    _check_cli("atlas", args, tmp_path, capsys, ("*.json", "*.ktx2"))


@settings(max_examples=budget(60), **FUZZ)
@given(args=ramp_args())
def test_fuzz_ramp_cli_exits_0_or_2(args, tmp_path, capsys):
    _check_cli("ramp", args, tmp_path, capsys, ("*.png", "*.json"))


# ------------------------------------------------------------------ mesh loader
SEED_MESHES = {ext: (CORPUS / "meshes" / f"good{ext}").read_bytes() for ext in (".obj", ".ply", ".stl", ".off", ".glb")}


@st.composite
def mutated(draw, seeds: dict):
    ext = draw(st.sampled_from(sorted(seeds)))
    data = bytearray(seeds[ext])
    for _ in range(draw(st.integers(0, 6))):
        op = draw(st.sampled_from(["flip", "cut", "insert", "delete", "digit"]))
        pos = draw(st.integers(0, max(0, len(data) - 1)))
        if op == "flip" and data:
            data[pos] ^= 1 << draw(st.integers(0, 7))
        elif op == "cut":
            del data[pos:]
        elif op == "insert":
            data[pos:pos] = draw(st.binary(min_size=1, max_size=8))
        elif op == "delete":
            del data[pos:pos + draw(st.integers(1, 16))]
        elif op == "digit" and data:
            data[pos] = ord(draw(st.sampled_from("0123456789-.eE nai")))
    return ext, bytes(data)


mesh_inputs = st.one_of(mutated(SEED_MESHES),
                        st.tuples(st.sampled_from(sorted(SEED_MESHES)), st.binary(max_size=600)))


@settings(max_examples=budget(80), **FUZZ)
@given(case=mesh_inputs)
def test_fuzz_mesh_loader_gives_a_mesh_or_input_error(case, tmp_path):
    from renderer.meshes import Mesh, load_mesh

    ext, data = case
    path = tmp_path / f"fuzz{ext}"
    path.write_bytes(data)
    try:
        mesh = load_mesh(str(path))
    except InputError as exc:
        event("InputError")
        assert "\n" not in str(exc)
        return
    event("Mesh")
    assert isinstance(mesh, Mesh)
    assert np.isfinite(mesh.positions).all() and np.isfinite(mesh.normals).all() and np.isfinite(mesh.uv).all()
    assert mesh.faces.min() >= 0 and mesh.faces.max() < len(mesh.positions)
    assert np.allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-6)


# ------------------------------------------------------------------ image loader used by import
def _image_seeds() -> dict:
    from PIL import Image

    rng = np.random.default_rng(5)
    gray = np.where(rng.random((32, 32)) < 0.4, 0, 255).astype(np.uint8)
    out = {}
    for fmt, ext in (("PNG", ".png"), ("JPEG", ".jpg")):
        buf = io.BytesIO()
        Image.fromarray(gray).save(buf, format=fmt)
        out[ext] = buf.getvalue()
    return out


SEED_IMAGES = _image_seeds()
GOOD_TONE = CORPUS / "modes" / "rgba" / "tone0.png"
image_inputs = st.one_of(mutated(SEED_IMAGES), st.tuples(st.sampled_from(sorted(SEED_IMAGES)), st.binary(max_size=300)))


@settings(max_examples=budget(60), **FUZZ)
@given(case=image_inputs)
def test_fuzz_import_gives_an_atlas_or_input_error(case, tmp_path):
    from hatchgen.atlas import Atlas
    from hatchgen.handdrawn import import_tones

    ext, data = case
    path = tmp_path / f"fuzz{ext}"
    path.write_bytes(data)
    try:
        atlas, report = import_tones([str(GOOD_TONE), str(path)], tones=2, size=32)
    except InputError as exc:
        event("InputError")
        assert "\n" not in str(exc)
        return
    event("Atlas")
    assert isinstance(atlas, Atlas) and atlas.tones == 2
    assert all(np.asarray(level).dtype == np.uint8 for level in atlas.levels)
