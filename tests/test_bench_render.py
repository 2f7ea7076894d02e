"""Render benchmark machinery: accuracy metric, sweep rows, Pareto marking, files, flat floor."""
from __future__ import annotations

import csv
import io

import numpy as np

from renderer.bench import sweep as rb
from renderer.bench import costs as rc


def small(size=64, samples=0, **changes):
    return rb.base_scene(size=size, samples=samples, atlas_size=64, **changes)


def test_area_downsample_is_the_block_mean():
    image = np.zeros((4, 4, 3), np.uint8)
    image[0, 0] = 255  # one of four pixels of the first block
    out = rb.area_downsample(image, 2)
    assert out.shape == (2, 2, 3)
    assert out[0, 0].tolist() == [0.25, 0.25, 0.25] and out[1:, :].max() == 0 and out[0, 1].max() == 0


def test_coverage_grows_and_shrinks_by_one_pixel():
    m = np.zeros((7, 7), bool)
    m[2:5, 2:5] = True
    assert rb.coverage(m).sum() == 25 and rb.coverage(m, dilate=-1).sum() == 1


def test_truth_scene_sets_the_ideal_knobs():
    s = small(size=100, samples=4, **{"style.filter": "nearest", "style.blend": False, "style.mode": "seed",
                                      "style.lighting": "vertex"})
    t = rb.truth_scene(s)
    assert t.output.size == (400, 400) and t.output.samples == 0
    # one truth whatever the anti-aliasing under test (edge AA with 0 samples would still run)
    assert rb.truth_scene(s.replace(**{"output.aa": "edge"})) == t and t.output.aa == "none"
    assert (t.style.filter, t.style.blend, t.style.mode, t.style.lighting) == ("aniso16", True, "array", "fragment")
    assert rb.truth_factor(small(size=4096)) == 2


def test_nearest_filter_is_less_accurate_than_aniso16_on_a_minified_plane(renderer):
    from renderer.meshes.primitives import quad

    plane = quad(half_size=1.0, repeats=6.0, axis="y")
    base = small(size=96, **{"camera.theta": 1.25, "camera.r": 2.2, "style.silhouettes": False,
                             "style.highlights": False})
    truths = rb.Truths(renderer)
    errors = {}
    for f in ("nearest", "aniso16"):
        scene = base.replace(**{"style.filter": f})
        image = renderer.render(scene, mesh=plane)
        errors[f] = rb.image_error(image, truths.image(scene, mesh=plane), truths.mask(scene, mesh=plane))
    assert truths.mask(base, mesh=plane).mean() > 0.3  # the plane covers the frame
    assert errors["nearest"] > 1.5 * errors["aniso16"], errors


def test_reference_error_of_fragment_phong_is_small(renderer):
    scene = small(**{"style.shader": "basic"})
    frag = rb.reference_error(renderer, scene, renderer.render(scene))
    assert frag < 0.01
    black = np.zeros(tuple(scene.output.size[::-1]) + (3,), np.uint8)
    assert rb.reference_error(renderer, scene, black) > 0.1


def test_sweep_rows_have_the_columns_and_a_valid_pareto_front(renderer):
    scenes = [small(**{"style.filter": "nearest"}), small(), small(**{"style.shader": "basic"}),
              small(**{"style.shader": "basic", "style.lighting": "vertex"})]
    info = {"renderer": renderer.ctx.info["GL_RENDERER"], "cpu": "cpu-x", "gpu": "none", "date": "2026-01-01"}
    rows = rb.run_sweep(renderer, scenes, frames=2, turntable_frames=2, info=info)
    from hatchgen.benchkit import csv_text

    parsed = list(csv.DictReader(io.StringIO(csv_text(rows, rb.COLUMNS))))
    assert len(parsed) == 4
    for col in ("stage", "shader", "config", "error", "ms", "pareto", "renderer", "readback_ms", "flicker", "cpu",
                "gpu", "date"):
        assert col in parsed[0]
    assert {r["stage"] for r in parsed} == {"render"} and parsed[0]["renderer"] == info["renderer"]
    assert all(float(r["ms"]) > 0 and float(r["readback_ms"]) >= 0 and 0 <= float(r["error"]) <= 1 for r in parsed)
    assert parsed[2]["ref_error"] != "" and parsed[0]["ref_error"] == ""
    for shader in ("penink", "basic"):
        group = [r for r in rows if r["shader"] == shader]
        assert any(r["pareto"] == 1 for r in group)
        for r in group:  # on the front exactly when no other row of its shader is no worse in both and better in one
            dominated = any(o is not r and o["error"] <= r["error"] and o["ms"] <= r["ms"]
                            and (o["error"] < r["error"] or o["ms"] < r["ms"]) for o in group)
            assert r["pareto"] == int(not dominated)


def test_flat_draw_writes_the_ink_colour_where_the_mesh_covers(renderer):
    scene = small(**{"style.ink": [0.2, 0.4, 0.6]})
    fbo = rb.flat_draw(renderer, scene)
    w, h = scene.output.size
    image = np.frombuffer(fbo.read(components=3, alignment=1), np.uint8).reshape(h, w, 3)[::-1]
    mask = renderer.gbuffer(scene)["mask"]
    assert mask.mean() > 0.1
    assert np.all(image[mask] == np.round(np.array([0.2, 0.4, 0.6]) * 255).astype(np.uint8))
    assert np.all(image[~rb.coverage(mask)] == 255)


def test_headline_and_files_name_the_machine(renderer, tmp_path):
    from renderer.cli.bench import write_results

    info = {"renderer": renderer.ctx.info["GL_RENDERER"], "cpu": "cpu-x", "gpu": "gpu-y", "date": "2026-01-01",
            "cores": 2, "load": "0"}
    rows = rb.run_sweep(renderer, [small(), small(**{"style.shader": "basic"})], frames=1, turntable_frames=0,
                        info=info)
    head, notes = rc.headline(renderer, size=(64, 48), frames=1, peer=False)
    assert notes[0].startswith("teapot penink 64x48: ") and "vs flat" in notes[0] and "ratio" in notes[0]
    assert len(head) == 6 and all(r["ms"] > 0 and r["fps"] > 0 for r in head)
    paths = write_results({"info": info, "rows": rows, "headline": head, "notes": notes, "quick": True, "frames": 1},
                          tmp_path, name="rb")
    md = (tmp_path / "rb.md").read_text()
    assert info["renderer"] in md and "cpu-x" in md and "gpu-y" in md and "★" in md
    text = (tmp_path / "rb.csv").read_text().splitlines()
    assert text[0].startswith("stage,shader,config,error,ms,pareto,renderer") and len(text) == 3
    from PIL import Image

    assert Image.open(tmp_path / "rb.png").size[0] > 100 and len(paths) == 4
