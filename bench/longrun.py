"""Long runs in one process: resident memory and live GL objects stay flat.

Two workloads, each sampled every ``--every`` iterations:

- turntable: ``--frames`` frames of the default scene (teapot, pen-and-ink array mode unless
  ``--shader``) at ``--size``², rendered by one ``renderer.gpu.pipeline.Renderer`` with the camera's phi
  advancing every frame (a full turn);
- atlases: ``--atlases`` calls of ``hatchgen.tam.make_atlas`` (style cycling crosshatch, stipple,
  bricks; seed = iteration) at ``--atlas-size``², each written with ``write_atlas`` into a temporary
  directory, read back with ``read_atlas`` and deleted.

Measured: resident set size from ``/proc/self/statm`` (psutil is not needed), live GL objects
three ways — the Renderer's own resource counters, the number of live moderngl Python objects
(``gc``), and how many GL names were allocated between two samples besides the probe's own
(a probe buffer/texture/framebuffer is created and released at each sample; Mesa hands out
increasing names, so any object created per frame — leaked or not — shows up as a jump). Growth is measured after a warm-up (the first
``--warmup`` share of iterations): ``(last - warm) / warm``; the bound is 5 %.

Run (writes bench/results/longrun_<date>.md)::

    .venv/bin/python bench/longrun.py                      # 1000 frames at 128², 200 atlases at 128²
    .venv/bin/python bench/longrun.py --frames 150 --atlases 40 --no-write   # quick look
"""
from __future__ import annotations

import argparse
import datetime
import gc
import os
import platform
import shutil
import sys
import tempfile
import time
from pathlib import Path

from hatchgen.names import STYLES
from renderer.scene.shaders import SHADER

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

PAGE = os.sysconf("SC_PAGE_SIZE") if hasattr(os, "sysconf") else 4096
BOUND = 0.05


def rss_bytes() -> int:
    """Resident set size of this process now (``/proc/self/statm``, field 2)."""
    with open("/proc/self/statm") as fh:
        return int(fh.read().split()[1]) * PAGE


def live_moderngl_objects() -> int:
    """Python objects of moderngl classes alive now (contexts included)."""
    count = 0
    for obj in gc.get_objects():
        module = getattr(type(obj), "__module__", "")
        if isinstance(module, str) and module.startswith("moderngl") and not isinstance(obj, type):
            count += 1
    return count


def renderer_objects(renderer) -> int:
    """GL objects the Renderer holds (programs, buffers, VAOs, textures, framebuffers: ``Renderer.stats()``)."""
    return sum(renderer.stats().values())


def probe_names(ctx) -> tuple:
    """GL names a new buffer, texture and framebuffer get (then released): leaks push them up."""
    buf = ctx.buffer(reserve=16)
    tex = ctx.texture((1, 1), 1)
    fbo = ctx.framebuffer(color_attachments=[tex])
    names = (buf.glo, tex.glo, fbo.glo)
    fbo.release()
    tex.release()
    buf.release()
    return names


def growth(samples: list, key: str, warm_index: int) -> float:
    warm = samples[warm_index][key]
    return (samples[-1][key] - warm) / warm if warm else 0.0


def turntable(*, frames=1000, size=128, shader=SHADER.penink, every=25, warmup=0.1, progress=None) -> dict:
    """Render ``frames`` frames of a turntable in one Renderer; return samples and growth figures."""
    import math

    from renderer.gpu.pipeline import Renderer
    from renderer.scene import load_scene

    scene = load_scene(None, overrides={"output.size": [size, size], "style.shader": shader,
                                        "style.atlas_size": 256})
    samples = []
    t0 = time.perf_counter()
    checksum = 0
    with Renderer() as renderer:
        for i in range(frames):
            frame = renderer.render(scene.replace(**{"camera.phi": 2 * math.pi * i / frames}))
            checksum = (checksum + int(frame[::16, ::16].sum())) % 2**32
            if i % every == 0 or i == frames - 1:
                gc.collect()
                samples.append({"i": i + 1, "rss": rss_bytes(), "renderer": renderer_objects(renderer),
                                "moderngl": live_moderngl_objects(), "names": probe_names(renderer.ctx),
                                "t": time.perf_counter() - t0})
                if progress:
                    progress(samples[-1])
    return _summary(samples, warmup, frames, extra={"checksum": checksum, "ms_per_frame":
                                                    1e3 * samples[-1]["t"] / frames})


def atlases(*, count=200, size=128, every=10, warmup=0.1, styles=STYLES,
            progress=None) -> dict:
    """Generate, write, read back and delete ``count`` atlases in this process (styles in turn)."""
    from hatchgen.io.png_json import read_atlas, write_atlas
    from hatchgen.tam import make_atlas

    samples = []
    t0 = time.perf_counter()
    tmp = Path(tempfile.mkdtemp(prefix="hatchgen-longrun-"))
    try:
        for i in range(count):
            atlas = make_atlas(styles[i % len(styles)], size=size, seed=i)
            out = tmp / f"a{i}"
            path = write_atlas(atlas, out)
            back = read_atlas(path)
            assert back.levels[0].shape == atlas.levels[0].shape
            shutil.rmtree(out)
            del atlas, back
            if i % every == 0 or i == count - 1:
                gc.collect()
                samples.append({"i": i + 1, "rss": rss_bytes(), "t": time.perf_counter() - t0})
                if progress:
                    progress(samples[-1])
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return _summary(samples, warmup, count, extra={"s_per_atlas": samples[-1]["t"] / count})


def _summary(samples, warmup, total, *, extra) -> dict:
    warm_index = next(k for k, s in enumerate(samples) if s["i"] >= max(1, int(warmup * total)))
    out = {"samples": samples, "warm_index": warm_index, "rss_growth": growth(samples, "rss", warm_index),
           "rss_warm": samples[warm_index]["rss"], "rss_last": samples[-1]["rss"],
           "rss_max": max(s["rss"] for s in samples[warm_index:]), **extra}
    if "renderer" in samples[0]:
        tail = samples[warm_index:]
        out["renderer_objects"] = sorted({s["renderer"] for s in tail})
        out["moderngl_objects"] = sorted({s["moderngl"] for s in tail})
        out["probe_names"] = sorted({s["names"] for s in tail})
        out["new_names"] = sorted({tuple(b - a - 1 for a, b in zip(p["names"], q["names"]))
                                   for p, q in zip(tail, tail[1:])})
    return out


def _mib(n) -> str:
    return f"{n / 2**20:.1f}"


def report(turn: dict, atl: dict, *, args, command: str) -> str:
    """Markdown with the figures, the verdicts and the command."""
    ok_turn = (turn["rss_growth"] <= BOUND and len(turn["renderer_objects"]) == 1
               and len(turn["moderngl_objects"]) == 1 and turn["new_names"] == [(0, 0, 0)])
    ok_atl = atl["rss_growth"] <= BOUND
    lines = [
        f"# Long runs ({datetime.date.today().isoformat()})", "",
        f"Command: `{command}`", "",
        f"Machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}; "
        f"memory = resident set size from /proc/self/statm; growth measured from the sample after the "
        f"first {int(args.warmup * 100)} % of iterations (warm-up) to the last; bound {BOUND:.0%}.", "",
        "| run | iterations | RSS after warm-up (MiB) | RSS last (MiB) | RSS max after warm-up (MiB) | growth | "
        "GL objects (Renderer / moderngl / new GL names per sample) | time | verdict |",
        "|---|---|---|---|---|---|---|---|---|",
        f"| turntable {args.shader} {args.size}² | {args.frames} frames | {_mib(turn['rss_warm'])} | "
        f"{_mib(turn['rss_last'])} | {_mib(turn['rss_max'])} | {turn['rss_growth']:+.2%} | "
        f"{turn['renderer_objects']} / {turn['moderngl_objects']} / {turn['new_names']} | "
        f"{turn['ms_per_frame']:.1f} ms/frame | {'flat' if ok_turn else 'GROWS'} |",  # registry-ok: flat memory
        f"| atlases {args.atlas_size}² (make + write + read) | {args.atlases} | {_mib(atl['rss_warm'])} | "
        f"{_mib(atl['rss_last'])} | {_mib(atl['rss_max'])} | {atl['rss_growth']:+.2%} | — | "
        f"{atl['s_per_atlas'] * 1e3:.0f} ms/atlas | {'flat' if ok_atl else 'GROWS'} |",  # registry-ok: flat memory
        "",
        "GL objects: the Renderer's cached resources and the live moderngl Python objects (sets of the values "
        "seen after warm-up; one value = constant), and the GL names (buffers, textures, framebuffers) "
        "allocated between two samples besides the probe's own ((0, 0, 0) = no GL object is created per "
        "frame at all, so none can leak).", "",
        "## Samples (turntable)", "", "| frame | RSS (MiB) | Renderer objects | moderngl objects | probe names |",
        "|---|---|---|---|---|",
        *[f"| {s['i']} | {_mib(s['rss'])} | {s['renderer']} | {s['moderngl']} | {s['names']} |"
          for s in turn["samples"][:: max(1, len(turn["samples"]) // 12)]],
        "", "## Samples (atlases)", "", "| atlas | RSS (MiB) |", "|---|---|",
        *[f"| {s['i']} | {_mib(s['rss'])} |" for s in atl["samples"][:: max(1, len(atl["samples"]) // 12)]],
        "",
    ]
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--frames", type=int, default=1000)
    parser.add_argument("--size", type=int, default=128)
    parser.add_argument("--shader", default=SHADER.penink)
    parser.add_argument("--atlases", type=int, default=200)
    parser.add_argument("--atlas-size", type=int, default=128)
    parser.add_argument("--warmup", type=float, default=0.1)
    parser.add_argument("--no-write", action="store_true", help="print only; do not write bench/results/")
    args = parser.parse_args(argv)
    command = " ".join([".venv/bin/python", "bench/longrun.py", *(argv if argv is not None else sys.argv[1:])])
    show = lambda s: print("  " + ", ".join(f"{k}={v}" for k, v in s.items()), file=sys.stderr)
    print("turntable", file=sys.stderr)
    turn = turntable(frames=args.frames, size=args.size, shader=args.shader, warmup=args.warmup, progress=show)
    print("atlases", file=sys.stderr)
    atl = atlases(count=args.atlases, size=args.atlas_size, warmup=args.warmup, progress=show)
    text = report(turn, atl, args=args, command=command)
    print(text)
    if not args.no_write:
        out = ROOT / "bench" / "results" / f"longrun_{datetime.date.today().isoformat()}.md"
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text, encoding="utf-8")
        print(f"wrote {out}", file=sys.stderr)
    flat = (turn["rss_growth"] <= BOUND and atl["rss_growth"] <= BOUND and len(turn["renderer_objects"]) == 1
            and len(turn["moderngl_objects"]) == 1 and turn["new_names"] == [(0, 0, 0)])
    return 0 if flat else 1


if __name__ == "__main__":
    raise SystemExit(main())
