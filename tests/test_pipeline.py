"""renderer.gpu.pipeline on llvmpipe: GL output against the float64 reference, tone behaviour, uploads, laziness."""
from __future__ import annotations

from conftest import make_scene

import numpy as np
import pytest
from scipy import ndimage

from hatchgen.atlas import Atlas
from hatchgen.errors import InputError
from hatchgen.mips import box_chain
from renderer.measure import reference as ref
from renderer.scene import parse_scene


def synthetic_atlas(size=64, tones=5):
    """Vertical stripes whose width grows with the tone (tone 0 = paper)."""
    x = np.arange(size)[None, :]
    tiles = []
    for t in range(tones):
        tile = np.full((size, size), 255, np.uint8)
        tile[:, (x[0] % 8) < round(8 * t / tones)] = 0
        tiles.append(tile)
    return Atlas(levels=box_chain(np.stack(tiles)), style="crosshatch",
                 targets=tuple(np.linspace(0, 0.8, tones)), mips="box", seed=0)


def scene(**changes):
    return make_scene("sphere", **changes)


def interior(mask, pixels=2):
    return ndimage.binary_erosion(mask, iterations=pixels)


def test_basic_fragment_matches_reference(renderer, gl_ctx):
    s = scene(**{"style.shader": "basic", "output.size": [128, 128]})
    image = renderer.render(s)
    g = renderer.gbuffer(s)
    m = s.material
    want = ref.shade_basic(g["position"], g["normal"], eye=g["eye"], light=g["light"][:3], light_w=g["light"][3],
                           material=ref.Material(m.emissive, m.ambient, m.diffuse, m.specular, m.shininess))
    inside = interior(g["mask"])
    assert inside.sum() > 2000
    diff = np.abs(image.astype(np.float64) / 255 - want)[inside]
    assert diff.max() <= 2 / 255, diff.max()
    assert (image[~g["mask"]] == 255).all()  # white background where nothing is drawn


def test_gbuffer_lighting_matches_reference(renderer, gl_ctx):
    s = scene(**{"light.directional": [0.3, 1.0, 0.5]})
    g = renderer.gbuffer(s)
    vec = ref.shading_vectors(g["position"], g["normal"], eye=g["eye"], light=g["light"][:3], light_w=0.0)
    inside = interior(g["mask"])
    assert np.abs(ref.lighting(vec["n_dot_l"]) - g["lighting"])[inside].max() < 1e-4
    assert np.isfinite(g["normal"][g["mask"]]).all()
    assert np.allclose(np.linalg.norm(g["normal"][g["mask"]], axis=-1), 1, atol=1e-4)


def test_vertex_lighting_is_interpolated_and_close(renderer, gl_ctx):
    frag = renderer.render(scene(**{"style.shader": "basic"})).astype(int)
    vert = renderer.render(scene(**{"style.shader": "basic", "style.lighting": "vertex"})).astype(int)
    d = np.abs(frag - vert)
    assert 0 < d.max() and d.mean() < 3


def ramps(s):
    from hatchgen.presets import load_ramp

    st = s.style
    w, soft = st.ramp_width, st.ramp_softness
    return (load_ramp("diffuse", width=w, bands=st.diffuse_bands, softness=soft),
            load_ramp("specular", width=w, threshold=st.specular_threshold, softness=soft),
            load_ramp("edge", width=w, threshold=st.edge_threshold, softness=soft))


def test_toon_bands_agree_with_reference_except_thin_boundary(renderer, gl_ctx):
    s = scene(**{"style.shader": "toon", "output.size": [128, 128]})
    image = renderer.render(s).astype(np.float64) / 255
    g = renderer.gbuffer(s)
    diffuse, specular, edge = ramps(s)
    m = s.material
    want = ref.shade_toon(g["position"], g["normal"], eye=g["eye"], light=g["light"][:3],
                          material=ref.Material(m.emissive, m.ambient, m.diffuse, m.specular, m.shininess),
                          diffuse_ramp=diffuse, specular_ramp=specular, edge_ramp=edge)
    inside = interior(g["mask"], 1)
    wrong = (np.abs(image - want).max(axis=-1) > 2 / 255) & inside
    assert wrong.sum() <= 0.01 * inside.sum(), wrong.sum()
    # the disagreements lie on band boundaries: within 1 px of a change in the reference
    edges = ndimage.morphological_gradient(np.round(want[..., 0] * 255), size=3) > 0
    assert not (wrong & ~ndimage.binary_dilation(edges)).any()


def test_toon_has_three_shades_plus_outline(renderer, gl_ctx):
    s = scene(**{"style.shader": "toon", "output.size": [160, 160]})
    image = renderer.render(s)
    mask = renderer.gbuffer(s)["mask"]
    colors, counts = np.unique(image[mask], axis=0, return_counts=True)
    major = {tuple(int(v) for v in c) for c, n in zip(colors, counts) if n > 0.002 * mask.sum()}
    assert counts[[tuple(int(v) for v in c) in major for c in colors]].sum() >= 0.99 * mask.sum()
    m = s.material
    k = lambda v: tuple(int(round(min(v, 1.0) * 255)) for _ in range(3))  # noqa: E731
    # dark band (Kd*0.5), lit band (Kd*1), highlight (Kd + Ks, clamped) and the outline (0)
    expected = {k(m.diffuse[0] * 0.5), k(m.diffuse[0]), k(m.diffuse[0] + m.specular[0]), (0, 0, 0)}
    assert major == expected, (major, expected)


def test_penink_brightness_rises_with_lighting(renderer, gl_ctx):
    s = scene(**{"style.highlights": False, "style.silhouettes": False, "output.size": [256, 256],
                 "light.directional": [0.96, 0.27, 1.0], "style.atlas_size": 128, "style.uv_scale": 4.0,
                 "camera.r": 2.8, "output.samples": 4})
    image = renderer.render(s).mean(axis=-1)
    g = renderer.gbuffer(s)
    inside = interior(g["mask"], 3)
    edges = np.linspace(0, 1, 9)
    means = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        sel = inside & (g["lighting"] >= lo) & (g["lighting"] < hi)
        assert sel.sum() > 200, (lo, sel.sum())  # each bin spans several stroke periods
        means.append(image[sel].mean())
    assert all(b > a for a, b in zip(means, means[1:])), means


def test_texture_lod_returns_uploaded_levels(gl_ctx):
    """Distinct values per level and tone (not a box filter of level 0): textureLod must return them."""
    import moderngl

    from renderer.gpu.textures import upload_packed_atlas

    levels = tuple(np.stack([np.full((16 >> lvl, 16 >> lvl), 10 * lvl + 40 * t, np.uint8) for t in range(5)])
                   for lvl in range(5))
    atlas = Atlas(levels=levels, style="crosshatch", targets=(0, .2, .4, .6, .8), mips="strokes", seed=0)
    tex, has_mips = upload_packed_atlas(gl_ctx, atlas)
    assert has_mips
    prog = gl_ctx.program(
        vertex_shader="#version 330 core\nin vec2 p; void main() { gl_Position = vec4(p, 0.0, 1.0); }",
        fragment_shader="#version 330 core\nuniform sampler2DArray atlas; uniform float lod; uniform float layer;"
                        "out vec4 c; void main() { c = textureLod(atlas, vec3(0.3, 0.6, layer), lod); }")
    vbo = gl_ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], "f4").tobytes())
    vao = gl_ctx.vertex_array(prog, [(vbo, "2f", "p")])
    fbo = gl_ctx.simple_framebuffer((4, 4))
    fbo.use()
    fbo.clear()
    gl_ctx.disable(moderngl.DEPTH_TEST)
    tex.use(0)
    try:
        for layer in range(2):
            for lvl in range(5):
                prog["lod"].value = float(lvl)
                prog["layer"].value = float(layer)
                vao.render(moderngl.TRIANGLES)
                texel = np.frombuffer(fbo.read(components=4), np.uint8)[:4]
                tones = [min(3 * layer + c, 4) for c in range(4)]
                assert texel.tolist() == [10 * lvl + 40 * t for t in tones], (layer, lvl, texel)
    finally:
        gl_ctx.detect_framebuffer(0).use()  # never release the bound framebuffer (moderngl then fails the next use)
        for obj in (vao, vbo, prog, fbo, tex):
            obj.release()


SHADERS = [("basic", {}), ("basic", {"style.lighting": "vertex"}), ("toon", {}), ("penink", {}),
           ("penink", {"style.mode": "seed"}), ("penink", {"style.blend": False, "style.filter": "aniso16"}),
           ("wireframe", {}), ("textured", {}), ("textured", {"style.texture": "checker"})]


@pytest.mark.parametrize("shader, extra", SHADERS, ids=[f"{s}-{'-'.join(map(str, e.values()))}" for s, e in SHADERS])
def test_every_shader_renders_the_teapot(renderer, gl_ctx, shader, extra):
    s = scene(**{"mesh.source": "teapot", "mesh.tessellation": 3, "style.shader": shader, "output.samples": 4,
                 "camera.r": 3.2, **extra})
    image = renderer.render(s, atlas=synthetic_atlas())
    mask = renderer.gbuffer(s)["mask"]
    assert 0.1 < mask.mean() < 0.9
    assert (image[~ndimage.binary_dilation(mask, iterations=2)] == 255).all()  # background outside the teapot
    assert len(np.unique(image[mask], axis=0)) >= 2 and (image[mask] != 255).any()


def test_renders_are_deterministic_and_programs_cached(renderer, gl_ctx):
    s = scene(**{"style.shader": "penink"})
    atlas = synthetic_atlas()
    a = renderer.render(s, atlas=atlas)
    held = renderer.stats()
    b = renderer.render(s, atlas=atlas)
    assert np.array_equal(a, b) and renderer.stats() == held


def test_only_used_ramps_and_atlases_are_generated(gl_ctx, tmp_path, monkeypatch):
    from hatchgen import presets

    monkeypatch.setenv("HATCHGEN_CACHE", str(tmp_path / "cache"))  # empty cache: every use is a miss
    from renderer.gpu.pipeline import Renderer

    with Renderer(gl_ctx) as renderer:  # nothing cached in memory either
        start = len(presets.GENERATED)
        renderer.render(scene(**{"style.shader": "basic", "style.atlas": "stipple", "style.atlas_size": 32}))
        assert presets.GENERATED[start:] == []  # basic samples no atlas and no ramp
        renderer.render(scene(**{"style.shader": "toon", "style.highlights": False, "style.silhouettes": False,
                                 "style.ramp_width": 33, "style.atlas": "stipple", "style.atlas_size": 32}))
        made = presets.GENERATED[start:]
        assert [k.split("-")[1] for k in made] == ["diffuse"], made  # no specular, no edge ramp, no atlas
        renderer.render(scene(**{"style.shader": "penink", "style.highlights": False, "style.silhouettes": False,
                                 "style.atlas": "stipple", "style.atlas_size": 32}))
        made = presets.GENERATED[start + 1:]
    assert len(made) == 1 and made[0].startswith("atlas-stipple-32"), made


def test_no_highlights_penink_program_has_no_specular_code(renderer):
    s = scene(**{"style.highlights": False})
    vs, fs = renderer.sources(s, atlas=synthetic_atlas())
    code = "\n".join(line.split("//")[0] for line in (vs + fs).splitlines())
    assert "specTerm" not in code and "pow(" not in code and "uShininess" not in code
    vs, fs = renderer.sources(scene(), atlas=synthetic_atlas())
    assert "specTerm" in fs and "pow(" in fs


def test_packed_layout_matches_one_layer_per_tone():
    from renderer.gpu.textures import pack_tones

    atlas = synthetic_atlas(tones=7)
    packed = pack_tones(atlas.levels[2])
    for t in range(6):  # every adjacent pair shares one layer
        layer = min(t // 3, packed.shape[0] - 1)
        assert np.array_equal(packed[layer, ..., t - 3 * layer], atlas.levels[2][t])
        assert np.array_equal(packed[layer, ..., t + 1 - 3 * layer], atlas.levels[2][t + 1])


def test_bad_inputs_are_input_errors(renderer, gl_ctx):
    with pytest.raises(InputError, match=r"\[output\]\.samples: 16 exceeds"):
        renderer.render(scene(**{"output.samples": 16}))
    with pytest.raises(InputError, match=r"\[style\]\.mode: 'seed' needs a 5-tone atlas"):
        renderer.render(scene(**{"style.mode": "seed"}), atlas=synthetic_atlas(tones=4))


def test_missing_egl_library_gives_actionable_message():
    from renderer.gpu.context import GLContextError, create_context

    with pytest.raises(GLContextError) as info:
        create_context(libegl="/nonexistent/libEGL.so.1")
    text = str(info.value)
    assert "/nonexistent/libEGL.so.1" in text and "libegl1 libgl1-mesa-dri libegl-mesa0" in text
    assert "\n" not in text
    with pytest.raises(GLContextError, match="libGL=/nonexistent/libGL.so.1"):
        create_context(libgl="/nonexistent/libGL.so.1")


def test_cli_render_writes_png_and_rejects_bad_input(tmp_path, capsys):
    from PIL import Image

    from renderer.cli import main

    out = tmp_path / "t.png"
    rc = main(["render", "--mesh", "sphere", "--shader", "toon", "--size", "48x32", "--samples", "0",
               "--no-highlights", "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 0 and Image.open(out).size == (48, 32)
    assert "hatchrender: sphere:" in err  # mesh notes go to stderr
    assert main(["render", "--size", "48by32", "--out", str(tmp_path / "u.png")]) == 2
    assert "--size: '48by32' is not WxH" in capsys.readouterr().err
    assert main(["render", "--samples", "3", "--out", str(tmp_path / "v.png")]) == 2
    assert not (tmp_path / "u.png").exists() and not (tmp_path / "v.png").exists()
