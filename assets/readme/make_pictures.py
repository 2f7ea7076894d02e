"""Regenerate the README's pictures: ``.venv/bin/python assets/readme/make_pictures.py``.

Everything is rendered with the project's own API (llvmpipe or any GL 4.5 driver); deterministic.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from hatchgen.names import PRESET
from renderer.scene.shaders import SHADER

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
SCENES = ROOT / "assets" / "scenes"


def save(name, image):
    from renderer.cli.helpers import write_png

    path = write_png(HERE / name, np.ascontiguousarray(image))
    print(f"wrote {path.relative_to(ROOT)}")


def main() -> int:
    from hatchgen.presets import load_atlas
    from hatchgen.tam import make_atlas
    from renderer.measure.contact import contact_sheet
    from renderer.gpu.pipeline import Renderer
    from renderer.scene import load_scene

    # 1. atlases: the five presets, level 0 strips, lightest left
    rows, labels = [], []
    for name in (PRESET.crosshatch, PRESET.stipple, PRESET.bricks, PRESET.pencil, PRESET.comic):
        atlas = load_atlas(name, size=256)
        strip = np.concatenate([atlas.tile(t)[:128, :128] for t in range(atlas.tones)], axis=1)
        rows.append(strip)
        d = atlas.darkness()[:, 0]
        labels.append(f"{name} ({atlas.style}): darkness " + " ".join(f"{x:.2f}" for x in d))
    save("atlases.png", contact_sheet(rows, labels, columns=1, pad=6))

    # 2. strokes versus box mips: tone 2 of crosshatch at levels 1..4, each magnified to 128 px
    cells, names = [], []
    for mips in ("strokes", "box"):
        atlas = make_atlas(PRESET.crosshatch, size=256, mips=mips)
        for level in (1, 2, 3, 4):
            tile = atlas.tile(2, level)
            k = 128 // tile.shape[0]
            cells.append(np.kron(tile, np.ones((k, k), np.uint8)))
            names.append(f"{mips} level {level} ({tile.shape[0]} px)")
    save("mips.png", contact_sheet(cells, names, columns=4, pad=6))

    with Renderer() as renderer:
        # 3. the seed's modes on the teapot
        base = load_scene(SCENES / "teapot_penink.toml", overrides={"output.size": [320, 320], "camera.r": 2.6})
        shots = [("basic (fragment)", {"style.shader": SHADER.basic}), (SHADER.toon, {"style.shader": SHADER.toon}),
                 ("penink seed", {"style.mode": "seed"}), ("penink array: crosshatch", {}),
                 (PRESET.stipple, {"style.atlas": PRESET.stipple}), (PRESET.bricks, {"style.atlas": PRESET.bricks}),
                 ("pencil (hand-drawn)", {"style.atlas": PRESET.pencil}), ("comic (hand-drawn)", {"style.atlas": PRESET.comic}),
                 (SHADER.wireframe, {"style.shader": SHADER.wireframe}), (SHADER.textured, {"style.shader": SHADER.textured})]
        frames = [renderer.render(base.replace(**changes)) for _, changes in shots]
        save("modes.png", contact_sheet(frames, [n for n, _ in shots], columns=5, pad=6))

        # 4. seed versus array close up: tile bleeding and band popping against blended tones
        close = base.replace(**{"output.size": [384, 384], "camera.r": 2.0, "camera.theta": 1.35})
        frames = [renderer.render(close.replace(**{"style.mode": m})) for m in ("seed", "array")]
        save("seed_vs_array.png", contact_sheet(frames, ["seed: 5-tile strip, driver mips",
                                                         "array: hatchgen mips, blended tones"], columns=2, pad=6))

        # 5. beyond the seed
        feats = ["multi_atlas_teapot", "threshold_teapot", "edges_hull_teapot", "edges_screen_teapot",
                 "gooch_teapot", "direction_surface_teapot", "paper_grain_teapot"]
        frames = [renderer.render(load_scene(SCENES / f"{f}.toml", overrides={"output.size": [320, 320], "camera.r": 2.6}))
                  for f in feats]
        save("features.png", contact_sheet(frames, [f.replace("_", " ") for f in feats], columns=4, pad=6))

    # 6. rendered tone curve on the lit sphere (the same as `hatchrender tone-curve --atlas comic`)
    from renderer.cli import main as hatchrender

    hatchrender(["tone-curve", "--atlas", PRESET.comic, "--out", str(HERE / "tone_curve_comic.png")])
    print("wrote assets/readme/tone_curve_comic.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
