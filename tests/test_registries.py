"""Each concept is declared once: shader names, preset names and mesh suffixes are spelled as string literals
only in their registry; everything else takes them from there.

Registries (allow-listed): ``renderer/scene/shaders.py`` (shaders), ``hatchgen/names.py`` (styles and presets),
``renderer/meshes/formats.py`` (built-in meshes and mesh suffixes). Scanned: every ``.py`` under ``hatchgen/``,
``renderer/`` and ``bench/``, and ``assets/readme/make_pictures.py``. Not scanned, by decision: ``tests/`` (a test
names what it tests, and a test that took its expected names from the registry could not catch a registry
mistake) and the scene ``.toml`` files (data, checked by the schema). Docstrings and comments are text, not
literals. A line that uses one of the words in another sense carries ``# registry-ok: <why>``.
"""
from __future__ import annotations

import ast
import io
import tokenize
from pathlib import Path

from hatchgen.names import HANDDRAWN_PRESETS, STYLES
from renderer.meshes.formats import MESH_SUFFIXES
from renderer.scene.shaders import REGISTRY, SHADER, SHADER_NAMES

ROOT = Path(__file__).resolve().parents[1]
REGISTRIES = {"renderer/scene/shaders.py", "hatchgen/names.py", "renderer/meshes/formats.py"}
NAMES = set(REGISTRY) | set(STYLES) | set(HANDDRAWN_PRESETS) | set(MESH_SUFFIXES)


def scanned_files() -> list:
    files = [p for d in ("hatchgen", "renderer", "bench") for p in sorted((ROOT / d).rglob("*.py"))]
    return files + [ROOT / "assets" / "readme" / "make_pictures.py"]


def _docstrings(tree) -> set:
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)) and node.body:
            first = node.body[0]
            if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant):
                out.add(id(first.value))
    return out


def registry_literals(source: str, names=NAMES) -> list:
    """``(line, literal)`` for each string constant equal to a registered name (docstrings and lines marked
    ``# registry-ok`` excepted)."""
    tree = ast.parse(source)
    docs = _docstrings(tree)
    ok_lines = {tok.start[0] for tok in tokenize.generate_tokens(io.StringIO(source).readline)
                if tok.type == tokenize.COMMENT and "registry-ok" in tok.string}
    return [(node.lineno, node.value) for node in ast.walk(tree)
            if isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value in names
            and id(node) not in docs and node.lineno not in ok_lines]


def test_the_checker_finds_literals_and_skips_docstrings_and_marked_lines():
    source = ('"""penink is described here."""\n'
              'A = "penink"\n'
              'B = {"style.atlas": "pencil"}\n'
              'C = ".obj"  # registry-ok: a test of the marker\n'
              'def f():\n    """toon"""\n    return "toon"\n')
    assert registry_literals(source) == [(2, "penink"), (3, "pencil"), (7, "toon")]


def test_registries_declare_the_names():
    assert set(SHADER_NAMES) < set(REGISTRY) and SHADER.penink == "penink"
    assert len(STYLES) == 3 and len(HANDDRAWN_PRESETS) == 2 and ".obj" in MESH_SUFFIXES


def test_no_registered_name_is_spelled_outside_its_registry():
    found = []
    files = scanned_files()
    assert len(files) > 80
    for path in files:
        rel = path.relative_to(ROOT).as_posix()
        if rel in REGISTRIES:
            continue
        found += [f"{rel}:{line}: {value!r}" for line, value in registry_literals(path.read_text())]
    assert not found, "names spelled outside their registry (use SHADER.x / PRESET.x / SUFFIX.x):\n" + "\n".join(found)


def test_a_shader_needs_one_registry_entry_and_its_stage_file():
    from renderer.gpu.programs import STAGES
    from renderer.gpu.shaderlib import FEATURES, SHADER_DIR
    from renderer.scene.sections import SHADERS

    for name, shader in REGISTRY.items():
        assert (SHADER_DIR / shader.stage).is_file(), shader.stage
        assert STAGES[name] == shader.stage and f"SHADER_{name.upper()}" in FEATURES
        assert (name in SHADERS) == shader.selectable
