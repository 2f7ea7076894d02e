"""The surface direction of the object mapping (shaders/chunks/mapping_pars.glsl, DIRECTION_SURFACE) on the GPU.

The vertex stage hands the fragment stage the three projections' doubled-angle vectors instead of the
tensor T T^T, and the turn is rounded in the doubled angle's octant and mirrored back; both are checked
against numpy's formulas written from their definitions: (M_ss - M_tt, 2 M_st) in each projection's (s, t)
axes, and (cos, sin) of k pi / 16, k = floor(angle / (pi / 8) + h) (the rounding of the unfolded angle).
"""
from __future__ import annotations

import shutil

import numpy as np
import pytest

from renderer.gpu.programs import build_program, build_vao
from renderer.gpu.shaderlib import compose
from renderer.resources import shader_dir

SIZE = (256, 16)      # angles along x, rounding numbers h along y
PLANES = {0: (1, 2), 1: (0, 2), 2: (1, 0)}      # projection -> its (s, t) object axes (X, Y, Z)
PROBE = """#version 330 core
#include <mapping_pars>
uniform int uAxis;     // 0-2: stroke_direction(uAxis); 3: rounded_direction over the grid
out vec4 fragColor;
void main() {
    vec2 cell = floor(gl_FragCoord.xy);
    float angle = 6.2831853 * (cell.x + 0.5) / 256.0;
    vec2 v = uAxis < 3 ? stroke_direction(uAxis) : rounded_direction(1.7 * vec2(cos(angle), sin(angle)), (cell.y + 0.5) / 16.0);
    fragColor = vec4(v, 0.0, 1.0);
}
"""


@pytest.fixture(scope="module")
def probe_program(gl_session, tmp_path_factory):
    root = tmp_path_factory.mktemp("shaders")
    shutil.copytree(shader_dir() / "chunks", root / "chunks")
    shutil.copy(shader_dir() / "mesh.vert", root / "mesh.vert")
    (root / "probe.frag").write_text(PROBE)
    defines = {"DIRECTION_SURFACE": True, "MAPPING_OBJECT": True}
    program = build_program(gl_session, compose("mesh.vert", defines=defines, root=root),
                            compose("probe.frag", defines=defines, root=root))
    yield program
    program.release()


def probe(ctx, program, axis, tensor):
    """The probe's (H, W, 2) output over a full-screen triangle whose three vertices carry ``tensor`` (xx yy zz xy yz xz)."""
    corners = np.array([[-1, -1, 0], [3, -1, 0], [-1, 3, 0]], np.float32)
    vertices = np.hstack([corners, np.tile([0, 0, 1, 0, 0], (3, 1))]).astype(np.float32)
    field = np.tile(np.asarray(tensor, np.float32), (3, 1))
    vbo, fbo_field, ibo = ctx.buffer(vertices.tobytes()), ctx.buffer(field.tobytes()), ctx.buffer(np.arange(3, dtype=np.uint32).tobytes())
    vao = build_vao(ctx, program, vbo, ibo, fbo_field)
    target = ctx.texture(SIZE, 4, dtype="f4")
    fbo = ctx.framebuffer([target])
    program["uViewProjection"].write(np.eye(4, dtype=np.float32).tobytes())
    program["uAxis"].value = axis
    fbo.use()
    fbo.clear()
    vao.render()
    out = np.frombuffer(fbo.read(components=4, dtype="f4"), np.float32).reshape(SIZE[1], SIZE[0], 4)[..., :2].copy()
    ctx.detect_framebuffer(0).use()   # never release the bound framebuffer (moderngl then fails the next use)
    for obj in (vao, fbo, target, vbo, fbo_field, ibo):
        obj.release()
    return out


@pytest.mark.parametrize("direction", [(1.0, 0.0, 0.0), (0.6, 0.0, 0.8), (0.2, -0.5, 0.84), (-0.3, 0.9, 0.3)])
def test_vertex_stage_passes_each_projections_doubled_angle(gl_ctx, probe_program, direction):
    t = np.asarray(direction) / np.linalg.norm(direction)
    m = np.outer(t, t)
    tensor = [m[0, 0], m[1, 1], m[2, 2], m[0, 1], m[1, 2], m[0, 2]]
    for axis, (s, u) in PLANES.items():
        got = probe(gl_ctx, probe_program, axis, tensor)
        want = np.array([m[s, s] - m[u, u], 2.0 * m[s, u]])
        np.testing.assert_allclose(got.reshape(-1, 2), np.broadcast_to(want, (got.size // 2, 2)), atol=1e-5)


def test_turn_is_the_rounding_of_the_unfolded_angle(gl_ctx, probe_program):
    got = probe(gl_ctx, probe_program, 3, [0.0] * 6)
    x, y = np.meshgrid((np.arange(SIZE[0]) + 0.5) / SIZE[0], (np.arange(SIZE[1]) + 0.5) / SIZE[1])
    steps = x * 16.0 + y                           # the doubled angle in steps of pi / 8, plus h
    k = np.floor(steps)
    want = np.stack([np.cos(k * np.pi / 16), np.sin(k * np.pi / 16)], axis=-1)
    clear = np.abs(steps - np.round(steps)) > 0.02      # the polynomial angle is good to 0.004 rad
    assert clear.mean() > 0.9
    np.testing.assert_allclose(got[clear], want[clear], atol=1e-5)
    assert len(np.unique(np.round(got[clear], 4), axis=0)) == 17      # k = 0 ... 16: a turn by pi at 2 pi
