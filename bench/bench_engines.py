"""Engine exports: time of one export per engine, and the three.js demo's frame time against hatchrender.

Measured in one run on one machine:

- ``hatchgen export crosshatch --engine three|blender --size 512`` as whole processes (``--repeats`` runs,
  warm atlas cache; plus the first run on an empty cache, which generates the atlas);
- the exported three.js demo (teapot, hatching material with highlights and silhouettes) in headless
  Chromium (SwiftShader WebGL 2) at 1024², frame times measured in the page (render + a 1-pixel readPixels
  that waits for the frame), with and without antialiasing; against hatchrender drawing the same scene
  (the default teapot, array mode, 1024², MSAA 4 and 0) on this machine's GL (``Renderer.draw`` and
  ``ctx.finish()``: the frame and the wait for it, no readback, as in the page);
- the three.js material's one fetch per fragment (a branch picks the packed layer) against fetching every
  packed layer and selecting without a branch (``fetch: 'all'``), same page otherwise;
- the lit sphere's tone curve in three.js against hatchrender's array mode (the test's figures).

Writes ``bench/results/engines_<date>.md`` and ``.csv`` with the date, both renderer strings and the CPU.

    python bench/bench_engines.py [--repeats 5] [--frames 15] [--rounds 3] [--out bench/results]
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
from hatchgen.names import PRESET  # noqa: E402

COLUMNS = ["section", "config", "ms", "runs", "note"]


def export_times(repeats: int, work: Path) -> list:
    hatchgen = str(Path(sys.executable).parent / "hatchgen")
    rows = []
    for engine in ("three", "blender"):
        env = {**os.environ, "HATCHGEN_CACHE": str(work / f"cache_{engine}")}
        times = []
        for i in range(repeats + 1):
            start = time.perf_counter()
            subprocess.run([hatchgen, "export", PRESET.crosshatch, "--engine", engine, "--size", "512",
                            "--out", str(work / f"{engine}_{i}")], check=True, capture_output=True, env=env)
            times.append((time.perf_counter() - start) * 1e3)
        rows.append({"section": "export", "config": f"{engine}, empty cache (generates the 512² atlas)",
                     "ms": times[0], "runs": 1, "note": "whole process"})
        rows.append({"section": "export", "config": f"{engine}, warm cache", "ms": statistics.median(times[1:]),
                     "runs": repeats, "note": f"whole process, median; min {min(times[1:]):.0f} max {max(times[1:]):.0f}"})
    return rows


FRAME_PAGES = {"aa": "size=1024", "noaa": "size=1024&antialias=0", "noaa_all": "size=1024&antialias=0&fetch=all"}


def three_export(work: Path) -> Path:
    import engine_harness as eh
    from hatchgen.export import export_files, write_export
    from hatchgen.presets import load_atlas

    out = work / "three"
    write_export(out, export_files(load_atlas(PRESET.crosshatch, size=512), engine="three"),
                 last=f"{PRESET.crosshatch}.hatching.json")
    eh.link_node_modules(out)
    return out


def three_capture(out: Path, pages: dict, frames: int) -> dict:
    import engine_harness as eh

    with eh.serve(out) as url:
        results = dict(zip(pages, eh.capture(url, list(pages.values()), out, frames=frames)))
    for name, r in results.items():
        if r["problems"]:
            raise SystemExit(f"three.js page {name} reported: {r['problems']}")
    return results


def tone_pages(out: Path) -> tuple:
    import engine_harness as eh
    from renderer.measure.compare import tone_scene

    scene = tone_scene(overrides={"output.size": [256, 256], "output.samples": 0})
    sphere = f"mesh=sphere&{eh.camera_query(scene, size=256)}&antialias=0&highlights=0&silhouettes=0&background=ff0000"
    return three_capture(out, {"hatching": sphere, "lighting": sphere + "&material=lighting"}, 0), scene


def hatchrender_times(renderer, frames: int) -> dict:
    """Median ms of Renderer.draw + ctx.finish per config, like the page's frame (renderer.bench.timing,
    the benchmarks' one timing helper; its readback is timed apart and not counted)."""
    from renderer.bench.timing import gl_frame, time_frames
    from renderer.scene import load_scene

    out = {}
    for samples, name in ((4, "aa"), (0, "noaa")):
        scene = load_scene(None, overrides={"output.size": [1024, 1024], "output.samples": samples})
        out[name] = time_frames([gl_frame(renderer, scene)], frames=frames)[0]["ms"]
    return out


def frame_rounds(out: Path, rounds: int, frames: int) -> tuple:
    """``rounds`` alternations of the three.js pages and hatchrender: per round, per config, a median."""
    from renderer.gpu.pipeline import Renderer

    per_round = []
    with Renderer() as renderer:
        for _ in range(rounds):
            pages = three_capture(out, FRAME_PAGES, frames)
            three = {name: statistics.median(r["frame_ms"]) for name, r in pages.items()}
            per_round.append({"three": three, "ours": hatchrender_times(renderer, frames)})
        gl = renderer.ctx.info["GL_RENDERER"]
    return per_round, gl, pages["aa"]


def tone_figures(results: dict, scene) -> dict:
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
    parser.add_argument("--frames", type=int, default=15, help="frames per config per round (median)")
    parser.add_argument("--rounds", type=int, default=3, help="alternations of three.js and hatchrender")
    parser.add_argument("--out", default="bench/results")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        rows = export_times(args.repeats, work)
        out_dir = three_export(work)
        per_round, gl, browser = frame_rounds(out_dir, args.rounds, args.frames)
        results, scene = tone_pages(out_dir)
        figures = tone_figures(results, scene)
    med = statistics.median
    for name, label in (("aa", "antialias on / MSAA 4"), ("noaa", "antialias off / MSAA 0")):
        three = [r["three"][name] for r in per_round]
        ours = [r["ours"][name] for r in per_round]
        ratios = [t / o for t, o in zip(three, ours)]
        rows.append({"section": "frame 1024²", "config": f"three.js demo, {label}", "ms": med(three), "runs": len(three),
                     "note": "per round: " + " ".join(f"{v:.0f}" for v in three)})
        rows.append({"section": "frame 1024²", "config": f"hatchrender, {label}", "ms": med(ours), "runs": len(ours),
                     "note": "per round: " + " ".join(f"{v:.0f}" for v in ours)})
        rows.append({"section": "frame 1024²", "config": f"ratio three.js / hatchrender, {label}", "ms": med(ratios),
                     "runs": len(ratios), "note": "ratio, not ms; per round: " + " ".join(f"{v:.2f}" for v in ratios)})
    fetch = [r["three"]["noaa_all"] / r["three"]["noaa"] for r in per_round]
    rows.append({"section": "three.js fetches", "config": "every packed layer fetched, no branch (fetch: 'all') / one fetch",
                 "ms": med(fetch), "runs": len(fetch), "note": "ratio, not ms; antialias off; per round: "
                 + " ".join(f"{v:.2f}" for v in fetch)})
    info = machine_info(gl_renderer=gl)
    out = Path(args.out)
    stem = f"engines_{info['date']}"
    machine = {c: info[c] for c in ("renderer", "cpu", "date")}
    write_csv(out / f"{stem}.csv", [{**r, **machine, "webgl": browser["renderer"]} for r in rows],
              columns=[*COLUMNS, *machine, "webgl"])
    t, o = figures["three"], figures["ours"]
    notes = [f"browser: {browser['browser']}; WebGL renderer: {browser['renderer']}",
             f"hatchrender GL renderer: {gl}",
             f"frame times: {args.rounds} rounds, each the three.js pages (a fresh browser) then hatchrender; per round the "
             f"median of {args.frames} frames; the table gives the median over rounds (ratios per round, then their median)",
             "the machine is shared with other processes, so compare ratios from this one run",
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
