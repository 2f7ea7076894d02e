"""Golden images (SSIM >= 0.98), compared only when GL_RENDERER is llvmpipe.

Regenerate: ``make goldens`` (= ``HATCHGEN_REGEN_GOLDENS=1 pytest tests/test_golden.py``).
On failure the rendered image and an amplified difference go to ``tests/golden/diff/``.
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from renderer.scene import parse_scene

GOLDEN = Path(__file__).resolve().parent / "golden"
THRESHOLD = 0.98
REGEN = os.environ.get("HATCHGEN_REGEN_GOLDENS") == "1"

CASES = {
    "basic_fragment": {"style.shader": "basic"},
    "basic_vertex": {"style.shader": "basic", "style.lighting": "vertex"},
    "toon": {"style.shader": "toon"},
    "penink_array": {},
    "penink_array_nohighlights": {"style.highlights": False, "style.blend": False},
    "penink_seed": {"style.mode": "seed"},
    "wireframe": {"style.shader": "wireframe"},
    "textured_checker": {"style.shader": "textured", "style.texture": "checker"},
}


def golden_atlas(size=128, tones=5):
    """A fixed numpy hatching atlas (diagonal lines, cross lines from tone 3), so that the renderer's
    goldens do not change when hatchgen's generator does (hatchgen has its own tests)."""
    from hatchgen.atlas import Atlas
    from hatchgen.mips import box_chain

    y, x = np.mgrid[0:size, 0:size]
    tiles = []
    for t in range(tones):
        ink = ((x + y) % 8) < t * 1.6
        if t >= 3:
            ink |= ((x - y) % 8) < (t - 2.5) * 2
        tiles.append(np.where(ink, 0, 255).astype(np.uint8))
    return Atlas(levels=box_chain(np.stack(tiles)), style="crosshatch", targets=tuple(np.linspace(0, .8, tones)),
                 mips="box", seed=0, name="golden")


@pytest.fixture(scope="module")
def renderer(gl_session):
    if "llvmpipe" not in gl_session.info["GL_RENDERER"]:
        pytest.skip(f"goldens are llvmpipe images; this GL is {gl_session.info['GL_RENDERER']!r}")
    from renderer.gpu.pipeline import Renderer

    with Renderer(gl_session) as r:
        yield r


@pytest.mark.parametrize("name", sorted(CASES))
def test_golden(renderer, gl_ctx, name):
    from skimage.metrics import structural_similarity

    from renderer.cli.helpers import write_png

    scene = parse_scene({}).replace(**{
        "output.size": [128, 128], "output.samples": 4, "mesh.tessellation": 6, "camera.r": 3.2,
        "camera.phi": 0.6, "style.atlas_size": 128, "style.uv_scale": 2.0, **CASES[name]})
    image = renderer.render(scene, atlas=golden_atlas())
    path = GOLDEN / f"{name}.png"
    if REGEN or not path.exists():
        if not REGEN:
            pytest.fail(f"no golden {path.name}: run `make goldens` to create it")
        write_png(path, image)
        return
    want = np.asarray(Image.open(path).convert("RGB"))
    score = structural_similarity(want, image, channel_axis=2, data_range=255)
    if score < THRESHOLD:
        diff_dir = GOLDEN / "diff"
        diff_dir.mkdir(exist_ok=True)
        write_png(diff_dir / f"{name}_got.png", image)
        amplified = np.clip(np.abs(want.astype(int) - image.astype(int)) * 4, 0, 255).astype(np.uint8)
        write_png(diff_dir / f"{name}_diff.png", amplified)
    assert score >= THRESHOLD, f"{name}: SSIM {score:.4f} < {THRESHOLD} (see tests/golden/diff/)"
