"""Edge AA against MSAA 4 and none: the done-when rows of ``hatchrender bench`` alone (pen-and-ink, toon, Phong
on the teapot), for a machine with little time (the GPU machine): time with readback, error, edge_error.

Same definitions and timing rules as ``hatchrender bench`` (:mod:`renderer.bench.aa`); writes
``OUT/<name>.csv`` and ``.md`` naming the GL renderer, CPU, GPU and date.

    python bench/bench_aa.py --size 1920x1080 --frames 9 --out bench/results --name render_bench_gpu_aa
"""
from __future__ import annotations

import argparse
from pathlib import Path

COLUMNS = ["config", "aa", "size", "ms", "readback_ms", "total_ms", "vs_msaa4_total", "gpu_ms", "error", "edge_error"]


def main(argv=None) -> int:
    from hatchgen.benchkit import machine_header, machine_info, markdown_table, write_csv, write_text
    from renderer.bench import aa as ba
    from renderer.bench.edges import EdgeTruths
    from renderer.bench.sweep import Truths
    from renderer.gpu.pipeline import Renderer

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--size", default="1920x1080")
    p.add_argument("--frames", type=int, default=9)
    p.add_argument("--out", default="bench/results")
    p.add_argument("--name", default="render_bench_aa_rows")
    p.add_argument("--peer", action="store_true", help="also time pyrender (MSAA 4, readback, own process) "
                   "right after the rows, and give pen-and-ink edge AA's speed-up over it")
    a = p.parse_args(argv)
    size = tuple(int(v) for v in a.size.lower().split("x"))
    with Renderer() as renderer:
        info = machine_info(gl_renderer=renderer.ctx.info["GL_RENDERER"])
        rows = ba.aa_comparison(renderer, Truths(renderer), EdgeTruths(renderer), size=size, frames=a.frames,
                                log=print)
    machine = {c: info[c] for c in ("renderer", "cpu", "gpu", "date")}
    notes = ba.aa_notes(rows)
    if a.peer:
        notes.append(peer_note(rows, size=size, frames=a.frames))
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    write_csv(out / f"{a.name}.csv", [{**r, **machine} for r in rows], columns=COLUMNS + list(machine))
    notes += [f"medians of {a.frames} frames after 2 warm-up frames, the nine configurations "
                                 "interleaved round by round; gpu_ms: GL timer query around the draw"]
    md = [machine_header(info, title=f"Edge AA vs MSAA 4, teapot {a.size}", notes=notes), "",
          markdown_table(rows, columns=COLUMNS)]
    write_text(out / f"{a.name}.md", "\n".join(md) + "\n")
    for n in notes:
        print(n)
    return 0


def peer_note(rows, *, size, frames: int) -> str:
    """pyrender's median frame at ``size`` against the pen-and-ink edge-AA row, as a sentence."""
    from renderer.bench.costs import peer_ms
    from renderer.scene.shaders import SHADER

    edge = next(r for r in rows if r["config"].startswith(SHADER.penink) and "edge" in r["config"])
    try:
        peer = peer_ms(size=size, frames=frames)
    except RuntimeError as exc:
        return f"pyrender: not measured ({exc})"
    return (f"pyrender {peer['version']} (MSAA 4, readback, own process) {peer['ms']:.2f} ms = "
            f"{peer['ms'] / edge['total_ms']:.2f}x pen-and-ink edge AA ({edge['total_ms']:.2f} ms), same run")


if __name__ == "__main__":
    raise SystemExit(main())
