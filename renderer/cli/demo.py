"""``python -m renderer.cli.demo --out out``: the teapot in every mode, plus the atlases and ramps it used.

This is what ``make demo`` runs. It prints each file it writes.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from hatchgen.names import PRESET, STYLES
from renderer.scene.shaders import SHADER


#: file stem -> scene overrides (on top of assets/scenes/teapot_penink.toml)
SHOTS = {
    "basic_fragment": {"style.shader": SHADER.basic},
    "basic_vertex": {"style.shader": SHADER.basic, "style.lighting": "vertex"},
    SHADER.toon: {"style.shader": SHADER.toon},
    "penink_seed_crosshatch": {"style.mode": "seed"},
    "penink_array_crosshatch": {},
    "penink_array_stipple": {"style.atlas": PRESET.stipple},
    "penink_array_bricks": {"style.atlas": PRESET.bricks},
    SHADER.wireframe: {"style.shader": SHADER.wireframe},
    "textured_atlas": {"style.shader": SHADER.textured, "style.uv_scale": 1.0},
    "textured_checker": {"style.shader": SHADER.textured, "style.texture": "checker"},
    # issue 9: several atlases on one object (= assets/scenes/multi_atlas_teapot.toml)
    "penink_multi_atlas": {"parts.lid": {"atlas": PRESET.stipple, "uv_scale": [3.0, 3.0]},
                           "parts.spout": {"atlas": PRESET.bricks, "uv_scale": [3.0, 3.0]},
                           "parts.handle": {"atlas": PRESET.bricks, "uv_scale": [3.0, 1.5]}},
}
SCENE = "teapot_penink"   # a shipped scene (renderer/resources.py)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out")
    ap.add_argument("--size", type=int, default=768)
    args = ap.parse_args(argv)

    from hatchgen.errors import InputError
    from hatchgen.io.atomic import check_writable_dir
    from hatchgen.io.png_json import write_atlas
    from hatchgen.io.ramp_files import write_ramp
    from hatchgen.presets import load_atlas
    from renderer.cli.helpers import write_png
    from renderer.gpu.pipeline import Renderer
    from renderer.scene import load_scene

    try:
        out = check_writable_dir(Path(args.out), what="--out")
        base = load_scene(SCENE, overrides={"output.size": [args.size, args.size]})
        renderer = Renderer()
    except InputError as exc:
        print(f"demo: error: {exc}", file=sys.stderr)
        return 2
    with renderer:
        for stem, changes in SHOTS.items():
            scene = base.replace(**changes)
            path = write_png(out / f"teapot_{stem}.png", renderer.render(scene))
            print(f"wrote {path}")
        print("notes: " + "; ".join(renderer.notes))
        st = base.style
        for name in STYLES:
            atlas = load_atlas(name, size=st.atlas_size, tones=st.tones, mips=st.mips, seed=st.atlas_seed)
            print(f"wrote {write_atlas(atlas, out / 'atlases')}")
        ramps = {"diffuse": {"bands": st.diffuse_bands}, "specular": {"threshold": st.specular_threshold},
                 "edge": {"threshold": st.edge_threshold}}
        for kind, options in ramps.items():  # the same files as `hatchgen ramp`: N×1 PNG + JSON sidecar
            print(f"wrote {write_ramp(out / 'ramps', kind, width=st.ramp_width, **options)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
