"""Turntable flicker against each mesh's own ground truth: what the strokes add beyond the true motion.

The plain flicker (renderer.measure.turntable.flicker) counts the object's own motion (a stroke-free
Phong render of the torus knot already flickers 2.4x the uv teapot's pen-and-ink); the *excess*
flicker (renderer.measure.turntable.excess_flicker, the ``flicker`` column of ``hatchrender bench``)
subtracts, block by block and frame by frame, the change of the ground-truth turntable of the same
mesh and scene (renderer.bench.sweep.truth_scene: 4x supersampled, anisotropic filtering, per-fragment
lighting, area-downsampled), so the geometry's motion cancels and what is left is flicker the
rendering adds: strokes popping or crawling, aliasing. The *compensated excess*
(renderer.measure.crawl.compensated_excess) first warps each frame onto the next with the exact
geometry, in the test and in the truth alike, so what is left is only what changes *on the surface*
beyond the truth's own change there. Default shading (highlights and the edge ramp on), 24-frame
turntables at 512², ``--degrees-per-frame`` 2 by default (renderer.bench.sweep.DEGREES_PER_FRAME, the
``flicker`` column of ``hatchrender bench``; 15 is a whole turn in 24 frames, bench_crawl.py's, where
consecutive frames are 15° apart and the excess is mostly how far each frame is from its truth). Rows: the uv-mapped teapot (the
baseline of issue 16), the default mapping (seamless) on the teapot, the blob and the torus knot, the
object mapping (the earlier default) and its ``stroke_orientation = "drawn"`` on the three of them, the surface direction on the blob and the knot, and the stroke-free Phong render of each mesh (what the
geometry's own shading adds against its truth; ``--only phong`` runs just those). Writes ``OUT/excess_flicker_<date>[-label].md`` with the
date, the GL_RENDERER string and the CPU name.

    python bench/bench_excess_flicker.py [--frames 24] [--degrees-per-frame 2] [--size 512] [--out bench/results]
                                         [--label NAME] [--only TEXT]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from renderer.scene.shaders import SHADER

OBJECT = {"mapping": "object"}
ROWS = [("teapot", "uv (the baseline)", {"mapping": "uv"}), ("teapot", "default (seamless)", {}),
        ("blob (no uv)", "default (seamless)", {}), ("torus knot (no uv)", "default (seamless)", {}),
        ("teapot", "object (the earlier default)", OBJECT), ("blob (no uv)", "object (the earlier default)", OBJECT),
        ("torus knot (no uv)", "object (the earlier default)", OBJECT),
        ("teapot", "object, stroke_orientation drawn", {**OBJECT, "stroke_orientation": "drawn"}),
        ("blob (no uv)", "object, stroke_orientation drawn", {**OBJECT, "stroke_orientation": "drawn"}),
        ("torus knot (no uv)", "object, stroke_orientation drawn", {**OBJECT, "stroke_orientation": "drawn"}),
        ("blob (no uv)", "surface", {"direction": "surface"}),
        ("torus knot (no uv)", "surface", {"direction": "surface"}),
        ("teapot", "phong (no strokes)", {"shader": SHADER.basic}), ("blob (no uv)", "phong (no strokes)", {"shader": SHADER.basic}),
        ("torus knot (no uv)", "phong (no strokes)", {"shader": SHADER.basic})]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=24)
    ap.add_argument("--degrees-per-frame", type=float, default=None,
                    help="turntable step (default renderer.bench.sweep.DEGREES_PER_FRAME, 2)")
    ap.add_argument("--size", type=int, default=512)
    ap.add_argument("--out", default="bench/results")
    ap.add_argument("--label", default="", help="appended to the file name (a second run on one date)")
    ap.add_argument("--only", default="", help="only the rows whose mapping contains this text")
    args = ap.parse_args(argv)
    from hatchgen.benchkit import machine_header, machine_info, results_stem, write_text
    from renderer.bench.sweep import DEGREES_PER_FRAME, WINDOW, Truths
    from renderer.gpu.pipeline import Renderer
    from renderer.measure.crawl import compensated_excess, compensated_flicker, turntable_geometry
    from renderer.measure.turntable import excess_flicker, flicker
    from renderer.meshes import load_mesh
    from renderer.meshes.shapes import blob, torus_knot
    from renderer.scene import parse_scene

    meshes = {"teapot": load_mesh("teapot", tessellation=12), "blob (no uv)": blob(6),
              "torus knot (no uv)": torus_knot()}
    degrees = (DEGREES_PER_FRAME if args.degrees_per_frame is None else args.degrees_per_frame) * args.frames
    lines = []
    with Renderer() as renderer:
        info = machine_info(gl_renderer=renderer.ctx.info["GL_RENDERER"])
        truths = Truths(renderer)
        for name, mapping, style in (r for r in ROWS if args.only in r[1]):
            scene = parse_scene({"output": {"size": [args.size, args.size]}, "style": style})
            data = list(turntable_geometry(renderer, scene, frames=args.frames, degrees=degrees, mesh=meshes[name]))
            test, positions, masks, vps = (list(x) for x in zip(*data))
            truth = truths.turntable(scene, frames=args.frames, degrees=degrees, mesh=meshes[name])
            lines.append(f"| {name} | {mapping} | {flicker(test, window=WINDOW):.4f} | "
                         f"{flicker(truth, window=WINDOW):.4f} | {excess_flicker(test, truth, window=WINDOW):.4f} | "
                         f"{compensated_flicker(test, positions, masks, vps, window=WINDOW):.4f} | "
                         f"{compensated_flicker(truth, positions, masks, vps, window=WINDOW):.4f} | "
                         f"{compensated_excess(test, truth, positions, masks, vps, window=WINDOW):.4f} |")
            print(lines[-1], file=sys.stderr, flush=True)
    head = [machine_header(info, title=f"Turntable flicker against each mesh's ground truth, {info['date']}", notes=[
            f"{args.frames}-frame turntables over {degrees:g}° ({degrees / args.frames:g}° a frame) at {args.size}², "
            f"{WINDOW}x{WINDOW} blocks, default shading; truth: renderer.bench.sweep.truth_scene (4x supersampled, "
            "aniso16, per-fragment lighting, area-downsampled); excess = mean |Δ frame − Δ truth|; compensated: "
            "frame k warped onto frame k+1 with the exact geometry first (renderer.measure.crawl), over the blocks "
            "seen in both; compensated excess = mean |residual − truth's residual|"]), "",
            "| mesh | mapping | flicker | truth's flicker | excess flicker | compensated | truth's compensated | "
            "compensated excess |", "|---|---|---|---|---|---|---|---|"]
    stem = results_stem("excess_flicker", date=info["date"], label=args.label)
    path = write_text(Path(args.out) / f"{stem}.md", "\n".join(head + lines) + "\n")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
