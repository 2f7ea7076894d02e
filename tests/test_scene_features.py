"""Scene features beyond the seed: parts, threshold mode, outlines (screen, hull), gooch, stroke direction, paper grain."""
from __future__ import annotations

from conftest import make_scene

from pathlib import Path

import numpy as np
import pytest
from scipy import ndimage, stats

from hatchgen.errors import InputError
from renderer.scene import effects, load_scene, parse_scene

SCENES = Path(__file__).resolve().parents[1] / "assets" / "scenes"


def scene(**changes):
    return make_scene("teapot", **changes)


def sphere(**changes):
    base = {"output.size": [256, 256], "output.samples": 4, "mesh.source": "sphere", "mesh.tessellation": 10,
            "camera.r": 2.8, "camera.theta": 1.3, "light.directional": [0.96, 0.27, 1.0], "style.atlas_size": 128,
            "style.uv_scale": 4.0, "style.highlights": False, "style.silhouettes": False}
    return parse_scene({}).replace(**{**base, **changes})


def spearman_of_tone(renderer, s, window=7, bins=10):
    """Rendered brightness (box-averaged over ~a stroke period) against the G-buffer lighting, per bin."""
    image = renderer.render(s).mean(axis=-1) / 255.0
    g = renderer.gbuffer(s)
    try:
        from renderer.measure.tonecurve import tone_curve

        return float(tone_curve(g["lighting"], image, g["mask"], window=window, bins=bins)["spearman"])
    except ImportError:  # pragma: no cover - own small version
        inside = ndimage.binary_erosion(g["mask"], iterations=window)
        smooth = ndimage.uniform_filter(image, window)
        edges = np.linspace(0, 1, bins + 1)
        centres, means = [], []
        for lo, hi in zip(edges[:-1], edges[1:]):
            sel = inside & (g["lighting"] >= lo) & (g["lighting"] < hi)
            if sel.sum() > 50:
                centres.append(0.5 * (lo + hi))
                means.append(smooth[sel].mean())
        return float(stats.spearmanr(centres, means)[0])


# -- scenes ------------------------------------------------------------------
@pytest.mark.parametrize("name", ["multi_atlas_teapot", "threshold_teapot", "threshold_sphere_stipple",
                                  "edges_screen_teapot", "edges_hull_teapot", "gooch_teapot",
                                  "direction_surface_teapot", "direction_screen_teapot", "paper_grain_teapot"])
def test_feature_scene_asks_for_its_feature(name):
    feature = {"multi_atlas_teapot": "PARTS", "threshold_teapot": "MODE_THRESHOLD",
               "threshold_sphere_stipple": "MODE_THRESHOLD", "edges_screen_teapot": "OUTLINE_SCREEN",
               "edges_hull_teapot": "OUTLINE_HULL", "gooch_teapot": "SHADER_GOOCH",
               "direction_surface_teapot": "DIRECTION_SURFACE", "direction_screen_teapot": "DIRECTION_SCREEN",
               "paper_grain_teapot": "PAPER_GRAIN"}[name]
    s = load_scene(SCENES / f"{name}.toml")
    assert feature in effects(s)
    assert feature not in effects(parse_scene({}))  # the default scene pays for none of them


# -- 1. parts ----------------------------------------------------------------
def test_parts_draw_their_own_style_in_one_frame(renderer, gl_ctx):
    s = scene(**{"parts.lid": {"ink": [1.0, 0.0, 0.0]}, "parts.spout": {"ink": [0.0, 0.0, 1.0]},
                 "style.silhouettes": False})
    image = renderer.render(s).astype(int)
    red = (image[..., 0] > 150) & (image[..., 1] < 80) & (image[..., 2] < 80)
    blue = (image[..., 2] > 150) & (image[..., 0] < 80) & (image[..., 1] < 80)
    black = (image.max(axis=-1) < 60)
    assert red.sum() > 20 and blue.sum() > 20 and black.sum() > 100
    # the lid is on top: red ink above the (black) body ink
    assert np.flatnonzero(red.any(axis=1)).mean() < np.flatnonzero(black.any(axis=1)).mean()
    # same features -> same program (ink is a uniform): one program serves all parts
    n = renderer.stats()["programs"]
    renderer.render(s)
    assert renderer.stats()["programs"] == n


def test_parts_with_other_atlas_generate_only_that_atlas(renderer, gl_ctx):
    from hatchgen import presets

    start = len(presets.GENERATED)
    renderer.render(scene(**{"style.atlas_size": 32, "style.atlas_seed": 9191, "parts.lid": {"atlas": "stipple"}}))
    made = [k.split("-")[1] for k in presets.GENERATED[start:] if k.startswith("atlas")]
    assert sorted(made) == ["crosshatch", "stipple"], made


def test_unknown_part_lists_the_mesh_groups(renderer, gl_ctx):
    with pytest.raises(InputError, match=r"\[parts\.lids\]: 'lids' is not a part of teapot "
                                         r"\(allowed: body, handle, spout, lid\)"):
        renderer.render(scene(**{"parts.lids": {"atlas": "stipple"}}))


@pytest.mark.parametrize("table, message", [
    ({"lid": {"atlass": "stipple"}}, r"\[parts\.lid\]\.atlass: unknown key \(did you mean 'atlas'\?\)"),
    ({"lid": {"atlas": "stippled"}}, r"\[parts\.lid\]\.atlas: 'stippled' is not a known atlas"),
    ({"lid": {"outline": "hull"}}, r"\[parts\.lid\]\.outline: unknown key \(a whole-frame key"),
    ({"lid": {"diffuse": [2, 2]}}, r"\[parts\.lid\]\.diffuse: \[2, 2\] is not a list of 3"),
])
def test_bad_part_keys_name_the_part(table, message):
    with pytest.raises(InputError, match=message):
        parse_scene({"parts": table})


def test_parts_survive_replace_and_to_dict():
    s = parse_scene({"parts": {"lid": {"atlas": "stipple", "diffuse": [0.5, 0.5, 0.5]}}})
    t = s.replace(**{"style.shader": "penink", "parts.spout.atlas": "bricks"})
    assert t.part("lid").style.atlas == "stipple" and t.part("spout").style.atlas == "bricks"
    assert t.part("lid").material.diffuse == (0.5, 0.5, 0.5) and t.part("body").material.diffuse == (0.8, 0.8, 0.8)
    assert "parts" not in s.replace(**{"parts.lid": None}).to_dict()


# -- 2. threshold ------------------------------------------------------------
def test_threshold_levels_track_the_atlas_darkness():
    from hatchgen.presets import load_atlas
    from hatchgen.threshold import threshold_darkness, threshold_levels

    atlas = load_atlas("crosshatch", size=128)
    levels = threshold_levels(atlas, calibrate="bilinear")
    assert [lv.shape[:2] for lv in levels] == [lv.shape[1:] for lv in atlas.levels]
    positions = np.arange(atlas.tones) / (atlas.tones - 1)
    dark = np.stack([threshold_darkness(lv, positions) for lv in levels], axis=1)
    error = np.abs(dark - atlas.darkness()).max(axis=0)  # per level
    assert error.max() < 0.035, error  # every level (bilinear model: what the sampler draws)
    fine = threshold_darkness(levels[0], np.linspace(0, 1, 41))
    assert (np.diff(fine) >= 0).all() and fine[-1] > fine[0] + 0.5  # continuous, monotone tone
    assert np.array_equal(levels[0], threshold_levels(atlas, calibrate="bilinear")[0])  # deterministic


def test_threshold_program_samples_one_texture_not_the_array(renderer):
    vs, fs = renderer.sources(scene(**{"style.mode": "threshold"}))
    assert "uThreshold" in fs and "fwidth" in fs and "uAtlas" not in fs and "BLEND" not in fs
    vs, fs = renderer.sources(scene())
    assert "uThreshold" not in fs and "fwidth" not in fs


def test_threshold_tone_curve_is_monotone_and_crisp(renderer, gl_ctx):
    s = sphere(**{"style.mode": "threshold"})
    assert spearman_of_tone(renderer, s) >= 0.95
    image = renderer.render(s.replace(**{"output.samples": 0})).mean(axis=-1)
    array = renderer.render(s.replace(**{"output.samples": 0, "style.mode": "array"})).mean(axis=-1)
    mask = renderer.gbuffer(s)["mask"]
    grey = lambda im: ((im[mask] > 40) & (im[mask] < 215)).mean()  # noqa: E731
    assert grey(image) < grey(array)  # crisper strokes than array blending


# -- 3. outlines -------------------------------------------------------------
@pytest.mark.parametrize("outline", ["screen", "hull"])
def test_outline_keeps_tone_monotone_and_draws_edges(renderer, gl_ctx, outline):
    s = sphere(**{"style.silhouettes": True, "style.outline": outline, "style.outline_width": 3.0})
    assert spearman_of_tone(renderer, s) >= 0.95
    image = renderer.render(s).mean(axis=-1)
    plain = renderer.render(s.replace(**{"style.outline": "none"})).mean(axis=-1)
    mask = renderer.gbuffer(s)["mask"]
    rim = ndimage.binary_dilation(mask, iterations=3) & ~ndimage.binary_erosion(mask, iterations=3)
    assert image[rim].mean() < plain[rim].mean() - 40  # a dark line along the silhouette
    far = ~ndimage.binary_dilation(mask, iterations=6)
    assert (image[far] == 255).all()


def test_outline_passes_exist_only_when_asked(gl_ctx):
    from renderer.gpu.pipeline import Renderer

    with Renderer(gl_ctx) as fresh:
        fresh.render(scene(**{"style.outline": "ramp"}))
        ramp = fresh.stats()
        assert (ramp["programs"], ramp["vertex_arrays"], ramp["buffers"]) == (1, 1, 2), ramp  # no pass objects
        fresh.render(scene(**{"style.outline": "hull"}))
        hull = fresh.stats()  # its own program (no edge ramp) + the hull and crease-line programs and buffers
        assert hull["programs"] == ramp["programs"] + 3 and hull["buffers"] > ramp["buffers"], hull
    assert "SILHOUETTES" not in effects(scene(**{"style.outline": "hull"}))
    assert not {"OUTLINE_HULL", "SILHOUETTES"} & effects(scene(**{"style.outline": "hull", "style.silhouettes": False}))


def test_crease_edges_of_the_teapot():
    from renderer.gpu.edges import crease_edges
    from renderer.meshes import load_mesh

    m = load_mesh("teapot", tessellation=6)
    sharp = crease_edges(m.positions, m.faces, crease_angle=60)
    none = crease_edges(m.positions, m.faces, crease_angle=180)
    assert 0 < len(sharp) < 0.1 * 3 * m.n_faces and len(none) <= len(sharp)  # boundaries only at 180


def test_hull_outline_width_grows_the_silhouette(renderer, gl_ctx):
    thin = renderer.render(scene(**{"style.outline": "hull", "style.outline_width": 1.0})).max(axis=-1) < 128
    thick = renderer.render(scene(**{"style.outline": "hull", "style.outline_width": 5.0})).max(axis=-1) < 128
    assert thick.sum() > thin.sum() + 100


# -- 4. gooch ----------------------------------------------------------------
def test_gooch_matches_the_formula(renderer, gl_ctx):
    s = scene(**{"style.shader": "gooch", "style.highlights": False, "style.silhouettes": False,
                 "mesh.source": "sphere", "gooch.alpha": 0.3, "gooch.beta": 0.6})
    image = renderer.render(s).astype(np.float64) / 255
    g = renderer.gbuffer(s)
    light = g["light"]
    to_light = light[:3] - g["position"] * light[3]
    to_light /= np.linalg.norm(to_light, axis=-1, keepdims=True)
    n_dot_l = np.einsum("...i,...i", g["normal"], to_light)
    kd, gd = np.array(s.material.diffuse), s.gooch
    cool, warm = np.array(gd.cool) + gd.alpha * kd, np.array(gd.warm) + gd.beta * kd
    t = (0.5 * (1 + n_dot_l))[..., None]
    want = np.clip(t * warm + (1 - t) * cool, 0, 1)
    inside = ndimage.binary_erosion(g["mask"], iterations=2)
    assert np.abs(image - want)[inside].max() <= 2 / 255
    assert "uWarm" in renderer.sources(s)[1] and "uWarm" not in renderer.sources(scene())[1]


# -- 5. direction ------------------------------------------------------------
def test_direction_changes_the_lookup_only_when_asked(renderer, gl_ctx):
    uv = renderer.sources(scene(**{"style.mapping": "uv"}))[1]
    surface = renderer.sources(scene(**{"style.direction": "surface", "style.mapping": "uv"}))[1]
    screen = renderer.sources(scene(**{"style.direction": "screen"}))[1]
    assert "textureGrad" not in uv and "set_direction" not in uv
    assert "textureGrad" in surface and "atan" in surface and "uScreenTile" not in surface
    assert "uScreenTile" in screen and "atan" not in screen
    a = renderer.render(scene()).astype(int)
    b = renderer.render(scene(**{"style.direction": "surface"})).astype(int)
    c = renderer.render(scene(**{"style.direction": "screen"})).astype(int)
    assert np.abs(a - b).mean() > 2 and np.abs(a - c).mean() > 2


def test_screen_direction_is_fixed_on_the_page(renderer, gl_ctx):
    """Rotating the object under a fixed page pattern: strokes stay where they are on screen."""
    s = sphere(**{"style.direction": "screen", "output.samples": 0, "light.directional": [0, 0.3, 1.0]})
    a = renderer.render(s).mean(axis=-1)
    b = renderer.render(s.replace(**{"camera.phi": 0.3, "light.directional": [0.3, 0.3, 0.95]})).mean(axis=-1)
    mask = renderer.gbuffer(s)["mask"]
    both = ndimage.binary_erosion(mask, iterations=8)
    assert np.corrcoef(a[both], b[both])[0, 1] > 0.3


@pytest.mark.parametrize("direction", ["surface", "screen"])
def test_direction_keeps_tone_monotone(renderer, gl_ctx, direction):
    assert spearman_of_tone(renderer, sphere(**{"style.direction": direction})) >= 0.95


# -- 6. paper ----------------------------------------------------------------
def test_paper_grain_is_seeded_and_covers_the_page(renderer, gl_ctx):
    from hatchgen.paper import make_paper_grain

    g = make_paper_grain(size=64, seed=3)
    assert np.array_equal(g, make_paper_grain(size=64, seed=3)) and g.std() > 5
    with pytest.raises(InputError, match="paper grain size: 100"):
        make_paper_grain(size=100)
    s = scene(**{"style.paper_texture": "grain", "style.paper_strength": 0.3})
    image = renderer.render(s)
    mask = renderer.gbuffer(s)["mask"]
    background = image[~ndimage.binary_dilation(mask, iterations=3)].mean(axis=-1)
    assert background.std() > 3 and background.min() >= 255 * 0.7 - 1
    plain = renderer.render(scene())
    assert (plain[~ndimage.binary_dilation(mask, iterations=3)] == 255).all()


def _folded_strip(depth: float, *, occluder: float | None = None):
    """Two flat quads meeting along the vertical line x = 0 at z = -depth/2 (valley, seen from +z) for
    depth > 0, or at z = +depth/2 ... (ridge) for depth < 0: one crease edge, its outer edges boundaries."""
    from renderer.meshes.mesh import Mesh

    zc, zs = -0.5 * depth, 0.5 * depth
    quads = [[(-0.6, -0.5, zs), (0.0, -0.5, zc), (0.0, 0.5, zc), (-0.6, 0.5, zs)],
             [(0.0, -0.5, zc), (0.6, -0.5, zs), (0.6, 0.5, zs), (0.0, 0.5, zc)]]
    if occluder is not None:   # a flat card in front of the crease's middle, at z = occluder
        quads.append([(-0.25, -0.25, occluder), (0.25, -0.25, occluder), (0.25, 0.25, occluder),
                      (-0.25, 0.25, occluder)])
    positions, normals, faces = [], [], []
    for quad in quads:
        p = np.array(quad, np.float64)
        n = np.cross(p[1] - p[0], p[3] - p[0])
        base = len(positions)
        positions.extend(p)
        normals.extend([n / np.linalg.norm(n)] * 4)
        faces.extend([[base, base + 1, base + 2], [base, base + 2, base + 3]])
    positions = np.array(positions)
    return Mesh(positions=positions, normals=np.array(normals), uv=positions[:, :2] + 0.5,
                faces=np.array(faces, np.int64))


def _crease_scene(*, samples):
    """Hull outline with red ink over a white, unlit (ambient-only) basic surface, camera down the crease."""
    return parse_scene({}).replace(**{
        "output.size": [192, 192], "output.samples": samples, "style.shader": "basic", "style.highlights": False,
        "style.outline": "hull", "style.outline_width": 3.0, "style.crease_angle": 20.0,
        "style.ink": [1.0, 0.0, 0.0], "camera.theta": 1.5707963, "camera.phi": 1.5707963, "camera.r": 2.4,
        "light.directional": [0.0, 0.0, 1.0], "material.ambient": [1.0, 1.0, 1.0],
        "material.diffuse": [0.0, 0.0, 0.0], "material.specular": [0.0, 0.0, 0.0]})


@pytest.mark.parametrize("depth", [0.7, -0.7, 0.15])   # valley (faces ~50 deg to the view plane), ridge, shallow
def test_hull_crease_line_is_solid_along_the_crease(renderer, gl_ctx, depth):
    """The crease line is not dotted: every pixel along the middle of a known crease is ink.

    Before the lines were lifted towards the eye (a fixed NDC bias of 2e-4), the faces of a valley crease
    rose in front of the line within its width and most of it lost the depth test.
    """
    s = _crease_scene(samples=4)
    image = renderer.render(s, mesh=_folded_strip(depth)).astype(int)
    red = (image[..., 0] > 160) & (image[..., 1] < 90) & (image[..., 2] < 90)
    column = red[:, 94:98]                                   # the crease projects onto x = 0: the centre column
    rows = np.flatnonzero(red.any(axis=1))
    middle = column[rows.min() + 20:rows.max() - 20]        # away from the ends (boundary lines, caps)
    assert middle.shape[0] > 60
    assert middle.any(axis=1).mean() == 1.0, f"{middle.any(axis=1).mean():.2f} of the crease rows are ink"
    faces = red[rows.min() + 20:rows.max() - 20]
    assert not faces[:, 60:80].any() and not faces[:, 112:132].any()   # the faces themselves are not ink


def test_hull_crease_line_stays_hidden_behind_an_occluder(renderer, gl_ctx):
    """The lift towards the eye is a few line widths, not more: a card 0.25 in front still hides the crease."""
    s = _crease_scene(samples=0)
    image = renderer.render(s, mesh=_folded_strip(0.3, occluder=0.1)).astype(int)
    red = (image[..., 0] > 160) & (image[..., 1] < 90) & (image[..., 2] < 90)
    behind = red[80:112, 94:98]                          # the crease's middle, behind the card
    assert not behind.any()
    assert red[48:62, 94:98].any(axis=1).all()           # but visible above the card


def test_threshold_calibration_is_a_scene_choice_that_reaches_the_texture(renderer):
    """[style].threshold_calibration picks the threshold texture: the two calibrations draw different frames."""
    base = {"style.mode": "threshold", "style.atlas_size": 64, "output.size": [64, 64]}
    fast = renderer.render(scene(**base))
    exact = renderer.render(scene(**base, **{"style.threshold_calibration": "bilinear"}))
    assert fast.shape == exact.shape and np.abs(fast.astype(int) - exact.astype(int)).mean() > 0.5
    with pytest.raises(InputError, match=r"\[style\]\.threshold_calibration"):
        scene(**{"style.threshold_calibration": "cubic"})
