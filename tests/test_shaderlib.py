"""renderer.gpu.shaderlib: includes, strict feature names, inactive blocks stripped, every program compiles."""
from __future__ import annotations

import itertools
import re

import pytest

from renderer.gpu.shaderlib import FEATURES, SHADER_FEATURES, ShaderCompositionError, compose


def write(root, name, text):
    path = root / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)


@pytest.fixture
def root(tmp_path):
    (tmp_path / "chunks").mkdir()
    return tmp_path


def test_defines_follow_version_and_includes_resolve(root):
    write(root, "chunks/a.glsl", "float a() { return 1.0; }\n")
    write(root, "s.frag", "#version 330 core\n#include <a>\nvoid main() {}\n")
    src = compose("s.frag", defines={"HIGHLIGHTS": True, "TONE_COUNT": "5.0"}, root=root)
    lines = src.splitlines()
    assert lines[0] == "#version 330 core"
    assert "#define HIGHLIGHTS 1" in lines[:6] and "#define TONE_COUNT 5.0" in lines[:6]
    assert "float a() { return 1.0; }" in src and "#include" not in src


def test_unknown_include_names_file_and_line(root):
    write(root, "s.frag", "#version 330 core\n\n#include <nope>\n")
    with pytest.raises(ShaderCompositionError, match=r"s\.frag:3: unknown include <nope>"):
        compose("s.frag", root=root)


def test_include_cycle_is_reported(root):
    write(root, "chunks/a.glsl", "#include <b>\n")
    write(root, "chunks/b.glsl", "#include <a>\n")
    write(root, "s.frag", "#version 330 core\n#include <a>\n")
    with pytest.raises(ShaderCompositionError, match=r"include cycle .*a\.glsl -> .*b\.glsl -> .*a\.glsl"):
        compose("s.frag", root=root)


def test_include_depth_limit(root):
    for i in range(12):
        write(root, f"chunks/c{i}.glsl", f"#include <c{i + 1}>\n")
    write(root, "chunks/c12.glsl", "// end\n")
    write(root, "s.frag", "#version 330 core\n#include <c0>\n")
    with pytest.raises(ShaderCompositionError, match="include depth"):
        compose("s.frag", root=root)


def test_unknown_feature_in_ifdef_fails_with_line(root):
    write(root, "s.frag", "#version 330 core\n#ifdef HIGHLIGHT\n#endif\n")
    with pytest.raises(ShaderCompositionError, match=r"s\.frag:2: #if names unknown feature 'HIGHLIGHT'"):
        compose("s.frag", root=root)
    write(root, "t.frag", "#version 330 core\n#if defined(BLEND) && defined SILHOUETTE\n#endif\n")
    with pytest.raises(ShaderCompositionError, match=r"t\.frag:2: .*'SILHOUETTE'"):
        compose("t.frag", root=root)


def test_unknown_define_passed_fails():
    with pytest.raises(ShaderCompositionError, match="did you mean 'SILHOUETTES'"):
        compose("penink.frag", defines={"SILHOUETTE": True})
    with pytest.raises(ShaderCompositionError, match="not a known shader feature"):
        compose("penink.frag", defines={"MSAA": True})  # a state feature, not a define


def test_missing_version_and_unclosed_if(root):
    write(root, "s.frag", "void main() {}\n")
    with pytest.raises(ShaderCompositionError, match="missing #version"):
        compose("s.frag", root=root)
    write(root, "u.frag", "#version 330 core\n#ifdef BLEND\n")
    with pytest.raises(ShaderCompositionError, match="not closed"):
        compose("u.frag", root=root)


def test_inactive_blocks_are_stripped_and_else_elif_work(root):
    write(root, "s.frag", "#version 330 core\n#ifdef BLEND\nfloat blend;\n#elif defined HIGHLIGHTS\nfloat hi;\n"
                          "#else\nfloat none;\n#endif\n#ifndef BLEND\nfloat noblend;\n#endif\n")
    assert "float blend;" in compose("s.frag", defines={"BLEND": True}, root=root)
    assert "float hi;" not in compose("s.frag", defines={"BLEND": True, "HIGHLIGHTS": True}, root=root)
    src = compose("s.frag", defines={"HIGHLIGHTS": True}, root=root)
    assert "float hi;" in src and "float none;" not in src and "float noblend;" in src
    assert "float none;" in compose("s.frag", root=root)


def test_include_once(root):
    write(root, "chunks/a.glsl", "float a;\n")
    write(root, "chunks/b.glsl", "#include <a>\n")
    write(root, "s.frag", "#version 330 core\n#include <a>\n#include <b>\n")
    assert compose("s.frag", root=root).count("float a;") == 1


def test_no_highlights_program_has_no_specular_code():
    base = {"SHADER_PENINK": True, "MODE_ARRAY": True, "FRAGMENT_LIGHTING": True, "BLEND": True,
            "TONE_COUNT": "5.0", "TONE_LAYERS": "2.0"}
    for stage in ("mesh.vert", "penink.frag"):
        plain = "\n".join(line.split("//")[0] for line in compose(stage, defines=base).splitlines())  # code only
        for token in ("specTerm", "uShininess", "pow(", "smoothstep", "uEdgeRamp"):
            assert token not in plain, (stage, token)
    with_hi = compose("penink.frag", defines={**base, "HIGHLIGHTS": True, "SILHOUETTES": True})
    assert "specTerm" in with_hi and "pow(" in with_hi and "uEdgeRamp" in with_hi


def test_features_declared_once_with_kinds():
    assert set(FEATURES) >= {"HIGHLIGHTS", "SILHOUETTES", "BLEND", "MODE_ARRAY", "MODE_SEED", "MIPMAP", "MSAA"}
    assert {kind for kind, _ in FEATURES.values()} == {"shader", "state"}
    assert "MSAA" not in SHADER_FEATURES and "HIGHLIGHTS" in SHADER_FEATURES


PROGRAMS = {
    "basic.frag": ["SHADER_BASIC"], "toon.frag": ["SHADER_TOON"],
    "penink.frag": ["SHADER_PENINK", "MODE_ARRAY"], "penink_seed": ["SHADER_PENINK", "MODE_SEED"],
    "textured.frag": ["SHADER_TEXTURED"], "ink.frag": ["SHADER_WIREFRAME"],
    "gbuffer.frag": ["SHADER_GBUFFER", "FRAGMENT_LIGHTING"],
}


def test_every_feature_combination_compiles(gl_ctx):
    """All on/off combinations of the optional switches compose and compile (llvmpipe)."""
    count = 0
    for name, fixed in PROGRAMS.items():
        stage = "penink.frag" if name == "penink_seed" else name
        optional = ["FRAGMENT_LIGHTING", "HIGHLIGHTS", "SILHOUETTES"] if stage != "gbuffer.frag" else ["HIGHLIGHTS"]
        if "MODE_ARRAY" in fixed:
            optional.append("BLEND")
        if stage == "textured.frag":
            optional = ["CHECKER"]
        if stage == "ink.frag":
            optional = []
        for bits in itertools.product([False, True], repeat=len(optional)):
            defines = {f: True for f in fixed} | {f: True for f, b in zip(optional, bits) if b}
            defines |= {"TONE_COUNT": "5.0", "TONE_LAYERS": "2.0"}
            prog = gl_ctx.program(vertex_shader=compose("mesh.vert", defines=defines),
                                  fragment_shader=compose(stage, defines=defines))
            prog.release()
            count += 1
    assert count >= 40


def test_the_shader_readme_lists_every_stage_file_and_chunk():
    from renderer.gpu.shaderlib import SHADER_DIR

    text = (SHADER_DIR / "README.md").read_text()
    stages = sorted(p.name for p in SHADER_DIR.iterdir() if p.suffix in (".vert", ".frag", ".geom"))
    chunks = sorted(p.stem for p in (SHADER_DIR / "chunks").glob("*.glsl"))
    assert len(stages) >= 10 and len(chunks) >= 10
    missing = [s for s in stages if s not in text] + [c for c in chunks if not re.search(rf"\b{c}\b", text)]
    assert not missing, f"shaders/README.md does not list {missing}"
