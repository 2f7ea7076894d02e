"""The installed package works anywhere (issue 12): build, install into fresh venvs, run from outside the checkout.

Builds, from a copy of the checkout's files (``git ls-files``: tracked and untracked-but-not-ignored), the
sdist and a wheel from that sdist (``python -m build``) and a wheel straight from the tree
(``python -m build --wheel``), exactly as the README's "Install without the Makefile" says; each build
prints no deprecation warning. Each artifact goes into its own fresh venv with a plain ``pip install``
(the dependencies first, so that a listing of site-packages before and after shows what our package
added: only ``hatchgen``, ``renderer`` and their dist-info). The three installed copies are identical
file for file. In the venv of the wheel built from the sdist (with the ``video`` extra) the main jobs of
both tools run from a temporary folder, and each output equals, byte for byte, the output of the same
job run by the checkout's editable install (``.venv``); the MP4 is checked by decoding it.

Slow (builds and three venvs): part of ``make test``.
"""
from __future__ import annotations

import filecmp
import json
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[1]
VERSION = "0.1.0"
WHEEL = f"hatchgen-{VERSION}-py3-none-any.whl"
SDIST = f"hatchgen-{VERSION}.tar.gz"
SIZE = "64x64"
#: dependency versions that decide output bytes: both sides must have the same ones to compare bytes
BYTE_DEPS = ("numpy", "Pillow", "opencv-contrib-python-headless", "moderngl", "matplotlib", "scikit-image", "scipy",
             "imageio", "trimesh", "PyOpenGL")

DRIVER = r'''
"""Run hatchgen/hatchrender jobs in this interpreter (each job: the console script's main(argv))."""
import contextlib, importlib.metadata as md, io, json, sys
from pathlib import Path

import hatchgen, renderer
from hatchgen.cli import main as hatchgen_main
from hatchgen.resources import handdrawn_dir
from renderer.cli import main as hatchrender_main

jobs, video, byte_deps = json.loads(Path(sys.argv[1]).read_text()), sys.argv[2] == "video", sys.argv[3].split(",")
mains = {"hatchgen": hatchgen_main, "hatchrender": hatchrender_main}
pencil = str(handdrawn_dir() / "sources" / "pencil")
results = []
for tool, argv, needs_video in jobs:
    if needs_video and not video:
        continue
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = mains[tool]([a.replace("{PENCIL}", pencil) for a in argv])
    results.append({"job": [tool, *argv], "rc": rc, "stdout": out.getvalue(), "stderr": err.getvalue()})
print(json.dumps({"results": results, "files": [hatchgen.__file__, renderer.__file__],
                  "versions": {d: md.version(d) for d in byte_deps}}))
'''


def run(argv, **kwargs) -> subprocess.CompletedProcess:
    proc = subprocess.run([str(a) for a in argv], capture_output=True, text=True, timeout=1200, **kwargs)
    assert proc.returncode == 0, f"{argv} failed ({proc.returncode}):\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
    return proc


def clean_env(tmp: Path) -> dict:
    """The environment of an installed run: no PYTHONPATH, its own cache, no venv activation."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV", "PYTHONHOME")}
    env["HATCHGEN_CACHE"] = str(tmp / "cache")
    return env


def copy_tree(dst: Path) -> Path:
    """The checkout's files as a fresh clone plus uncommitted work would have them."""
    listed = run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], cwd=ROOT).stdout
    for rel in filter(None, listed.split("\0")):
        src = ROOT / rel
        if src.is_file():
            (dst / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst / rel)
    return dst


def requirements(artifact: Path, *, extras=()) -> list:
    """The Requires-Dist lines of an artifact's metadata that apply (no extra, or one of ``extras``)."""
    if artifact.suffix == ".whl":
        with zipfile.ZipFile(artifact) as z:
            meta = z.read(f"hatchgen-{VERSION}.dist-info/METADATA").decode()
    else:
        import tarfile

        with tarfile.open(artifact) as t:
            meta = t.extractfile(f"hatchgen-{VERSION}/PKG-INFO").read().decode()
    out = []
    for line in meta.splitlines():
        if line.startswith("Requires-Dist: "):
            req, _, marker = line[len("Requires-Dist: "):].partition(";")
            extra = re.search(r'extra == "([^"]+)"', marker)
            if extra is None or extra.group(1) in extras:
                out.append(req.strip())
    return out


def site_listing(venv: Path) -> set:
    (site,) = (venv / "lib").glob("python*/site-packages")
    return {p.name for p in site.iterdir() if p.name != "__pycache__"}


def our_files(venv: Path) -> dict:
    """Relative path -> bytes of every file of hatchgen/ and renderer/ in the venv (bytecode left out)."""
    (site,) = (venv / "lib").glob("python*/site-packages")
    return {str(p.relative_to(site)): p.read_bytes() for pkg in ("hatchgen", "renderer")
            for p in sorted((site / pkg).rglob("*")) if p.is_file() and "__pycache__" not in p.parts}


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """The three artifacts and the output of the two builds."""
    tmp = tmp_path_factory.mktemp("packaging")
    tree = copy_tree(tmp / "src")
    # README "Install without the Makefile": python3 -m build (sdist, then a wheel from it); --wheel from the tree
    sdist_build = run([sys.executable, "-m", "build", "--outdir", tmp / "dist"], cwd=tree)
    wheel_build = run([sys.executable, "-m", "build", "--wheel", "--outdir", tmp / "dist-tree"], cwd=tree)
    return {"tmp": tmp, "sdist": tmp / "dist" / SDIST, "sdist_wheel": tmp / "dist" / WHEEL,
            "tree_wheel": tmp / "dist-tree" / WHEEL, "logs": [sdist_build, wheel_build]}


@pytest.fixture(scope="module")
def venvs(built):
    """artifact name -> (venv, site-packages before, after): deps first, then ``pip install ARTIFACT``."""
    out = {}
    for name, extras in (("tree_wheel", ()), ("sdist", ()), ("sdist_wheel", ("video",))):
        artifact = built[name]
        venv = built["tmp"] / f"venv-{name}"
        run([sys.executable, "-m", "venv", venv])
        pip = [venv / "bin" / "python", "-m", "pip", "install"]
        run([*pip, "-U", "pip"])                       # the bundled pip predates License-Expression in pip show
        run([*pip, *requirements(artifact, extras=extras)])
        before = site_listing(venv)
        target = f"{artifact}[{','.join(extras)}]" if extras else str(artifact)
        run([*pip, target], cwd=built["tmp"])          # the README's command: pip install <wheel or sdist>
        out[name] = (venv, before, site_listing(venv))
    return out


def test_builds_print_no_deprecation_warning_and_the_wheel_holds_the_licence(built):
    for proc in built["logs"]:
        text = proc.stdout + proc.stderr
        assert "deprecat" not in text.lower(), [line for line in text.splitlines() if "eprecat" in line]
    for wheel in (built["sdist_wheel"], built["tree_wheel"]):
        with zipfile.ZipFile(wheel) as z:
            names = z.namelist()
            assert {n.split("/")[0] for n in names} == {"hatchgen", "renderer", f"hatchgen-{VERSION}.dist-info"}
            licence = z.read(f"hatchgen-{VERSION}.dist-info/licenses/LICENSE").decode()
            assert "MIT License" in licence and licence == (ROOT / "LICENSE").read_text()
            meta = z.read(f"hatchgen-{VERSION}.dist-info/METADATA").decode()
            assert "License-Expression: MIT" in meta and "Classifier: Typing :: Typed" in meta
            for data in ("renderer/shaders/penink.frag", "renderer/assets/meshes/teapot.bpt",
                         "renderer/assets/scenes/teapot_penink.toml", "hatchgen/assets/pencil.json",
                         "hatchgen/assets/sources/pencil/hatch0.jpg", "hatchgen/py.typed", "renderer/py.typed"):
                assert data in names


def test_site_packages_gains_only_our_two_packages_and_pip_show_names_the_licence(venvs):
    for name, (venv, before, after) in venvs.items():
        assert after - before == {"hatchgen", "renderer", f"hatchgen-{VERSION}.dist-info"}, name
        assert before - after == set(), name
        assert {"hatchgen", "hatchrender"} <= {p.name for p in (venv / "bin").iterdir()}
    shown = run([venvs["sdist_wheel"][0] / "bin" / "python", "-m", "pip", "show", "hatchgen"]).stdout
    assert re.search(r"^License(-Expression)?: MIT$", shown, re.M), shown


def test_the_three_installed_copies_are_identical(venvs):
    files = {name: our_files(venv) for name, (venv, _, _) in venvs.items()}
    reference = files.pop("sdist_wheel")
    assert len(reference) > 100
    for name, other in files.items():
        assert sorted(other) == sorted(reference), name
        assert [p for p in reference if other[p] != reference[p]] == [], name


def jobs() -> list:
    """(tool, argv, needs the video extra) for the main jobs of both tools; outputs relative to the cwd."""
    from hatchgen.atlas import STYLES
    from renderer.resources import scene_names
    from renderer.scene.sections import ATLAS_PRESETS, MODES, SHADERS

    render = ["render", "--size", SIZE, "--out"]
    out = [("hatchrender", [*render, "r/default.png"], False)]
    out += [("hatchrender", ["render", "--shader", s, "--size", SIZE, "--out", f"r/shader_{s}.png"], False) for s in SHADERS]
    out += [("hatchrender", ["render", "--atlas", a, "--size", SIZE, "--out", f"r/atlas_{a}.png"], False) for a in ATLAS_PRESETS]
    out += [("hatchrender", ["render", "--mode", m, "--size", SIZE, "--out", f"r/mode_{m}.png"], False) for m in MODES]
    out += [("hatchrender", ["render", n, "--size", SIZE, "--out", f"r/scene_{n}.png"], False) for n in scene_names()]
    out += [("hatchgen", ["atlas", "--style", s, "--size", "64", "--out", "atl"], False) for s in STYLES]
    out += [("hatchgen", ["ramp", "--kind", "diffuse", "--bands", "3", "--out", "ramps"], False),
            ("hatchgen", ["import", "{PENCIL}", "--name", "pencil_import", "--size", "64", "--out", "imp"], False),
            ("hatchgen", ["measure", "atl/crosshatch.json", "--json"], False),
            ("hatchrender", ["compare", "--atlas", "crosshatch", "--atlas", "pencil", "--mode", "seed", "--mode", "array",
                             "--size", "32x32", "--out", "r/sheet.png", "--metrics", "r/metrics.json"], False),
            ("hatchrender", ["tone-curve", "--atlas", "comic", "--size", "256x256", "--json", "--out", "r/curve.png"], False),
            ("hatchrender", ["turntable", "--frames", "6", "--size", SIZE, "--out", "r/turn.gif"], False),
            ("hatchrender", ["turntable", "--frames", "6", "--size", SIZE, "--out", "r/turn.mp4"], True)]
    return out


def run_jobs(python: Path, work: Path, *, video: bool) -> dict:
    work.mkdir(parents=True)
    (work / "r").mkdir()
    (work / "jobs.json").write_text(json.dumps(jobs()))
    (work / "driver.py").write_text(DRIVER)
    proc = run([python, "driver.py", "jobs.json", "video" if video else "-", ",".join(BYTE_DEPS)], cwd=work,
               env=clean_env(work))
    (work / "jobs.json").unlink()
    (work / "driver.py").unlink()
    return json.loads(proc.stdout.splitlines()[-1])


def outputs(work: Path) -> dict:
    return {str(p.relative_to(work)): p for p in sorted(work.rglob("*")) if p.is_file() and "cache" not in p.parts}


def test_installed_tools_run_from_anywhere_and_match_the_editable_install(built, venvs, tmp_path):
    venv = venvs["sdist_wheel"][0]
    installed = run_jobs(venv / "bin" / "python", tmp_path / "installed", video=True)
    editable = run_jobs(Path(sys.executable), tmp_path / "editable", video=False)  # the checkout's editable install
    assert all(str(venv) in f for f in installed["files"]) and all(str(ROOT) in f for f in editable["files"])
    assert installed["versions"] == editable["versions"], "dependency versions differ: refresh .venv to compare bytes"
    by_job = {tuple(r["job"]): r for r in editable["results"]}
    for r in installed["results"]:
        assert r["rc"] == 0 or r["job"][1] == "tone-curve" and r["rc"] == 3, r
        if "r/turn.mp4" in r["job"]:
            continue
        twin = by_job[tuple(r["job"])]
        assert (r["rc"], r["stdout"]) == (twin["rc"], twin["stdout"]), r["job"]
    got, want = outputs(tmp_path / "installed"), outputs(tmp_path / "editable")
    assert sorted(set(got) - {"r/turn.mp4"}) == sorted(want) and len(want) > 50
    different = [rel for rel in want if not filecmp.cmp(got[rel], want[rel], shallow=False)]
    assert different == []
    frames = run([venv / "bin" / "python", "-c", "import imageio.v2 as i, sys; f = i.mimread(sys.argv[1]); "
                  "print(len(f), f[0].shape)", got["r/turn.mp4"]], env=clean_env(tmp_path)).stdout.split(None, 1)
    assert frames == ["6", "(64, 64, 3)\n"]


def test_the_console_scripts_of_the_installed_copy(venvs, tmp_path):
    """The scripts themselves (not only their main functions), from a folder outside the checkout."""
    bin_dir = venvs["tree_wheel"][0] / "bin"
    env = clean_env(tmp_path)
    out = run([bin_dir / "hatchrender", "render", "multi_atlas_teapot", "--size", SIZE, "--out", "m.png"],
              cwd=tmp_path, env=env)
    assert out.stdout == "m.png\n" and (tmp_path / "m.png").stat().st_size > 100
    names = run([bin_dir / "python", "-m", "renderer", "scenes", "--names"], cwd=tmp_path, env=env).stdout.split()
    assert names == sorted(p.stem for p in (ROOT / "assets" / "scenes").glob("*.toml"))
    bare = run([bin_dir / "hatchgen"], cwd=tmp_path, env=env)
    assert bare.stdout.startswith("Usage: hatchgen ")
    comp = run([bin_dir / "hatchgen"], cwd=tmp_path, env={**env, "_HATCHGEN_COMPLETE": "bash_complete",
                                                           "COMP_WORDS": "hatchgen atlas --mips ", "COMP_CWORD": "3"})
    assert [line.split(",")[1] for line in comp.stdout.split()] == ["strokes", "box", "none"]
    missing = subprocess.run([bin_dir / "hatchrender", "turntable", "--frames", "2", "--out", "t.mp4"], cwd=tmp_path,
                             env=env, capture_output=True, text=True, timeout=300)
    assert missing.returncode == 2 and "hatchgen[video]" in missing.stderr and not (tmp_path / "t.mp4").exists()
