"""Stroke crawl on turntables: plain and motion-compensated flicker with and without the view-dependent shading.

For the teapot (its uv), the displaced blob and the torus knot (no uv), 24-frame turntables at 512²:
the plain flicker (renderer.measure.turntable.flicker) and the motion-compensated one
(renderer.measure.crawl.compensated_flicker), once with the default shading and once with the
view-dependent terms off (``highlights = false``, ``silhouettes = false``: what is left on the surface
is the strokes and the diffuse tone, which does not change as the camera turns). Mappings: the default
(object), ``stroke_orientation = "axes"``, ``direction = "surface"``, ``mapping = "uv"`` (the box
projection without uv), the stroke-free Phong render, and, as the control that must crawl,
``direction = "screen"`` (strokes fixed on the page). Writes ``bench/results/crawl_<date>.md`` with the
date, the GL_RENDERER string and the CPU name.

    python bench/bench_crawl.py [--frames 24] [--out bench/results]
"""
from __future__ import annotations

import argparse
import datetime as dt
import sys
from pathlib import Path

from hatchgen.benchkit import cpu_name
from renderer.scene.shaders import SHADER

MAPPINGS = {"object (default)": {}, "object, axes (before)": {"stroke_orientation": "axes"},
            "surface": {"direction": "surface"}, "uv / box": {"mapping": "uv"},
            "screen (control: crawls)": {"direction": "screen"}, "phong (no strokes)": {"shader": SHADER.basic}}
STILL = {"highlights": False, "silhouettes": False}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=24)
    ap.add_argument("--out", default="bench/results")
    args = ap.parse_args(argv)
    from hatchgen.io.atomic import atomic_write_bytes
    from renderer.gpu.pipeline import Renderer
    from renderer.meshes import load_mesh
    from renderer.meshes.shapes import blob, torus_knot

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from bench_anymesh import turntable_flicker

    meshes = {"teapot": load_mesh("teapot", tessellation=12), "blob (no uv)": blob(6), "torus knot (no uv)": torus_knot()}
    lines = []
    with Renderer() as renderer:
        gl = renderer.ctx.info["GL_RENDERER"]
        for name, mesh in meshes.items():
            for mapping, style in MAPPINGS.items():
                a = turntable_flicker(renderer, mesh, style, frames=args.frames)
                b = turntable_flicker(renderer, mesh, {**style, **STILL}, frames=args.frames)
                lines.append(f"| {name} | {mapping} | {a['flicker']:.4f} | {a['compensated']:.4f} | "
                             f"{b['flicker']:.4f} | {b['compensated']:.4f} |")
                print(lines[-1], file=sys.stderr, flush=True)
    date = dt.date.today().isoformat()
    head = [f"# Stroke crawl: plain and motion-compensated turntable flicker, {date}", "",
            f"- GL_RENDERER: `{gl}`", f"- CPU: {cpu_name()}",
            f"- {args.frames}-frame turntables at 512², 8x8 blocks; 'still shading': highlights and silhouettes off", "",
            "| mesh | mapping | flicker | compensated | flicker, still shading | compensated, still shading |",
            "|---|---|---|---|---|---|"]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(out / f"crawl_{date}.md", ("\n".join(head + lines) + "\n").encode())
    print(f"wrote {out / f'crawl_{date}.md'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
