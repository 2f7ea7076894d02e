"""One command-line convention across hatchgen and hatchrender (issue 12).

Walks every command of both tools: every option has help text and shows its default, every help page
has an "Exit codes" line, every enumerated option completes its choices; a bare tool prints its help;
folder options refuse a name that plainly says "file"; stdout carries the paths written.
"""
from __future__ import annotations

import ast
import json
import os
import subprocess
import sys
from pathlib import Path

import click
import pytest
from click.shell_completion import BashComplete
from click.testing import CliRunner

from hatchgen.cli import cli as hatchgen_cli
from hatchgen.cli import main as hatchgen_main
from renderer.cli import cli as hatchrender_cli
from renderer.cli import main as hatchrender_main

BIN = Path(sys.executable).parent
TOOLS = {"hatchgen": hatchgen_cli, "hatchrender": hatchrender_cli}
MAINS = {"hatchgen": hatchgen_main, "hatchrender": hatchrender_main}
ROOT = Path(__file__).resolve().parents[1]


def all_commands():
    """(tool, name, command) for every subcommand of both tools."""
    out = []
    for tool, group in TOOLS.items():
        ctx = click.Context(group, info_name=tool)
        for name in group.list_commands(ctx):
            out.append((tool, name, group.get_command(ctx, name)))
    return out


COMMANDS = all_commands()
IDS = [f"{t} {n}" for t, n, _ in COMMANDS]


def help_problems(command, tool: str) -> list:
    """What breaks the convention on ``command``'s help: options without help text or without a shown
    default, and a missing "Exit codes" line (empty list: none)."""
    ctx = click.Context(command, info_name=command.name, parent=click.Context(TOOLS.get(tool, command), info_name=tool),
                        show_default=True)
    problems = []
    for param in command.params:
        if not isinstance(param, click.Option) or param.name == "help":
            continue
        if not (param.help or "").strip():
            problems.append(f"{param.opts[0]}: no help text")
        record = param.get_help_record(ctx)
        if not (param.is_flag or param.required) and "[default:" not in (record[1] if record else ""):
            problems.append(f"{param.opts[0]}: no default shown")
    if "Exit codes" not in command.get_help(ctx):
        problems.append("no 'Exit codes' line")
    return problems


@pytest.mark.parametrize("tool, name, command", COMMANDS, ids=IDS)
def test_every_option_has_help_and_a_default_and_the_page_exit_codes(tool, name, command, capsys):
    assert help_problems(command, tool) == []
    assert MAINS[tool]([name, "--help"]) == 0
    page = capsys.readouterr().out
    assert "Exit codes" in page and "Examples" in page


def test_the_help_checker_catches_a_bad_command():
    @click.command("bad")
    @click.option("--size", default=3)
    @click.option("--name", help="A name.")
    def bad(size, name):
        """No exit codes here."""

    assert help_problems(bad, "x") == ["--size: no help text", "--name: no default shown", "no 'Exit codes' line"]


@pytest.mark.parametrize("tool", sorted(TOOLS))
def test_group_help_has_exit_codes_and_every_command(tool, capsys):
    assert MAINS[tool](["--help"]) == 0
    page = capsys.readouterr().out
    assert "Exit codes" in page
    assert all(f"  {name} " in page for t, name, _ in COMMANDS if t == tool)


@pytest.mark.parametrize("tool", sorted(TOOLS))
def test_a_bare_tool_prints_the_readable_help(tool):
    proc = subprocess.run([str(BIN / tool)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0 and proc.stderr == ""
    lines = proc.stdout.splitlines()
    assert lines[0].startswith(f"Usage: {tool} ") and f"{tool}: error" not in proc.stdout and len(lines) > 15
    assert "Commands:" in lines


def complete(tool: str, words: list, incomplete: str) -> list:
    """What ``tool``'s bash completion offers after ``words`` for ``incomplete`` (click's own machinery)."""
    comp = BashComplete(TOOLS[tool], {}, tool, f"_{tool.upper()}_COMPLETE")
    return [item.value for item in comp.get_completions(words, incomplete) if item.type == "plain"]


def test_completion_of_mips_in_a_shell_subprocess():
    env = {**os.environ, "_HATCHGEN_COMPLETE": "bash_complete", "COMP_WORDS": "hatchgen atlas --mips ", "COMP_CWORD": "3"}
    proc = subprocess.run([str(BIN / "hatchgen")], env=env, capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0
    assert [line.split(",", 1)[1] for line in proc.stdout.splitlines()] == ["strokes", "box", "none"]


CHOICES = [(tool, name, param) for tool, name, command in COMMANDS for param in command.params
           if isinstance(param, click.Option) and isinstance(param.type, click.Choice)]


def test_the_enumerated_options_are_the_ones_the_issue_names():
    flags = {param.opts[0] for _, _, param in CHOICES}
    assert {"--style", "--mips", "--kind", "--mode", "--shader", "--lighting"} <= flags


@pytest.mark.parametrize("tool, name, param", CHOICES, ids=[f"{t} {n} {p.opts[0]}" for t, n, p in CHOICES])
def test_every_enumerated_option_completes_its_choices(tool, name, param):
    assert complete(tool, [name, param.opts[0]], "") == list(param.type.choices)
    first = param.type.choices[0]
    assert first in complete(tool, [name, param.opts[0]], first[:1])


def test_names_that_are_not_choices_complete_their_registries():
    from renderer.resources import scene_names
    from renderer.scene.sections import ATLAS_PRESETS, BUILTIN_MESHES

    assert complete("hatchrender", ["render", "--atlas"], "") == list(ATLAS_PRESETS)
    assert complete("hatchrender", ["render", "--mesh"], "") == list(BUILTIN_MESHES)
    assert complete("hatchrender", ["render"], "teapot_") == [n for n in scene_names() if n.startswith("teapot_")]
    assert complete("hatchrender", ["turntable"], "") == scene_names()


@pytest.mark.parametrize("argv", [
    ["ramp", "--kind", "diffuse", "--out", "{T}/r.png"],
    ["atlas", "--size", "32", "--out", "{T}/a.json"],
    ["import", "{T}", "--name", "x", "--out", "{T}/x.ktx2"],
    ["bench", "--quick", "--out", "{T}/bench.csv"],
])
def test_a_folder_option_refuses_a_file_name(tmp_path, capsys, argv):
    before = sorted(tmp_path.rglob("*"))
    assert hatchgen_main([a.replace("{T}", str(tmp_path)) for a in argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--out" in err[0] and "takes a folder" in err[0]
    assert sorted(tmp_path.rglob("*")) == before


def test_an_existing_folder_with_a_file_like_name_is_a_folder(tmp_path, capsys):
    (tmp_path / "r.png").mkdir()
    assert hatchgen_main(["ramp", "--kind", "edge", "--out", str(tmp_path / "r.png")]) == 0
    assert capsys.readouterr().out == f"{tmp_path / 'r.png' / 'edge.png'}\n"


@pytest.mark.parametrize("argv, suffix", [(["render"], ".png"), (["turntable", "--frames", "2"], ".gif")])
def test_a_file_option_refuses_a_folder_name(tmp_path, capsys, argv, suffix):
    assert hatchrender_main([*argv, "--size", "32x32", "--out", str(tmp_path / "frames")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--out" in err[0] and suffix in err[0]
    assert list(tmp_path.iterdir()) == []


def test_render_prints_the_path_on_stdout_and_messages_on_stderr(tmp_path):
    out = tmp_path / "t.png"
    res = CliRunner().invoke(hatchrender_cli, ["render", "--size", "32x32", "--out", str(out)])
    assert res.exit_code == 0 and res.stdout == f"{out}\n" and "wrote" in res.stderr and out.is_file()


def test_turntable_json_has_the_path_and_the_figures(tmp_path):
    out = tmp_path / "t.gif"
    res = CliRunner().invoke(hatchrender_cli, ["turntable", "--frames", "3", "--size", "32x32",
                                                             "--json", "--out", str(out)])
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    assert doc["out"] == str(out) and doc["frames"] == 3 and doc["size"] == [32, 32] and doc["flicker"] > 0
    assert f"flicker: {doc['flicker']:.6f}" in res.stderr


def test_scenes_lists_every_shipped_scene_with_its_first_comment_line(capsys):
    from renderer.resources import scene_dir, scene_names

    assert hatchrender_main(["scenes"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == scene_names() and len(lines) >= 10
    for line in lines:
        name = line.split()[0]
        first = next(t for t in (scene_dir() / f"{name}.toml").read_text().splitlines() if t.startswith("#"))
        assert line[len(name):].strip() == first.lstrip("#").strip()
    assert hatchrender_main(["scenes", "--names"]) == 0
    assert capsys.readouterr().out.split() == scene_names()


def test_render_a_shipped_scene_by_name_equals_its_file(tmp_path, capsys):
    from renderer.resources import scene_path

    a, b = tmp_path / "a.png", tmp_path / "b.png"
    assert hatchrender_main(["render", "teapot_toon", "--size", "40x32", "--out", str(a)]) == 0
    assert hatchrender_main(["render", str(scene_path("teapot_toon")), "--size", "40x32", "--out", str(b)]) == 0
    assert a.read_bytes() == b.read_bytes()


@pytest.mark.parametrize("module, prog", [("hatchgen", "hatchgen"), ("renderer", "hatchrender")])
def test_python_dash_m_runs_the_tool(module, prog, tmp_path):
    bare = subprocess.run([sys.executable, "-m", module], capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert bare.returncode == 0 and bare.stdout.startswith(f"Usage: {prog} ")
    bad = subprocess.run([sys.executable, "-m", module, "nosuchcommand"], capture_output=True, text=True,
                         timeout=60, cwd=tmp_path)
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1 and "nosuchcommand" in bad.stderr


@pytest.mark.parametrize("package", ["hatchgen", "renderer"])
def test_public_api_is_in_dir_and_in_the_type_checking_imports(package):
    import importlib

    mod = importlib.import_module(package)
    assert set(mod.__all__) <= set(dir(mod))
    tree = ast.parse((ROOT / package / "__init__.py").read_text())
    checked = [node for node in ast.walk(tree) if isinstance(node, ast.If) and getattr(node.test, "id", "") == "TYPE_CHECKING"]
    imported = {alias.name for block in checked for node in block.body if isinstance(node, ast.ImportFrom)
                for alias in node.names}
    assert imported == set(mod.__all__)
    for name in mod.__all__:
        obj = getattr(mod, name)
        assert getattr(obj, "__name__", name) == name
