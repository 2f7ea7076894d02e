"""Stroke crawl on turntables: plain and motion-compensated flicker with and without the view-dependent shading.

For the teapot (its uv), the displaced blob and the torus knot (no uv), 24-frame turntables at 512²:
the plain flicker (renderer.measure.turntable.flicker) and the motion-compensated one
(renderer.measure.crawl.compensated_flicker), once with the default shading and once with the
view-dependent terms off (``highlights = false``, ``silhouettes = false``: what is left on the surface
is the strokes and the diffuse tone, which does not change as the camera turns). Mappings: the default
(object, its mip level from the depth), the same with ``mapping_level = "screen"`` (the GPU's level from
the screen derivatives, the earlier behaviour), ``stroke_orientation = "axes"``, ``direction = "surface"``, ``mapping = "uv"`` (the box
projection without uv), the stroke-free Phong render, and, as the control that must crawl,
``direction = "screen"`` (strokes fixed on the page). For the teapot also its uv with the texel density
made isotropic (``uv_scale = [0.56, 1]``, ``[1, 1.8]``) and made more anisotropic (``[1.8, 1]``): the teapot's
uv packs 1/0.56 = 1.8 times more texels per unit length along its height than around it on the sides
(:func:`side_anisotropy`, printed in the header), so the isotropic mip level, set by the larger screen
derivative, is the vertical one there and a turn about the vertical axis hardly moves it. Writes ``bench/results/crawl_<date>.md`` with the
date, the GL_RENDERER string and the CPU name.

    python bench/bench_crawl.py [--frames 24] [--out bench/results] [--label NAME]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from hatchgen.benchkit import machine_header, machine_info, results_stem, write_text
from renderer.scene.shaders import SHADER

MAPPINGS = {"object (default)": {}, "object, screen level (before)": {"mapping_level": "screen"},
            "object, axes (before)": {"stroke_orientation": "axes"},
            "surface": {"direction": "surface"},
            "surface, screen level (before)": {"direction": "surface", "mapping_level": "screen"},
            "uv / box": {"mapping": "uv"},
            "screen (control: crawls)": {"direction": "screen"}, "phong (no strokes)": {"shader": SHADER.basic}}
STILL = {"highlights": False, "silhouettes": False}
TEAPOT_UV = {"uv, isotropic (uv_scale [0.56, 1])": {"mapping": "uv", "uv_scale": [0.56, 1.0]},
             "uv, isotropic (uv_scale [1, 1.8])": {"mapping": "uv", "uv_scale": [1.0, 1.8]},
             "uv, more anisotropic (uv_scale [1.8, 1])": {"mapping": "uv", "uv_scale": [1.8, 1.0]}}


def side_anisotropy(positions, faces, uv) -> float:
    """Area-weighted median of |dP/du| / |dP/dv| over the faces whose normal is within 60° of horizontal.

    Parameters
    ----------
    positions : (V, 3) array; faces : (F, 3) int array; uv : (V, 2) array.

    Returns
    -------
    float
        1 for a conformal uv; 0.5: u packs twice the texels per unit surface length that v does.

    Examples
    --------
    >>> import numpy as np
    >>> p = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0.0]])
    >>> round(side_anisotropy(p, np.array([[0, 1, 2]]), np.array([[0, 0], [0, 0.5], [1, 0.0]])), 3)
    0.5
    """
    import numpy as np

    p, u = np.asarray(positions, float)[faces], np.asarray(uv, float)[faces]
    e1, e2, d1, d2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0], u[:, 1] - u[:, 0], u[:, 2] - u[:, 0]
    det = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    n = np.cross(e1, e2)
    area = np.linalg.norm(n, axis=1)
    keep = (np.abs(det) > 1e-12) & (np.abs(n[:, 1]) < 0.5 * np.maximum(area, 1e-30))
    det = np.where(keep, det, 1.0)[:, None]
    pu, pv = (e1 * d2[:, 1:] - e2 * d1[:, 1:]) / det, (e2 * d1[:, :1] - e1 * d2[:, :1]) / det
    ratio = (np.linalg.norm(pu, axis=1) / np.maximum(np.linalg.norm(pv, axis=1), 1e-30))[keep]
    order = np.argsort(ratio)
    weight = np.cumsum(area[keep][order])
    return float(ratio[order][np.searchsorted(weight, 0.5 * weight[-1])])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=24)
    ap.add_argument("--out", default="bench/results")
    ap.add_argument("--label", default="", help="appended to the file name (a second run on one date)")
    args = ap.parse_args(argv)
    from renderer.gpu.pipeline import Renderer
    from renderer.meshes import load_mesh
    from renderer.meshes.shapes import blob, torus_knot

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from bench_anymesh import turntable_flicker

    meshes = {"teapot": load_mesh("teapot", tessellation=12), "blob (no uv)": blob(6), "torus knot (no uv)": torus_knot()}
    teapot = meshes["teapot"]
    anisotropy = side_anisotropy(teapot.positions, teapot.faces, teapot.uv)
    lines = []
    with Renderer() as renderer:
        info = machine_info(gl_renderer=renderer.ctx.info["GL_RENDERER"])
        for name, mesh in meshes.items():
            extra = TEAPOT_UV if name == "teapot" else {}
            for mapping, style in {**MAPPINGS, **extra}.items():
                a = turntable_flicker(renderer, mesh, style, frames=args.frames)
                b = turntable_flicker(renderer, mesh, {**style, **STILL}, frames=args.frames)
                lines.append(f"| {name} | {mapping} | {a['flicker']:.4f} | {a['compensated']:.4f} | "
                             f"{b['flicker']:.4f} | {b['compensated']:.4f} |")
                print(lines[-1], file=sys.stderr, flush=True)
    head = [machine_header(info, title=f"Stroke crawl: plain and motion-compensated turntable flicker, {info['date']}",
                           notes=[f"{args.frames}-frame turntables at 512², 8x8 blocks; 'still shading': highlights "
                                  "and silhouettes off", f"teapot uv, sides: |dP/du| / |dP/dv| = {anisotropy:.2f} "
                                  "(area-weighted median; u runs up the body)"]), "",
            "| mesh | mapping | flicker | compensated | flicker, still shading | compensated, still shading |",
            "|---|---|---|---|---|---|"]
    path = write_text(Path(args.out) / f"{results_stem('crawl', date=info['date'], label=args.label)}.md",
                      "\n".join(head + lines) + "\n")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
