"""Peak memory of ``hatchrender turntable`` against the number of frames (issue 12: it streams).

Each run is its own process: ``hatchrender turntable --frames N --size 512x512 --json --out t.gif`` (the
console script of this venv), and its peak resident set size is read from the kernel when it exits
(``os.wait4`` -> ``ru_maxrss``, the figure ``/usr/bin/time -v`` prints as "Maximum resident set size").
For comparison the same runs are made with the way turntable worked before issue 12 (``--mode list``:
every frame kept in a list, then written with ``imageio.mimsave`` and measured with :func:`flicker`),
rebuilt here from today's modules, in a child process too.

The flicker check: the 36-frame stream's printed figure (``--json``) equals :func:`flicker` of the same
36 frames kept in a list (the function the turntable used before, unchanged), compared as floats.

Run (writes bench/results/turntable_memory_<date>.md)::

    .venv/bin/python bench/turntable_memory.py                       # 36 and 720 frames at 512², both modes
    .venv/bin/python bench/turntable_memory.py --frames 36 360 --no-list --no-write
    .venv/bin/python bench/turntable_memory.py --list-max 36          # the 2 GB list run of 720 frames left out
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent

LIST_WORKER = r"""
import sys
import imageio.v2 as imageio
from renderer.gpu.pipeline import Renderer
from renderer.measure.turntable import flicker, render_turntable
from renderer.scene import load_scene

frames, size, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
scene = load_scene(None, overrides={"output.size": [size, size]})
renderer = Renderer()
images = render_turntable(renderer, scene, frames=frames)
renderer.release()
imageio.mimsave(out, images, format="GIF", duration=1000.0 / 12.0, loop=0)
print(repr(flicker(images, window=8)))
"""


def run_measured(argv: list) -> tuple:
    """Run ``argv``; return (stdout, peak RSS in MiB of that process, seconds)."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    out = proc.stdout.read()
    err = proc.stderr.read()
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        raise RuntimeError(f"{argv} failed ({proc.returncode}): {err}")
    return out, usage.ru_maxrss / 1024.0, time.perf_counter() - t0


def gl_renderer() -> str:
    from renderer.gpu.context import create_context

    ctx = create_context()
    try:
        return ctx.info["GL_RENDERER"]
    finally:
        ctx.release()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--frames", type=int, nargs="+", default=[36, 720])
    parser.add_argument("--size", type=int, default=512)
    parser.add_argument("--no-list", action="store_true", help="skip the before-issue-12 list mode")
    parser.add_argument("--list-max", type=int, default=100000, help="list mode only up to this many frames")
    parser.add_argument("--no-write", action="store_true")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    from hatchgen.benchkit import machine_info

    info = machine_info(gl_renderer=gl_renderer())
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for frames in args.frames:
            out = Path(tmp) / f"stream{frames}.gif"
            text, rss, sec = run_measured([str(BIN / "hatchrender"), "turntable", "--frames", str(frames), "--size",
                                           f"{args.size}x{args.size}", "--json", "--out", str(out)])
            doc = json.loads(text)
            rows.append({"mode": "stream (now)", "frames": frames, "rss": rss, "s": sec, "flicker": doc["flicker"],
                         "bytes": out.stat().st_size})
            print(f"stream {frames}: {rss:.1f} MiB, {sec:.1f} s, flicker {doc['flicker']!r}", file=sys.stderr)
            if not args.no_list and frames <= args.list_max:
                out = Path(tmp) / f"list{frames}.gif"
                text, rss, sec = run_measured([sys.executable, "-c", LIST_WORKER, str(frames), str(args.size), str(out)])
                rows.append({"mode": "list (before)", "frames": frames, "rss": rss, "s": sec,
                             "flicker": float(text.strip()), "bytes": out.stat().st_size})
                print(f"list {frames}: {rss:.1f} MiB, {sec:.1f} s, flicker {rows[-1]['flicker']!r}", file=sys.stderr)
    lines = [f"# Turntable peak memory, {info['date']}", "",
             f"- GL renderer: {info['renderer']}", f"- CPU: {info['cpu']} ({info['cores']} cores, load {info['load']})",
             f"- Python {info['python']}; `hatchrender turntable --size {args.size}x{args.size} --json --out t.gif` "
             "per run, its own process; peak RSS = ru_maxrss from os.wait4", "",
             "| mode | frames | peak RSS MiB | s | flicker | GIF bytes |", "|---|---|---|---|---|---|"]
    lines += [f"| {r['mode']} | {r['frames']} | {r['rss']:.1f} | {r['s']:.1f} | {r['flicker']!r} | {r['bytes']} |"
              for r in rows]
    stream = [r for r in rows if r["mode"].startswith("stream")]
    if len(stream) >= 2:
        ratio = stream[-1]["rss"] / stream[0]["rss"]
        lines += ["", f"stream: peak RSS {stream[-1]['frames']} frames / {stream[0]['frames']} frames = {ratio:.3f} "
                      f"({(ratio - 1) * 100:+.1f} %; bound: within 10 %)"]
    listed = {r["frames"]: r for r in rows if r["mode"].startswith("list")}
    for r in stream:
        if r["frames"] in listed:
            same = r["flicker"] == listed[r["frames"]]["flicker"]
            lines.append(f"flicker at {r['frames']} frames: stream {r['flicker']!r}, list {listed[r['frames']]['flicker']!r}"
                         f" -> {'identical' if same else 'DIFFERENT'}")
    text = "\n".join(lines) + "\n"
    print(text)
    if not args.no_write:
        path = ROOT / "bench" / "results" / f"turntable_memory_{info['date']}.md"
        path.write_text(text)
        print(f"wrote {path}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
