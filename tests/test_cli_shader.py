"""``hatchrender shader``: the composed GLSL of a scene is exactly what the renderer compiles, and compiles."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from renderer.scene import load_scene


def _shader_cli(*args):
    return subprocess.run([str(Path(sys.executable).parent / "hatchrender"), "shader", *args], capture_output=True, text=True)


@pytest.mark.parametrize("stage, index", [("vertex", 0), ("fragment", 1)])
def test_printed_source_is_the_renderers_program(renderer, stage, index, tmp_path):
    scene_file = tmp_path / "s.toml"
    scene_file.write_text('[style]\natlas = "pencil"\nhighlights = false\n[mesh]\nsource = "sphere"\n')
    done = _shader_cli(str(scene_file), "--stage", stage)
    assert done.returncode == 0, done.stderr
    assert done.stdout == renderer.sources(load_scene(scene_file))[index]
    renderer.ctx.program(vertex_shader=renderer.sources(load_scene(scene_file))[0],
                         fragment_shader=done.stdout if index else renderer.sources(load_scene(scene_file))[1])


def test_only_the_scenes_effects_are_in_the_source():
    with_all = _shader_cli("teapot_penink").stdout
    sphere = _shader_cli("sphere_tone").stdout
    assert "#define HIGHLIGHTS 1" in with_all and "pow(max(dot(s.N, H)" in with_all and "uEdgeRamp" in with_all
    assert "#define HIGHLIGHTS" not in sphere and "pow(max(dot(s.N, H)" not in sphere and "uEdgeRamp" not in sphere
    assert "#define TONE_COUNT 5.0" in sphere and "#include" not in sphere


def test_parts_and_bad_input(tmp_path):
    multi = _shader_cli("multi_atlas_teapot", "--part", "lid")
    assert multi.returncode == 0 and multi.stdout.startswith("#version 330 core")
    bad = _shader_cli("multi_atlas_teapot", "--part", "wing")
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "--part: 'wing'" in bad.stderr
    bad_stage = _shader_cli("--stage", "geometry")
    assert bad_stage.returncode == 2 and "Traceback" not in bad_stage.stderr
