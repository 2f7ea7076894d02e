"""The Blender export, verified in Blender: ``blender -b --factory-startup --python`` runs the exported
script and EEVEE renders the lit sphere and the teapot with its node material.

One Blender process renders every job of this module (start-up and shader compilation dominate).
"""
from __future__ import annotations

import os
import subprocess
from pathlib import Path

import numpy as np

from hatchgen.pixels import brightness
import pytest
from PIL import Image

import engine_harness as eh
from hatchgen.export import export_files, write_export
from hatchgen.presets import load_atlas
from renderer.measure import tonecurve as tc
from renderer.measure.compare import tone_scene

SIZE = 256
LODS = (1, 2)
EEVEE_BLUR = 0.7   # px, see test_levels_option_shows_hatchgens_level_at_its_distance
HERE = Path(__file__).resolve().parent


def _srgb_to_linear(c):
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def _write_obj(mesh, path: Path):
    lines = [f"v {x:.7f} {y:.7f} {z:.7f}" for x, y, z in mesh.positions]
    lines += [f"vt {u:.7f} {v:.7f}" for u, v in mesh.uv]
    lines += [f"vn {x:.7f} {y:.7f} {z:.7f}" for x, y, z in mesh.normals]
    lines += ["f " + " ".join(f"{i + 1}/{i + 1}/{i + 1}" for i in face) for face in mesh.faces]
    path.write_text("\n".join(lines) + "\n")


@pytest.fixture(scope="module")
def renders(tmp_path_factory):
    eh.require_blender()
    from renderer.meshes import load_mesh

    out = tmp_path_factory.mktemp("blender")
    atlas = load_atlas("crosshatch", size=512)
    write_export(out, export_files(atlas, engine="blender"), last="crosshatch_material.py")
    _write_obj(load_mesh("teapot", tessellation=8), out / "teapot.obj")
    scene = tone_scene(overrides={"output.size": [SIZE, SIZE], "output.samples": 0})
    cam = {k: float(getattr(scene.camera, k)) for k in ("theta", "phi", "r", "fov")}
    light = [float(v) for v in scene.light.directional]
    sphere = {"script": str(out / "crosshatch_material.py"), "mesh": "sphere", "size": SIZE, "camera": cam,
              "light": light, "shadows": False}
    flat = {"uv_scale": [4, 2], "silhouettes": False, "highlights": False}
    jobs = {
        "lighting": {**sphere, "material": {"output": "lighting"}},
        "hatching": {**sphere, "material": flat},
        **{f"plane_lod{k}": {**sphere, "mesh": "plane", "camera": {"ortho_distance": 2.0 ** k},
                             "material": {**flat, "uv_scale": [SIZE / (512 >> k)] * 2, "levels": 10, "lod_distance": 1.0,
                                          "tone": 2}} for k in LODS},
        "teapot": {**sphere, "mesh": str(out / "teapot.obj"), "shadows": True,
                   "camera": {"theta": 1.2, "phi": 0.0, "r": 3.5, "fov": 40.0}, "light": [0.72, 0.7, 0.39],
                   "material": {"highlights": True, "levels": 4, "lod_distance": 2.0}},
    }
    shots = os.environ.get("HATCHGEN_README_SHOTS") == "1"
    if shots:
        jobs["readme"] = {**jobs["teapot"], "size": 512, "samples": 16, "filter_size": 1.5,
                          "camera": {"theta": 1.25, "phi": 0.75, "r": 2.7, "fov": 40.0}}
    for name, job in jobs.items():
        job["out"] = str(out / f"{name}.png")
    (out / "jobs.json").write_text(__import__("json").dumps({"jobs": list(jobs.values())}))
    done = subprocess.run(["blender", "-b", "--factory-startup", "--python", str(HERE / "engines" / "blender_render.py"),
                           "--", str(out / "jobs.json")], capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    assert "Error" not in done.stderr.replace("EGL Error", "").replace("egl error", ""), done.stderr[-3000:]
    images = {name: np.asarray(Image.open(job["out"]).convert("RGBA")) for name, job in jobs.items()}
    if shots:
        from renderer.cli.helpers import write_png

        rgba = images.pop("readme").astype(np.float64) / 255.0
        white = rgba[..., :3] * rgba[..., 3:] + (1.0 - rgba[..., 3:])
        write_png(HERE.parent / "assets" / "readme" / "engine_blender.png", np.rint(white * 255).astype(np.uint8))
    return {"images": images, "atlas": atlas, "scene": scene, "log": done.stdout}


def _curve(renders, name, window):
    lit, image = renders["images"]["lighting"], renders["images"][name]
    mask = (lit[..., 3] == 255) & (image[..., 3] == 255)
    assert mask.sum() > 0.4 * SIZE * SIZE
    lighting = _srgb_to_linear(lit[..., 0] / 255.0)
    return tc.tone_curve(lighting, brightness(image[..., :3]), mask, window=window)


def _window(renders, renderer):
    g = renderer.gbuffer(renders["scene"])
    atlas = renders["atlas"]
    return tc.stroke_window(atlas.levels[0], atlas.darkness()[:, 0], g["uv"], g["mask"])


def test_exported_script_renders_the_sphere_with_a_monotone_tone_curve(renders, renderer):
    from renderer.measure.compare import measure_tone

    ours = measure_tone(renderer, renders["scene"], renders["atlas"], window="auto")
    stats = _curve(renders, "hatching", ours["window"])
    assert stats["spearman"] >= 0.99, stats["spearman"]
    assert stats["reversal"] <= 0.03 and stats["tonal_range"] > 0.5, (stats["reversal"], stats["tonal_range"])
    both = [abs(a - b) for a, b in zip(stats["curve"], ours["curve"]) if np.isfinite(a) and np.isfinite(b)]
    assert len(both) >= 24 and max(both) <= 0.05, max(both)   # EEVEE tone against hatchrender's array mode


@pytest.mark.parametrize("level", LODS)
def test_levels_option_shows_hatchgens_level_at_its_distance(renders, level):
    """build_material(levels=...) at view depth lod_distance * 2**k draws hatchgen's level k, not a box mip.

    EEVEE's frame here is the texels seen through a small blur (a Gaussian of about 0.7 px fits it to
    0.007; it stays with one sample and filter_size 0), so both references get the same blur.
    """
    from scipy.ndimage import gaussian_filter

    from hatchgen.mips import box_chain

    image = renders["images"][f"plane_lod{level}"]
    assert (image[..., 3] == 255).all()
    drawn = image[::-1, :, 0].astype(np.float64)   # rows from v = 0
    atlas = renders["atlas"]
    reps = SIZE // (atlas.size >> level)
    own = gaussian_filter(np.tile(atlas.levels[level][2], (reps, reps)).astype(np.float64), EEVEE_BLUR, mode="wrap")
    box = gaussian_filter(np.tile(box_chain(atlas.levels[0])[level][2], (reps, reps)).astype(np.float64), EEVEE_BLUR,
                          mode="wrap")
    to_own, to_box = np.abs(drawn - own).mean() / 255, np.abs(drawn - box).mean() / 255
    stroke_vs_box = np.abs(own - box).mean() / 255
    assert to_own < 0.1 * stroke_vs_box and to_box > 0.9 * stroke_vs_box, (to_own, to_box, stroke_vs_box)


def test_teapot_renders_with_ink_paper_and_silhouettes(renders):
    image = renders["images"]["teapot"]
    mask = image[..., 3] == 255
    gray = image[..., 0][mask]
    assert 0.1 * SIZE * SIZE < mask.sum() < 0.6 * SIZE * SIZE
    assert (gray < 40).mean() > 0.05 and (gray > 215).mean() > 0.2


def test_exported_script_runs_as_is_on_blenders_default_scene(tmp_path):
    """`blender -b --factory-startup --python <name>_material.py`: builds the material, assigns it to the
    selected default cube; Blender's own render of its default scene then shows the cube hatched."""
    eh.require_blender()
    write_export(tmp_path, export_files(load_atlas("crosshatch", size=256), engine="blender"), last="crosshatch_material.py")
    small = ("import bpy; s = bpy.context.scene; s.render.resolution_x = s.render.resolution_y = 128; "
             "s.render.resolution_percentage = 100; s.eevee.taa_render_samples = 1")
    done = subprocess.run(["blender", "-b", "--factory-startup", "--python", str(tmp_path / "crosshatch_material.py"),
                           "--python-expr", small, "-o", str(tmp_path / "frame_#"), "-F", "PNG", "-f", "1"],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0 and "hatchgen: built material 'hatchgen crosshatch'" in done.stdout, done.stdout[-2000:]
    frame = np.asarray(Image.open(tmp_path / "frame_1.png").convert("L")).astype(int)
    background = np.bincount(frame.ravel()).argmax()
    cube = frame[np.abs(frame - background) > 4]
    assert cube.size > 0.08 * frame.size and (cube < 80).mean() > 0.02 and (cube > 200).mean() > 0.2 and cube.std() > 40
