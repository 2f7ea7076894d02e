"""Frame time of per-fragment Phong, toon and pen-and-ink (array mode) on the teapot at 1024² (llvmpipe).

Each frame is bounded by ``ctx.finish()``; medians of ``--frames`` frames after
warm-up; readback (glReadPixels of the resolved frame) timed separately; both by
:mod:`renderer.bench.timing`, the timing helper ``hatchrender bench`` uses. Beside the wall clock,
the process CPU time of each frame (llvmpipe's threads included), which other processes on a busy
machine disturb less.
Writes ``bench/results/shaders_<date>.md`` and ``.csv`` with the date, the
GL_RENDERER string and the CPU name, and prints the pen-and-ink / Phong ratio.

    python bench/bench_shaders.py [--size 1024] [--frames 9] [--out bench/results] [--label NAME]
"""
from __future__ import annotations

import argparse
import csv
import datetime as dt
import io
import statistics
import sys
import time
from pathlib import Path

from hatchgen.benchkit import cpu_name, results_stem
from hatchgen.names import PRESET
from renderer.scene.shaders import SHADER

CONFIGS = [
    # name, shader, extra style keys
    ("phong (fragment)", SHADER.basic, {}),
    ("phong (vertex)", SHADER.basic, {"lighting": "vertex"}),
    (SHADER.toon, SHADER.toon, {}),
    ("penink array trilinear blend silhouettes", SHADER.penink, {"highlights": False}),
    ("penink array trilinear blend silhouettes highlights", SHADER.penink, {}),
    ("penink array trilinear no-blend", SHADER.penink, {"blend": False, "highlights": False}),
    ("penink array aniso16 blend silhouettes", SHADER.penink, {"filter": "aniso16", "highlights": False}),
    ("penink seed", SHADER.penink, {"mode": "seed"}),
    # issue 9 (an optional 4th element: other scene sections)
    ("penink threshold", SHADER.penink, {"mode": "threshold", "highlights": False}),
    ("penink array no-silhouettes", SHADER.penink, {"highlights": False, "silhouettes": False}),
    ("penink array outline screen", SHADER.penink, {"highlights": False, "outline": "screen"}),
    ("penink array outline hull+creases", SHADER.penink, {"highlights": False, "outline": "hull"}),
    ("penink array outline hull (no creases)", SHADER.penink, {"highlights": False, "outline": "hull", "crease_angle": 180.0}),
    (SHADER.gooch, SHADER.gooch, {}),
    ("penink array direction surface", SHADER.penink, {"highlights": False, "direction": "surface"}),
    # issue 16: the atlas mapping (default: seamless, one fetch of the draw's two levels) and the surface field
    ("penink mapping seamless (the default) highlights", SHADER.penink, {}),
    ("penink mapping object (the previous default) highlights", SHADER.penink, {"mapping": "object"}),
    ("penink mapping uv (the old default; the box projection is uv too) highlights", SHADER.penink, {"mapping": "uv"}),
    ("penink mapping uv", SHADER.penink, {"mapping": "uv", "highlights": False}),
    ("penink mapping object + direction surface highlights", SHADER.penink, {"direction": "surface"}),
    ("penink mapping object, stroke_orientation axes (the earlier default) highlights", SHADER.penink,
     {"mapping": "object", "stroke_orientation": "axes"}),
    ("penink mapping object, stroke_orientation drawn (steadier under a turntable) highlights", SHADER.penink,
     {"mapping": "object", "stroke_orientation": "drawn"}),
    ("penink mapping object, mapping_level screen (the GPU's mip level, before) highlights", SHADER.penink,
     {"mapping": "object", "mapping_level": "screen"}),
    ("penink mapping object + direction surface, mapping_level screen (before) highlights", SHADER.penink,
     {"direction": "surface", "mapping_level": "screen"}),
    ("penink mapping uv + direction surface", SHADER.penink, {"mapping": "uv", "direction": "surface", "highlights": False}),
    ("penink array direction screen", SHADER.penink, {"highlights": False, "direction": "screen"}),
    ("penink array paper grain", SHADER.penink, {"highlights": False, "paper_texture": "grain"}),
    ("penink multi-atlas parts", SHADER.penink, {"highlights": False},
     {"parts": {"lid": {"atlas": PRESET.stipple}, "spout": {"atlas": PRESET.bricks}, "handle": {"atlas": PRESET.bricks}}}),
]


def with_cpu_time(fn, samples: list):
    """``fn`` (a :func:`renderer.bench.timing.gl_frame` callable) that also appends its process CPU ms to ``samples``."""
    def timed():
        c0 = time.process_time()
        out = fn()
        samples.append((time.process_time() - c0) * 1e3)
        return out
    return timed


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=1024)
    ap.add_argument("--frames", type=int, default=15)
    ap.add_argument("--samples", type=int, nargs="+", default=[0, 4])
    ap.add_argument("--tessellation", type=int, default=12)
    ap.add_argument("--atlas-size", type=int, default=512)
    ap.add_argument("--out", default="bench/results")
    ap.add_argument("--label", default="", help="appended to the file names (a second run on one date)")
    args = ap.parse_args(argv)

    from renderer.bench.timing import gl_frame, time_frames
    from renderer.gpu.pipeline import Renderer
    from renderer.scene import parse_scene

    rows = []
    with Renderer() as renderer:
        gl_renderer, cpu = renderer.ctx.info["GL_RENDERER"], cpu_name()
        for samples in args.samples:
            base = {"output": {"size": [args.size, args.size], "samples": samples}, "camera": {"r": 3.2},
                    "mesh": {"tessellation": args.tessellation},
                    "style": {"atlas_size": args.atlas_size, "uv_scale": 2.0}}
            scenes = []
            for name, shader, extra, *more in CONFIGS:
                data = {k: dict(v) for k, v in base.items()}
                data["style"].update(shader=shader, **extra)
                data.update(*more)
                scenes.append(parse_scene(data))
            cpu_ms = [[] for _ in scenes]
            times = time_frames([with_cpu_time(gl_frame(renderer, s), c) for s, c in zip(scenes, cpu_ms)],
                                frames=args.frames)
            for (name, shader, *_), t, c in zip(CONFIGS, times, cpu_ms):
                draw, read = t["ms"], t["readback_ms"]
                rows.append({"config": name, "shader": shader, "samples": samples, "size": args.size,
                             "ms": round(draw, 2), "readback_ms": round(read, 2),
                             "cpu_ms": round(statistics.median(c[-args.frames:]), 2)})
                print(f"samples={samples} {name:55s} {draw:8.2f} ms  readback {read:6.2f} ms", file=sys.stderr)
    for row in rows:
        phong = next(r["ms"] for r in rows if r["samples"] == row["samples"] and r["config"] == "phong (fragment)")
        row["vs_phong"] = round(row["ms"] / phong, 3)
        phong_cpu = next(r["cpu_ms"] for r in rows if r["samples"] == row["samples"] and r["config"] == "phong (fragment)")
        row["cpu_vs_phong"] = round(row["cpu_ms"] / phong_cpu, 3)

    date = dt.date.today().isoformat()
    stem = results_stem("shaders", date=date, label=args.label)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    from hatchgen.io.atomic import atomic_write_bytes

    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=["date", "renderer", "cpu", *rows[0].keys()], lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({"date": date, "renderer": gl_renderer, "cpu": cpu, **row})
    atomic_write_bytes(out / f"{stem}.csv", buf.getvalue().encode())
    lines = [f"# Shader frame times, teapot {args.size}², {date}", "",
             f"- GL_RENDERER: `{gl_renderer}`", f"- CPU: {cpu}",
             f"- medians of {args.frames} frames after 2 warm-up frames, each bounded by ctx.finish(); "
             "readback (glReadPixels RGB8) timed separately; CPU ms = process CPU time of the frame (all threads, "
             "llvmpipe's included: less disturbed by other processes on a busy machine)", "",
             "| samples | config | ms/frame | readback ms | × phong (fragment) | CPU ms | CPU × phong |",
             "|---|---|---|---|---|---|---|"]
    lines += [f"| {r['samples']} | {r['config']} | {r['ms']:.2f} | {r['readback_ms']:.2f} | {r['vs_phong']:.2f} | "
              f"{r['cpu_ms']:.2f} | {r['cpu_vs_phong']:.2f} |" for r in rows]
    atomic_write_bytes(out / f"{stem}.md", ("\n".join(lines) + "\n").encode())
    for samples in args.samples:
        pen = next(r for r in rows if r["samples"] == samples and r["config"].startswith("penink array trilinear blend silhouettes"))
        print(f"samples={samples}: penink (array, trilinear, blend, silhouettes) / phong = {pen['vs_phong']:.2f}")
    print(f"wrote {out / stem}.md and .csv")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
