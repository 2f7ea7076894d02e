"""The README's before/after picture of issue 16: ``.venv/bin/python assets/readme/make_anymesh_picture.py``.

Rows: the teapot, the sphere with a colour-texture-style atlas uv, the sphere with its uv scaled by
0.05, the displaced blob and the torus knot (both without uv). Columns: before (``mapping = "uv"``:
the mesh's uv, or the box projection where it has none), the object projections (``mapping = "object"``,
the previous default) and the default now (``mapping = "seamless"``: a parameterization per mesh).
Writes ``assets/readme/anymesh.png``; deterministic.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


def main() -> int:
    from renderer.cli.helpers import write_png
    from renderer.gpu.pipeline import Renderer
    from renderer.measure.contact import contact_sheet
    from renderer.meshes import load_mesh
    from renderer.meshes.shapes import blob, sphere_with_uv, torus_knot
    from renderer.scene import parse_scene

    models = [("teapot", load_mesh("teapot", tessellation=12)), ("sphere, atlas uv", sphere_with_uv("atlas")),
              ("sphere, uv x 0.05", sphere_with_uv("small")), ("blob (no uv)", blob(6)),
              ("torus knot (no uv)", torus_knot())]
    columns = [("before: mesh uv / box projection", {"mapping": "uv"}), ("object projections", {"mapping": "object"}),
               ("default: seamless", {})]
    renderer = Renderer()
    frames, labels = [], []
    try:
        for name, mesh in models:
            for label, style in columns:
                scene = parse_scene({"output": {"size": [360, 360]}, "camera": {"r": 2.9}, "style": style})
                frames.append(renderer.render(scene, mesh=mesh))
                labels.append(f"{name}: {label}")
    finally:
        renderer.release()
    path = write_png(HERE / "anymesh.png", np.ascontiguousarray(contact_sheet(frames, labels, columns=3, pad=6)))
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
