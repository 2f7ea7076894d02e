"""Engine exports: time of one export per engine, and the three.js demo's frame time against hatchrender.

Measured in one run on one machine:

- ``hatchgen export crosshatch --engine three|blender --size 512`` as whole processes (``--repeats`` runs,
  warm atlas cache; plus the first run on an empty cache, which generates the atlas);
- the exported three.js demo (teapot, hatching material with highlights and silhouettes) in headless
  Chromium (SwiftShader WebGL 2) at 1024², frame times measured in the page (render + a 1-pixel readPixels
  that waits for the frame), with and without antialiasing; against hatchrender drawing the same scene
  (the default teapot, array mode, 1024², MSAA 4 and 0) on this machine's GL (``Renderer.draw`` and
  ``ctx.finish()``: the frame and the wait for it, no readback, as in the page);
- the lit sphere's tone curve in three.js against hatchrender's array mode (the test's figures).

Writes ``bench/results/engines_<date>.md`` and ``.csv`` with the date, both renderer strings and the CPU.

    python bench/bench_engines.py [--repeats 5] [--frames 15] [--out bench/results]
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))   # the engine harness of the tests: server, Chromium capture

from hatchgen.benchkit import machine_header, machine_info, markdown_table, write_csv, write_text  # noqa: E402

COLUMNS = ["section", "config", "ms", "runs", "note"]


def export_times(repeats: int, work: Path) -> list:
    hatchgen = str(Path(sys.executable).parent / "hatchgen")
    rows = []
    for engine in ("three", "blender"):
        env = {**os.environ, "HATCHGEN_CACHE": str(work / f"cache_{engine}")}
        times = []
        for i in range(repeats + 1):
            start = time.perf_counter()
            subprocess.run([hatchgen, "export", "crosshatch", "--engine", engine, "--size", "512",
                            "--out", str(work / f"{engine}_{i}")], check=True, capture_output=True, env=env)
            times.append((time.perf_counter() - start) * 1e3)
        rows.append({"section": "export", "config": f"{engine}, empty cache (generates the 512² atlas)",
                     "ms": times[0], "runs": 1, "note": "whole process"})
        rows.append({"section": "export", "config": f"{engine}, warm cache", "ms": statistics.median(times[1:]),
                     "runs": repeats, "note": f"whole process, median; min {min(times[1:]):.0f} max {max(times[1:]):.0f}"})
    return rows


def three_pages(frames: int, work: Path) -> tuple:
    import engine_harness as eh
    from hatchgen.export import export_files, write_export
    from hatchgen.presets import load_atlas
    from renderer.measure.compare import tone_scene

    out = work / "three"
    write_export(out, export_files(load_atlas("crosshatch", size=512), engine="three"), last="crosshatch.hatching.json")
    eh.link_node_modules(out)
    scene = tone_scene(overrides={"output.size": [256, 256], "output.samples": 0})
    sphere = f"mesh=sphere&{eh.camera_query(scene, size=256)}&antialias=0&highlights=0&silhouettes=0&background=ff0000"
    pages = {"teapot_aa": "size=1024", "teapot_noaa": "size=1024&antialias=0", "hatching": sphere,
             "lighting": sphere + "&material=lighting"}
    with eh.serve(out) as url:
        results = eh.capture(url, list(pages.values()), out, frames=frames)
    results = dict(zip(pages, results))
    for name, r in results.items():
        if r["problems"]:
            raise SystemExit(f"three.js page {name} reported: {r['problems']}")
    return results, scene


def hatchrender_times(frames: int) -> tuple:
    """``([(samples, median draw ms)], GL_RENDERER)``: Renderer.draw + ctx.finish, like the page's frame
    (renderer.bench.timing, the benchmarks' one timing helper; its readback is timed apart)."""
    from renderer.bench.timing import gl_frame, time_frames
    from renderer.gpu.pipeline import Renderer
    from renderer.scene import load_scene

    rows = []
    with Renderer() as renderer:
        for samples in (4, 0):
            scene = load_scene(None, overrides={"output.size": [1024, 1024], "output.samples": samples})
            rows.append((samples, time_frames([gl_frame(renderer, scene)], frames=frames)[0]["ms"]))
        gl = renderer.ctx.info["GL_RENDERER"]
    return rows, gl


def tone_figures(results: dict, scene) -> dict:
    from hatchgen.names import PRESET
    from hatchgen.pixels import brightness
    from hatchgen.presets import load_atlas
    from renderer.gpu.pipeline import Renderer
    from renderer.measure import tonecurve as tc
    from renderer.measure.compare import measure_tone

    with Renderer() as renderer:
        ours = measure_tone(renderer, scene, load_atlas(PRESET.crosshatch, size=512), window="auto")
    hatching, lighting = results["hatching"]["image"], results["lighting"]["image"]
    mask = ~np.all(lighting == (255, 0, 0), axis=-1)
    three = tc.tone_curve(lighting[..., 0] / 255.0, brightness(hatching), mask, window=ours["window"])
    diffs = [abs(a - b) for a, b in zip(three["curve"], ours["curve"]) if np.isfinite(a) and np.isfinite(b)]
    return {"three": three, "ours": ours, "worst_bin": max(diffs), "mean_bin": float(np.mean(diffs)), "bins": len(diffs)}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--frames", type=int, default=15)
    parser.add_argument("--out", default="bench/results")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        rows = export_times(args.repeats, work)
        results, scene = three_pages(args.frames, work)
        ours, gl = hatchrender_times(args.frames)
        figures = tone_figures(results, scene)
    three_ms = {name: statistics.median(results[name]["frame_ms"]) for name in ("teapot_aa", "teapot_noaa")}
    for (samples, ours_ms), name in zip(ours, ("teapot_aa", "teapot_noaa")):
        rows.append({"section": "frame 1024²", "config": f"three.js demo, antialias {'on' if samples else 'off'}",
                     "ms": three_ms[name], "runs": args.frames, "note": "render + 1-px readPixels, in the page"})
        rows.append({"section": "frame 1024²", "config": f"hatchrender, MSAA {samples}", "ms": ours_ms,
                     "runs": args.frames, "note": "Renderer.draw + ctx.finish (readback timed apart), median"})
        rows.append({"section": "frame 1024²", "config": f"ratio three.js / hatchrender ({'AA' if samples else 'no AA'})",
                     "ms": three_ms[name] / ours_ms, "runs": args.frames, "note": "ratio, not ms"})
    info = machine_info(gl_renderer=gl)
    browser = results["teapot_aa"]
    out = Path(args.out)
    stem = f"engines_{info['date']}"
    machine = {c: info[c] for c in ("renderer", "cpu", "date")}
    write_csv(out / f"{stem}.csv", [{**r, **machine, "webgl": browser["renderer"]} for r in rows],
              columns=[*COLUMNS, *machine, "webgl"])
    t, o = figures["three"], figures["ours"]
    notes = [f"browser: {browser['browser']}; WebGL renderer: {browser['renderer']}",
             f"hatchrender GL renderer: {gl}",
             "medians; the machine is shared with other processes, so compare ratios from this one run",
             f"tone curve (lit sphere, 256², crosshatch 512, window {o['window']} px, 32 bins): three.js Spearman "
             f"{t['spearman']:.4f}, largest reversal {t['reversal']:.4f}, range {t['tonal_range']:.3f}; hatchrender "
             f"Spearman {o['spearman']:.4f}, reversal {o['reversal']:.4f}; |three.js - hatchrender| per bin: max "
             f"{figures['worst_bin']:.4f}, mean {figures['mean_bin']:.4f} over {figures['bins']} bins"]
    md = [machine_header(info, title="Engine exports: export time and the three.js demo's frame time", notes=notes), "",
          markdown_table(rows, columns=COLUMNS), ""]
    write_text(out / f"{stem}.md", "\n".join(md) + "\n")
    print("\n".join(md))
    return 0


if __name__ == "__main__":
    sys.exit(main())
