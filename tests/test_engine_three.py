"""The three.js export, verified in three.js: headless Chromium (SwiftShader WebGL 2) loads the exported demo.

One browser run captures every page this module checks (the machine is small): the lit sphere's tone
curve against hatchrender's array mode for the same view, light and atlas; an orthographic quad that
samples mip level k; MeshToonMaterial with the exported ramps; the teapot demo with highlights and
silhouettes. Every page must load without a console error or warning.
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from hatchgen.pixels import brightness
import pytest
from scipy.ndimage import binary_erosion

import engine_harness as eh
from hatchgen.export import export_files, write_export
from hatchgen.mips import box_chain
from hatchgen.presets import load_atlas
from renderer.measure import tonecurve as tc
from renderer.measure.compare import measure_tone, tone_scene

SIZE = 256                      # sphere renders at 256²
RED = "ff0000"                  # background: never a gray, so it masks the object exactly
LOD_PAGES = [(1, 2), (2, 2), (3, 2), (2, 4)]   # (level k, tone t): tone 4 is in the second packed layer
BANDS = (2, 3, 5)


KNOT_SIZE = 512


def _write_knots(out):
    """The torus knot as two GLB files: its seamless uv (``hatchrender uv``) and its box projection."""
    import trimesh

    from renderer.cli.uv import seamless_model_bytes
    from renderer.meshes.shapes import torus_knot

    knot = torus_knot()
    (out / "knot_seamless.glb").write_bytes(seamless_model_bytes(knot, density=2.0, suffix=".glb"))
    box = trimesh.Trimesh(vertices=knot.positions, faces=knot.faces, vertex_normals=knot.normals,
                          visual=trimesh.visual.TextureVisuals(uv=knot.uv), process=False)
    (out / "knot_box.glb").write_bytes(box.export(file_type="glb"))


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    eh.require_browser()
    out = tmp_path_factory.mktemp("three")
    atlas = load_atlas("crosshatch", size=512)
    write_export(out, export_files(atlas, engine="three", bands=BANDS), last="crosshatch.hatching.json")
    eh.link_node_modules(out)
    _write_knots(out)
    scene = tone_scene(overrides={"output.size": [SIZE, SIZE], "output.samples": 0})
    view = eh.camera_query(scene, size=SIZE)
    light = "light=" + ",".join(repr(float(v)) for v in scene.light.directional)
    far = "light=" + ",".join(repr(float(v) * 1000.0) for v in scene.light.directional)   # ~ directional
    sphere = f"mesh=sphere&{view}&antialias=0&highlights=0&silhouettes=0&background={RED}"
    queries = {
        "hatching": sphere,
        "lighting": sphere + "&material=lighting",
        **{f"lod{k}_tone{t}": f"mesh=plane&size={SIZE}&antialias=0&lod={k}&tone={t}" for k, t in LOD_PAGES},
        **{f"toon{n}": f"mesh=sphere&{view}&antialias=0&material=toon&bands={n}&background={RED}" for n in BANDS},
        "teapot": f"size={SIZE}",
        "box": f"mesh=box&size={SIZE}&antialias=0&background={RED}",
        "teapot_fetch_all": f"size={SIZE}&fetch=all",
        # the same sphere lit by a far point light, a spot light and an added ambient light
        **{f"lighting_{kind}": f"mesh=sphere&{view.replace(light, far)}&antialias=0&material=lighting&lighttype={kind}"
                               f"&background={RED}" for kind in ("point", "spot")},
        "lighting_ambient": sphere + "&material=lighting&ambient=0.25",
        **{f"knot_{uv}": f"model=knot_{uv}.glb&size={KNOT_SIZE}&antialias=0&highlights=0&silhouettes=0&background={RED}"
           for uv in ("seamless", "box")},
    }
    shots = os.environ.get("HATCHGEN_README_SHOTS") == "1"   # make readme-shots: the README's picture
    if shots:
        queries["readme"] = "size=512&theta=1.25&phi=0.75&r=2.7"
    with eh.serve(out) as url:
        results = eh.capture(url, list(queries.values()), out)
    captured = dict(zip(queries, results))
    if shots:
        from renderer.cli.helpers import write_png

        readme = captured.pop("readme")
        assert readme["problems"] == [], readme["problems"]
        write_png(Path(__file__).resolve().parents[1] / "assets" / "readme" / "engine_three.png", readme["image"])
    return {"pages": captured, "atlas": atlas, "scene": scene}


def test_every_page_loads_without_console_problems(pages):
    for name, result in pages["pages"].items():
        assert result["problems"] == [], f"{name}: {result['problems']}"
        side = KNOT_SIZE if name.startswith("knot_") else SIZE
        assert result["image"].shape == (side, side, 3), name
    assert "SwiftShader" in pages["pages"]["teapot"]["renderer"]


def _three_curve(pages, window):
    hatching, lighting = pages["pages"]["hatching"]["image"], pages["pages"]["lighting"]["image"]
    mask = ~np.all(lighting == (255, 0, 0), axis=-1)
    assert mask.sum() > 0.4 * SIZE * SIZE
    assert np.array_equal(mask, ~np.all(hatching == (255, 0, 0), axis=-1)), "the two renders cover different pixels"
    return tc.tone_curve(lighting[..., 0] / 255.0, brightness(hatching), mask, window=window)


def test_sphere_tone_curve_is_monotone_and_matches_hatchrender(pages, renderer):
    ours = measure_tone(renderer, pages["scene"], pages["atlas"], window="auto")
    three = _three_curve(pages, ours["window"])
    assert three["spearman"] >= 0.99 and three["reversal"] <= 0.03, (three["spearman"], three["reversal"])
    both = [(a, b) for a, b in zip(three["curve"], ours["curve"]) if np.isfinite(a) and np.isfinite(b)]
    assert len(both) >= 24, f"only {len(both)} lighting bins in common"
    worst = max(abs(a - b) for a, b in both)
    assert worst <= 0.05, f"three.js differs from hatchrender's array mode by {worst:.3f} in a lighting bin"
    assert three["tonal_range"] > 0.5


def test_a_flat_face_at_a_grazing_angle_keeps_its_hatching(pages, renderer):
    """The default camera sees the box's top at N.V about 0.3, below the edge ramp's step everywhere: the
    material keeps the edge ramp to a band along the silhouette (as hatchrender's edge_pars chunk), so the
    top is hatched (the plain ramp at N.V inked all of it: mean brightness under 0.05)."""
    from renderer.meshes import box

    g = renderer.gbuffer(pages["scene"].replace(**{"camera.theta": 1.2, "camera.phi": 0.0, "camera.r": 3.5,
                                                    "camera.fov": 40.0}), mesh=box())
    top = g["mask"] & (g["normal"][..., 1] > 0.99)
    top &= np.roll(top, 3, 0) & np.roll(top, -3, 0) & np.roll(top, 3, 1) & np.roll(top, -3, 1)   # away from its rim
    image = pages["pages"]["box"]["image"]
    assert top.sum() > 500 and not np.any(np.all(image[top] == (255, 0, 0), axis=-1)), "the box is not where expected"
    assert brightness(image)[top].mean() > 0.3, f"the top face is {brightness(image)[top].mean():.3f} bright"


def test_one_fetch_per_fragment_draws_what_fetching_every_layer_draws(pages):
    one, every = pages["pages"]["teapot"]["image"], pages["pages"]["teapot_fetch_all"]["image"]
    assert (one < 128).mean() > 0.02   # ink on the teapot
    assert np.array_equal(one, every)


def test_point_spot_and_ambient_lights_drive_the_tone(pages):
    directional = pages["pages"]["lighting"]["image"][..., 0].astype(np.float64) / 255.0
    mask = ~np.all(pages["pages"]["lighting"]["image"] == (255, 0, 0), axis=-1)
    for kind in ("point", "spot"):
        lit = pages["pages"][f"lighting_{kind}"]["image"][..., 0].astype(np.float64) / 255.0
        assert np.abs(lit - directional)[mask].max() <= 2.5 / 255, kind   # a light 1000x farther ~ a sun
    ambient = pages["pages"]["lighting_ambient"]["image"][..., 0].astype(np.float64) / 255.0
    assert np.abs(ambient - np.minimum(directional + 0.25, 1.0))[mask].max() <= 1.5 / 255


@pytest.mark.parametrize("level, tone", LOD_PAGES)
def test_far_view_samples_hatchgens_own_level(pages, level, tone):
    image = pages["pages"][f"lod{level}_tone{tone}"]["image"][::-1, :, 0].astype(np.float64)  # rows from v = 0
    atlas = pages["atlas"]
    side = atlas.size >> level
    own = np.tile(atlas.levels[level][tone], (SIZE // side, SIZE // side)).astype(np.float64)
    box = np.tile(box_chain(atlas.levels[0])[level][tone], (SIZE // side, SIZE // side)).astype(np.float64)
    to_own = np.abs(image - own).mean() / 255.0
    stroke_vs_box = np.abs(own - box).mean() / 255.0
    to_box = np.abs(image - box).mean() / 255.0
    assert stroke_vs_box > 0.02, "this level does not tell stroke mips from box mips"
    assert to_own <= 0.001, (to_own, stroke_vs_box)   # 0 here: the texels of level k, exactly
    assert to_box > 0.9 * stroke_vs_box


@pytest.mark.parametrize("bands", BANDS)
def test_toon_ramp_gives_exactly_n_shades_in_the_right_places(pages, bands):
    image = pages["pages"][f"toon{bands}"]["image"]
    lighting = pages["pages"]["lighting"]["image"][..., 0] / 255.0
    mask = ~np.all(image == (255, 0, 0), axis=-1)
    shades, index = np.unique(image[mask].astype(np.int64) @ [65536, 256, 1], return_inverse=True)
    assert len(shades) == bands, f"{len(shades)} shades for a ramp of {bands} bands"
    band = np.minimum((lighting[mask] * bands).astype(int), bands - 1)   # hatchgen: band k of max(N.L, 0)
    # away from band edges, and off the rim (where the interpolated normal faces away from the camera, the
    # hatching material lights the flipped normal, as hatchrender does; MeshToonMaterial does not)
    inside = np.abs(lighting[mask] * bands - np.rint(lighting[mask] * bands)) > 0.05
    inside &= binary_erosion(mask, iterations=3)[mask]
    assert inside.sum() > 1000
    assert np.array_equal(index[inside], band[inside])


def test_the_seamless_coordinates_of_hatchrender_uv_hatch_the_knot_without_seams_in_three(pages):
    """``hatchrender uv`` writes a GLB whose uv is the seamless parameterization; three.js's GLTFLoader and the
    exported material draw it with a seam share (renderer.measure.stroke_metrics, here without the G-buffer:
    the inner occlusions count too) well under the box projection's (the knot's own fallback uv)."""
    from renderer.measure import stroke_metrics as sm

    share = {}
    for uv in ("seamless", "box"):
        page = pages["pages"][f"knot_{uv}"]
        assert page["problems"] == [], page["problems"]
        image = page["image"]
        mask = ~np.all(image == (255, 0, 0), axis=-1)
        assert mask.mean() > 0.1
        share[uv] = sm.seam_share(brightness(image), mask)["seam_share"]
    assert share["seamless"] < 0.6 * share["box"], share     # measured 0.154 against 0.362
