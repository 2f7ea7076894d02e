"""The bad-input corpus: every case runs the real console script in a subprocess.

For each case (one test id per row of :data:`CASES`): the exit code is 2 (or 0 for the
inputs that must render or import anyway); on failure stderr is exactly one non-empty line that
names the input, there is no traceback, nothing is printed on stdout, no file is created and the
pre-existing outputs (sentinel files in the working directory) are byte-identical afterwards;
the corpus itself is never modified. Cases are documented in tests/corpus/README.md; the files are
made by tests/corpus/make_corpus.py and tests/corpus/make_images.py.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

BIN = Path(sys.executable).parent
CORPUS = Path(__file__).resolve().parent / "corpus"
ROOT = os.geteuid() == 0 if hasattr(os, "geteuid") else False
SENTINEL = b"pre-existing output: must survive a failed run\n"
#: outputs a failed run could clobber; each case starts with these present and they must survive
PREEXISTING = ("out/crosshatch.json", "out/crosshatch_strip.png", "out/crosshatch.ktx2", "out/diffuse.png",
               "out/diffuse.json", "out/x.json", "out/x_strip.png", "out.png")
#: a leaked internal error in a message is not an actionable message
INTERNAL = ("Traceback", "ModuleNotFoundError", "No module named", "AttributeError", "KeyError", "TypeError:")


@dataclass
class Case:
    id: str
    argv: list                 # program name first; "{C}" = corpus dir, "{T}" = the case's temp dir
    names: str                 # must appear in the message: the input (flag, key or file name); "a|b": either
    code: int = 2
    setup: object = None       # setup(T) prepares extra files in the temp dir
    env: dict = field(default_factory=dict)
    creates: tuple = ()        # code 0: files (relative to T) that must be written
    xfail: str = ""            # reason naming the module owner (strict)
    inproc: bool = False       # a variant of a subprocess case: run main(argv) in this process (fast)


def _write(path: Path, data: bytes = b"x") -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)


def _copy_atlas(t: Path) -> None:
    dst = t / "atl"
    dst.mkdir()
    for name in ("good.json", "good.ktx2", "good_strip.png"):
        shutil.copy(CORPUS / "atlases" / name, dst / name)
    shutil.copytree(CORPUS / "atlases" / "good", dst / "good")


def _copy_tones(t: Path) -> None:
    shutil.copytree(CORPUS / "modes" / "rgba", t / "src")
    _write(t / "src" / "x_strip.png", (CORPUS / "modes" / "rgba" / "tone0.png").read_bytes())


def _sparse_mesh(t: Path) -> None:
    """A sparse OBJ just over renderer.meshes.load.MAX_FILE_BYTES (no disk space used)."""
    from renderer.meshes.load import MAX_FILE_BYTES

    path = t / "huge.obj"
    with open(path, "wb") as fh:
        fh.write(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
        fh.truncate(MAX_FILE_BYTES + 1)


def _file_named(name):
    return lambda t: _write(t / name, b"a regular file\n")


def _dir_named(name):
    return lambda t: (t / name).mkdir()


HG, HR = "hatchgen", "hatchrender"
ATLAS = [HG, "atlas", "--size", "32", "--tones", "2", "--mips", "none", "--out", "{T}/out"]
RAMP = [HG, "ramp", "--kind", "diffuse", "--out", "{T}/out"]
RENDER = [HR, "render", "--size", "32x32", "--samples", "0", "--shader", "basic"]
PENINK = [HR, "render", "--size", "32x32", "--samples", "0", "--shader", "penink", "--atlas"]
IMPORT = [HG, "import", "--name", "x", "--tones", "2", "--size", "32", "--out", "{T}/out"]
GOOD_PNG = "{C}/images/mixed/tone0.png"
M = "{C}/meshes/"
S = "{C}/scenes/"
A = "{C}/atlases/"
I = "{C}/images/"
OUT = ["--out", "{T}/out.png"]

SCENE_INPROC = {"syntax_value.toml", "wrong_type_vector.toml", "bad_samples.toml", "zero_size.toml",
                "nan_value.toml", "bad_shader.toml"}
JSON_INPROC = {"escape_nested.json", "wrong_tones.json", "top_level_list.json", "binary.json"}

CASES = [
    # ---- meshes (hatchrender render --mesh FILE)
    *[Case(f"mesh-{name}", RENDER + ["--mesh", M + name] + OUT, name) for name in (
        "empty.obj", "truncated.obj", "truncated.ply", "truncated.stl", "truncated.glb", "garbage.obj",
        "faces_past_end.obj", "no_faces.obj", "nan_vertex.obj", "directory.obj")],
    *[Case(f"mesh-{name}", RENDER + ["--mesh", M + name] + OUT, name, inproc=True) for name in (
        "empty.ply", "empty.stl", "empty.glb", "empty.off", "whitespace.obj", "truncated.off", "garbage.stl",
        "text.glb", "faces_past_end.off", "faces_past_end.ply", "no_faces.ply", "all_degenerate.obj",
        "inf_vertex.obj", "nan_vertex.stl", "cube.xyz")],
    Case("mesh-missing", RENDER + ["--mesh", "{T}/no_such.obj"] + OUT, "no_such.obj"),
    Case("mesh-over-size-limit", RENDER + ["--mesh", "{T}/huge.obj"] + OUT, "huge.obj", setup=_sparse_mesh),
    # these are odd but valid meshes: they must render
    *[Case(f"mesh-renders-{name}", RENDER + ["--mesh", M + name, "--out", "{T}/r.png"], name, code=0,
           creates=("r.png",)) for name in ("nonmanifold.obj", "selfintersecting.obj", "good.glb", "good.ply")],
    # ---- images (hatchgen import): each bad file next to a good one
    *[Case(f"image-{name}", IMPORT + [GOOD_PNG, I + name], name) for name in (
        "corrupt.png", "truncated.png", "empty.png", "zero.png", "thin.png", "bomb.png",
        "animated.gif", "notes.png", "notes.txt")],
    Case("image-folder-with-one", IMPORT + [I + "one"], "one"),
    Case("image-folder-with-none", IMPORT + [I + "none"], "none"),
    Case("image-mixed-sizes", IMPORT + [I + "mixed"], "mixed"),
    Case("image-missing", IMPORT + [GOOD_PNG, "{T}/no_such.png"], "no_such.png"),
    # these modes are supported: 16-bit, palette, CMYK (JPEG), RGBA must import
    *[Case(f"image-imports-{mode}", [HG, "import", "{C}/modes/" + mode, "--name", "m", "--tones", "3",
                                     "--out", "{T}/imp"], mode, code=0, creates=("imp/m.json", "imp/m.ktx2"))
      for mode in ("i16", "palette", "cmyk", "rgba")],
    # ---- scene files
    *[Case(f"scene-{name}", [HR, "render", S + name] + OUT, names, inproc=name in SCENE_INPROC)
      for name, names in (
        ("syntax_error.toml", "syntax_error.toml"), ("syntax_value.toml", "syntax_value.toml"),
        ("unknown_key.toml", "did you mean 'shader'"), ("unknown_section.toml", "did you mean [camera]"),
        ("wrong_type.toml", "[camera].fov"), ("wrong_type_vector.toml", "[material].diffuse"),
        ("out_of_range.toml", "[camera].fov"), ("bad_samples.toml", "[output].samples"),
        ("zero_size.toml", "[output].size"), ("nan_value.toml", "[camera].r"),
        ("bad_shader.toml", "[style].shader"), ("missing_mesh.toml", "no_such_mesh.obj"),
        ("bad_mesh_ref.toml", "garbage.obj"), ("not_utf8.toml", "not_utf8.toml"),
        ("escape_atlas.toml", "../x.png"))],
    Case("scene-missing", [HR, "render", "{T}/no_such.toml"] + OUT, "no_such.toml"),
    Case("scene-is-a-directory", [HR, "render", "{T}/dir.toml"] + OUT, "dir.toml", setup=_dir_named("dir.toml")),
    Case("scene-renders-nonmanifold", [HR, "render", S + "nonmanifold.toml", "--out", "{T}/r.png"],
         "nonmanifold", code=0, creates=("r.png",)),
    # ---- atlas JSON files: references must stay inside the JSON's folder
    *[Case(f"atlas-json-{name}", [HG, "measure", A + name], names, inproc=name in JSON_INPROC)
      for name, names in (
        ("escape_dotdot.json", "../x.png"), ("escape_absolute.json", "/etc/hostname"),
        ("escape_nested.json", "good/../../x.png"), ("missing_level.json", "tone9_level0.png"),
        ("wrong_format.json", "wrong_format.json"), ("wrong_tones.json", "wrong_tones.json"),
        ("not_json.json", "not_json.json"), ("top_level_list.json", "top_level_list.json"),
        ("binary.json", "binary.json"))],
    Case("atlas-json-missing", [HG, "measure", "{T}/no_such.json"], "no_such.json"),
    Case("atlas-json-is-a-directory", [HG, "measure", "{T}/d.json"], "d.json", setup=_dir_named("d.json")),
    Case("render-atlas-escape", PENINK + [A + "escape_dotdot.json"] + OUT, "../x.png"),
    Case("render-atlas-unknown", PENINK + ["crosshach"] + OUT, "crosshach"),
    # ---- CLI arguments out of range
    *[Case(f"atlas-arg-{flag.strip('-')}-{value}", ATLAS + [flag, value], flag, inproc=k > 1)
      for k, (flag, value) in enumerate((
        ("--size", "100"), ("--size", "0"), ("--size", "8192"), ("--tones", "1"), ("--tones", "99"),
        ("--style", "crosshach"), ("--mips", "boxx"), ("--seed", "-1"), ("--supersample", "0"),
        ("--targets", "0.5,0.2"), ("--targets", "0.1,0.2,0.3"), ("--targets", "a,b"), ("--name", "../evil"),
        ("--size", "abc")))],
    *[Case(f"ramp-arg-{flag.strip('-')}-{value}", RAMP + [flag, value], flag, inproc=k > 0)
      for k, (flag, value) in enumerate((
        ("--width", "0"), ("--width", "100000"), ("--bands", "0"), ("--softness", "2"), ("--softness", "nan"),
        ("--threshold", "abc"), ("--threshold", "1.5")))],
    Case("ramp-arg-kind", [HG, "ramp", "--kind", "difuse", "--out", "{T}/out"], "--kind"),
    *[Case(f"render-arg-{flag.strip('-')}-{value}", RENDER + [flag, value] + OUT, flag, inproc=k > 0)
      for k, (flag, value) in enumerate((("--size", "0x0"), ("--size", "big"), ("--shader", "phong")))],
    # flags that override a scene key: the message may name the flag or the key it sets
    *[Case(f"render-arg-{flag.strip('-')}-{value}", RENDER + [flag, value] + OUT, f"{flag}|{key}", inproc=True)
      for flag, value, key in (("--samples", "3", "[output].samples"), ("--theta", "nan", "[camera].theta"),
                               ("--r", "inf", "[camera].r"), ("--light-phi", "1e9", "[light].phi"))],
    Case("render-out-not-png", RENDER + ["--out", "{T}/out.jpg"], "--out"),
    # ---- outputs that cannot be written, and outputs that are inputs
    Case("atlas-out-under-a-file", ATLAS[:-2] + ["--out", "{T}/afile/sub"], "--out", setup=_file_named("afile")),
    Case("atlas-out-in-proc", ATLAS[:-2] + ["--out", "/proc/hatchgen-corpus"], "--out"),
    Case("ramp-out-under-a-file", RAMP[:-2] + ["--out", "{T}/afile/sub"], "--out", setup=_file_named("afile")),
    Case("render-out-under-a-file", RENDER + ["--out", "{T}/afile/r.png"], "--out", setup=_file_named("afile")),
    Case("render-out-in-proc", RENDER + ["--out", "/proc/hatchgen-corpus.png"], "--out"),
    Case("render-out-is-an-atlas-level", PENINK + ["{T}/atl/good.json", "--out", "{T}/atl/good/tone0_level0.png"],
         "--out", setup=_copy_atlas),
    Case("import-out-is-the-source-folder", [HG, "import", "{T}/src", "--name", "x", "--tones", "2",
                                             "--out", "{T}/src"], "--out", setup=_copy_tones),
    Case("import-output-is-a-source", [HG, "import", "{T}/src/tone0.png", "{T}/src/tone1.png", "{T}/src/x_strip.png",
                                       "--name", "x", "--tones", "2", "--out", "{T}/src"], "x_strip.png",
         setup=_copy_tones),
    # ---- no EGL: the loader is pointed at a library that does not exist
    Case("no-egl-library", RENDER + OUT, "libEGL", env={"GLCONTEXT_LINUX_LIBEGL": "/nonexistent/libEGL.so.1"}),
]


#: known product failures routed to their owners: {case id: reason naming the module owner}; strict, so a
#: fixed case fails loudly until its entry is removed (empty now: the lead fixed the last ones in fd589a8)
XFAIL: dict = {}


def _snapshot(root: Path) -> dict:
    return {str(p.relative_to(root)): (p.read_bytes() if p.is_file() else None)
            for p in sorted(root.rglob("*"))}


def run_cli(argv, *, cwd=None, env=None, timeout=120):
    """Run a console script of this venv; return the CompletedProcess (text mode)."""
    full_env = {**os.environ, **(env or {})}
    full_env.pop("HATCHGEN_DEBUG", None)
    return subprocess.run([str(BIN / argv[0]), *argv[1:]], capture_output=True, text=True, cwd=cwd,
                          env=full_env, timeout=timeout)


def _expand(argv, t: Path) -> list:
    return [a.replace("{C}", str(CORPUS)).replace("{T}", str(t)) for a in argv]


def _params():
    for case in CASES:
        reason = case.xfail or XFAIL.get(case.id, "")
        marks = [pytest.mark.xfail(strict=True, reason=reason)] if reason else []
        yield pytest.param(case, id=case.id, marks=marks)


@pytest.fixture(scope="module")
def corpus_before():
    return _snapshot(CORPUS)


def _prepare_and_run(case: Case, t: Path) -> dict:
    for rel in PREEXISTING:
        _write(t / rel, SENTINEL)
    if case.setup:
        case.setup(t)
    before = _snapshot(t)
    proc = run_cli(_expand(case.argv, t), cwd=t, env=case.env)
    return {"proc": proc, "before": before, "after": _snapshot(t), "dir": t}


def _prepare_and_run_inprocess(case: Case, t: Path) -> dict:
    """The same checks without a new process: ``main(argv)`` of the console script, stdio captured."""
    import contextlib
    import io
    import types

    from hatchgen.cli import main as hatchgen_main
    from renderer.cli import main as hatchrender_main

    for rel in PREEXISTING:
        _write(t / rel, SENTINEL)
    if case.setup:
        case.setup(t)
    before = _snapshot(t)
    assert not case.env, "cases with environment changes run in a subprocess"
    main = {HG: hatchgen_main, HR: hatchrender_main}[case.argv[0]]
    out, err = io.StringIO(), io.StringIO()
    cwd = os.getcwd()
    os.chdir(t)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main(_expand(case.argv, t)[1:])
    finally:
        os.chdir(cwd)
    proc = types.SimpleNamespace(returncode=code, stdout=out.getvalue(), stderr=err.getvalue())
    return {"proc": proc, "before": before, "after": _snapshot(t), "dir": t}


@pytest.fixture(scope="module")
def corpus_results(request, tmp_path_factory, corpus_before):
    """Run the selected cases concurrently (3 at a time: each is mostly process start-up)."""
    from concurrent.futures import ThreadPoolExecutor

    selected = [item.callspec.params["case"] for item in request.session.items
                if getattr(item, "callspec", None) and isinstance(item.callspec.params.get("case"), Case)
                and not item.callspec.params["case"].inproc]
    with ThreadPoolExecutor(max_workers=3) as pool:
        futures = {c.id: pool.submit(_prepare_and_run, c, tmp_path_factory.mktemp("case")) for c in selected}
        return {k: f.result() for k, f in futures.items()}


def test_there_are_at_least_30_bad_input_cases():
    bad = [c for c in CASES if c.code == 2]
    assert len(bad) >= 30 and len({c.id for c in CASES}) == len(CASES)


@pytest.mark.parametrize("case", list(_params()))
def test_corpus_case(case, corpus_results, corpus_before, tmp_path):
    result = _prepare_and_run_inprocess(case, tmp_path) if case.inproc else corpus_results[case.id]
    proc, before, after, t = result["proc"], result["before"], result["after"], result["dir"]
    assert "Traceback" not in proc.stderr, proc.stderr
    assert proc.returncode == case.code, f"exit {proc.returncode}, stderr: {proc.stderr}"
    err_lines = proc.stderr.splitlines()
    if case.code == 2:
        assert len(err_lines) == 1 and err_lines[0].strip(), f"not one line: {proc.stderr!r}"
        message = err_lines[0]
        assert any(name in message for name in case.names.split("|")), \
            f"message does not name {case.names!r}: {message}"
        assert not any(word in message for word in INTERNAL), f"internal error leaked: {message}"
        assert proc.stdout == "", f"stdout on failure: {proc.stdout!r}"
        assert after == before, (f"files changed: created {sorted(set(after) - set(before))}, "
                                 f"changed {sorted(k for k in before if after.get(k) != before[k])}")
    else:
        for rel in case.creates:
            assert after.get(rel), f"{rel} was not written"
        for rel, data in before.items():
            assert after.get(rel) == data, f"pre-existing {rel} changed"
        for rel in case.creates:
            if rel.endswith(".png"):
                with Image.open(t / rel) as im:
                    assert im.size == (32, 32)
                    assert np.asarray(im).std() > 0, "rendered image is blank"
    assert _snapshot(CORPUS) == corpus_before, "the corpus was modified"


def test_debug_flag_shows_the_traceback(tmp_path):
    proc = run_cli([HG, "atlas", "--size", "100", "--out", str(tmp_path / "o"), "--debug"])
    assert proc.returncode != 0 and proc.returncode != 2
    assert "Traceback" in proc.stderr and "InputError" in proc.stderr and "--size" in proc.stderr
    assert not (tmp_path / "o").exists()
    proc = run_cli([HR, "render", "--mesh", str(CORPUS / "meshes" / "truncated.ply"), "--out",
                    str(tmp_path / "r.png"), "--debug"])
    assert "Traceback" in proc.stderr and not (tmp_path / "r.png").exists()


@pytest.mark.skipif(ROOT, reason="running as root: chmod 000 does not block reads (directory-in-place-of-a-file "
                                 "cases cover unreadable inputs instead)")
@pytest.mark.parametrize("kind", ["mesh", "scene", "atlas"])
def test_unreadable_file_chmod_000(tmp_path, kind):
    if kind == "mesh":
        src = tmp_path / "m.obj"
        shutil.copy(CORPUS / "meshes" / "good.obj", src)
        argv = RENDER + ["--mesh", str(src), "--out", str(tmp_path / "r.png")]
    elif kind == "scene":
        src = tmp_path / "s.toml"
        src.write_text("[style]\nshader = 'basic'\n")
        argv = [HR, "render", str(src), "--out", str(tmp_path / "r.png")]
    else:
        _copy_atlas(tmp_path)
        src = tmp_path / "atl" / "good.json"
        argv = [HG, "measure", str(src)]
    src.chmod(0)
    try:
        proc = run_cli(argv)
    finally:
        src.chmod(0o644)
    assert proc.returncode == 2 and len(proc.stderr.splitlines()) == 1 and src.name in proc.stderr
    assert not (tmp_path / "r.png").exists()


def test_scene_paths_resolve_relative_to_the_scene_file(tmp_path):
    """Run from an unrelated cwd, with the scene given by a relative path from there."""
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    scene = os.path.relpath(CORPUS / "scenes" / "relative_mesh.toml", elsewhere)
    proc = run_cli([HR, "render", scene, "--out", "r.png"], cwd=elsewhere)
    assert proc.returncode == 0, proc.stderr
    assert "good.obj" in proc.stderr  # the notes name the mesh that was found
    with Image.open(elsewhere / "r.png") as im:
        assert im.size == (32, 32) and np.asarray(im).std() > 0
    # the same relative mesh path is NOT found from the cwd: the CLI flag is relative to the cwd
    proc = run_cli([HR, "render", "--mesh", "../meshes/good.obj", "--out", "r2.png"], cwd=elsewhere)
    assert proc.returncode == 2 and "good.obj" in proc.stderr and not (elsewhere / "r2.png").exists()


def test_scene_in_a_copied_folder_keeps_its_relative_mesh(tmp_path):
    """Copy scene + mesh elsewhere: the scene still finds its mesh next to it, not the corpus one."""
    (tmp_path / "scenes").mkdir()
    (tmp_path / "meshes").mkdir()
    shutil.copy(CORPUS / "scenes" / "relative_mesh.toml", tmp_path / "scenes" / "s.toml")
    shutil.copy(CORPUS / "meshes" / "garbage.obj", tmp_path / "meshes" / "good.obj")  # a trap
    proc = run_cli([HR, "render", str(tmp_path / "scenes" / "s.toml"), "--out", str(tmp_path / "r.png")], cwd="/")
    assert proc.returncode == 2 and str(tmp_path / "meshes" / "good.obj") in proc.stderr, proc.stderr


def test_face_count_limit(monkeypatch):
    """MAX_FACES is enforced (simulated: the limit is lowered instead of writing a 20 M face file)."""
    from hatchgen.errors import InputError
    from renderer.meshes import load

    monkeypatch.setattr(load, "MAX_FACES", 3)
    with pytest.raises(InputError, match=r"good\.obj.* 4 faces \(allowed: up to 3\)"):
        load.load_mesh(str(CORPUS / "meshes" / "good.obj"))
    monkeypatch.setattr(load, "MAX_FACES", 4)
    assert load.load_mesh(str(CORPUS / "meshes" / "good.obj")).faces.shape == (4, 3)


def test_corpus_script_regenerates_identical_bytes(tmp_path):
    sys.path.insert(0, str(CORPUS))
    try:
        import make_corpus
    finally:
        sys.path.remove(str(CORPUS))
    make_corpus.make(tmp_path)
    fresh = {k: v for k, v in _snapshot(tmp_path).items()}
    committed = {k: v for k, v in _snapshot(CORPUS).items() if k.split("/")[0] in make_corpus.DIRS}
    assert fresh == committed
