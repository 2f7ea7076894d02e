"""Frame time of per-fragment Phong, toon and pen-and-ink (array mode) on the teapot at 1024² (llvmpipe).

Each frame is bounded by ``ctx.finish()``; medians of ``--frames`` frames after
warm-up; readback (glReadPixels of the resolved frame) timed separately.
Writes ``bench/results/shaders_<date>.md`` and ``.csv`` with the date, the
GL_RENDERER string and the CPU name, and prints the pen-and-ink / Phong ratio.

    python bench/bench_shaders.py [--size 1024] [--frames 9] [--out bench/results]
"""
from __future__ import annotations

import argparse
import csv
import datetime as dt
import io
import platform
import statistics
import sys
import time
from pathlib import Path

CONFIGS = [
    # name, shader, extra style keys
    ("phong (fragment)", "basic", {}),
    ("phong (vertex)", "basic", {"lighting": "vertex"}),
    ("toon", "toon", {}),
    ("penink array trilinear blend silhouettes", "penink", {"highlights": False}),
    ("penink array trilinear blend silhouettes highlights", "penink", {}),
    ("penink array trilinear no-blend", "penink", {"blend": False, "highlights": False}),
    ("penink array aniso16 blend silhouettes", "penink", {"filter": "aniso16", "highlights": False}),
    ("penink seed", "penink", {"mode": "seed"}),
    # issue 9 (an optional 4th element: other scene sections)
    ("penink threshold", "penink", {"mode": "threshold", "highlights": False}),
    ("penink array no-silhouettes", "penink", {"highlights": False, "silhouettes": False}),
    ("penink array outline screen", "penink", {"highlights": False, "outline": "screen"}),
    ("penink array outline hull+creases", "penink", {"highlights": False, "outline": "hull"}),
    ("penink array outline hull (no creases)", "penink", {"highlights": False, "outline": "hull", "crease_angle": 180.0}),
    ("gooch", "gooch", {}),
    ("penink array direction surface", "penink", {"highlights": False, "direction": "surface"}),
    ("penink array direction screen", "penink", {"highlights": False, "direction": "screen"}),
    ("penink array paper grain", "penink", {"highlights": False, "paper_texture": "grain"}),
    ("penink multi-atlas parts", "penink", {"highlights": False},
     {"parts": {"lid": {"atlas": "stipple"}, "spout": {"atlas": "bricks"}, "handle": {"atlas": "bricks"}}}),
]


def cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def time_frames(renderer, scenes: list, frames: int, warmup: int = 2) -> list:
    """Median (draw ms, readback ms) per scene; rounds interleave the scenes so load drift hits all alike."""
    ctx = renderer.ctx
    for scene in scenes:
        for _ in range(warmup):
            renderer.draw(scene)
            ctx.finish()
    draw_ms = [[] for _ in scenes]
    read_ms = [[] for _ in scenes]
    for _ in range(frames):
        for i, scene in enumerate(scenes):
            t0 = time.perf_counter()
            fbo = renderer.draw(scene)
            ctx.finish()
            t1 = time.perf_counter()
            fbo.read(components=3, alignment=1)
            t2 = time.perf_counter()
            draw_ms[i].append((t1 - t0) * 1e3)
            read_ms[i].append((t2 - t1) * 1e3)
    return [(statistics.median(d), statistics.median(r)) for d, r in zip(draw_ms, read_ms)]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=1024)
    ap.add_argument("--frames", type=int, default=15)
    ap.add_argument("--samples", type=int, nargs="+", default=[0, 4])
    ap.add_argument("--tessellation", type=int, default=12)
    ap.add_argument("--atlas-size", type=int, default=512)
    ap.add_argument("--out", default="bench/results")
    args = ap.parse_args(argv)

    from renderer.gpu.pipeline import Renderer
    from renderer.scene import parse_scene

    renderer = Renderer()
    info = renderer.ctx.info
    gl_renderer, cpu = info["GL_RENDERER"], cpu_name()
    rows = []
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
        for (name, shader, *_), (draw, read) in zip(CONFIGS, time_frames(renderer, scenes, args.frames)):
            rows.append({"config": name, "shader": shader, "samples": samples, "size": args.size,
                         "ms": round(draw, 2), "readback_ms": round(read, 2)})
            print(f"samples={samples} {name:55s} {draw:8.2f} ms  readback {read:6.2f} ms", file=sys.stderr)
    for row in rows:
        phong = next(r["ms"] for r in rows if r["samples"] == row["samples"] and r["config"] == "phong (fragment)")
        row["vs_phong"] = round(row["ms"] / phong, 3)
    renderer.release()

    date = dt.date.today().isoformat()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    from hatchgen.io.atomic import atomic_write_bytes

    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=["date", "renderer", "cpu", *rows[0].keys()], lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({"date": date, "renderer": gl_renderer, "cpu": cpu, **row})
    atomic_write_bytes(out / f"shaders_{date}.csv", buf.getvalue().encode())
    lines = [f"# Shader frame times, teapot {args.size}², {date}", "",
             f"- GL_RENDERER: `{gl_renderer}`", f"- CPU: {cpu}",
             f"- medians of {args.frames} frames after 2 warm-up frames, each bounded by ctx.finish(); "
             "readback (glReadPixels RGB8) timed separately", "",
             "| samples | config | ms/frame | readback ms | × phong (fragment) |", "|---|---|---|---|---|"]
    lines += [f"| {r['samples']} | {r['config']} | {r['ms']:.2f} | {r['readback_ms']:.2f} | {r['vs_phong']:.2f} |"
              for r in rows]
    atomic_write_bytes(out / f"shaders_{date}.md", ("\n".join(lines) + "\n").encode())
    for samples in args.samples:
        pen = next(r for r in rows if r["samples"] == samples and r["config"].startswith("penink array trilinear blend silhouettes"))
        print(f"samples={samples}: penink (array, trilinear, blend, silhouettes) / phong = {pen['vs_phong']:.2f}")
    print(f"wrote {out / f'shaders_{date}.md'} and .csv")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
