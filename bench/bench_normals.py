"""One-off cost of the crease-aware normals (issue 18) against triangle count, up to 1M triangles.

The same section as the full ``hatchrender bench`` run (``renderer.bench.costs.normal_split_scaling``),
run on its own: UV spheres of 1k to 1M triangles, indexed (``shared``) and as triangle soup (``soup``, STL);
medians of ``--repeats`` runs in ms of ``crease_normals`` alone, ``build_mesh`` without normals (cleanup, split,
box uv) and with the normals given, and ``default_view``. Writes ``bench/results/normal_split_<date>.md``
and ``.csv`` with the date, the GL_RENDERER string and the CPU name.

    python bench/bench_normals.py [--repeats 3] [--out bench/results]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from hatchgen.benchkit import format_cell, growth_exponent, machine_header, machine_info, write_csv, write_text

COLUMNS = ["x", "config", "ms", "cpu_ms", "build_ms", "build_cpu_ms", "with_normals_ms", "with_normals_cpu_ms", "view_ms"]


def table(rows, columns) -> str:
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    return "\n".join(lines + ["| " + " | ".join(format_cell(r.get(c)) for c in columns) + " |" for r in rows])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", default="bench/results")
    args = parser.parse_args(argv)

    from renderer.bench.costs import normal_split_scaling
    from renderer.gpu.context import create_context

    ctx = create_context()
    info = machine_info(gl_renderer=ctx.info["GL_RENDERER"])
    ctx.release()
    rows = normal_split_scaling(repeats=args.repeats)
    fits = []
    for config in ("shared", "soup"):
        sel = [r for r in rows if r["config"] == config and r["x"] >= 9e3]
        last = sel[-1]
        fits.append(f"{config}: growth exponent of crease_normals CPU ms against triangles (>= 10k) "
                    f"{growth_exponent([r['x'] for r in sel], [r['cpu_ms'] for r in sel]):.2f}; at {last['x']} triangles "
                    f"crease_normals {last['cpu_ms'] / 1e3:.2f} s CPU ({last['ms'] / 1e3:.2f} s wall), build_mesh without "
                    f"normals / with normals = {last['build_cpu_ms'] / last['with_normals_cpu_ms']:.2f} (CPU), "
                    f"{last['build_ms'] / last['with_normals_ms']:.2f} (wall)")
    out = Path(args.out)
    stem = f"normal_split_{info['date']}"
    machine = {c: info[c] for c in ("renderer", "cpu", "date")}
    write_csv(out / f"{stem}.csv", [{**r, **machine} for r in rows], columns=["section", *COLUMNS, *machine])
    notes = [f"medians of {args.repeats} runs, ms (CPU work, single process); crease_angle 60 (the default)",
             "ms / cpu_ms: wall / process CPU time of renderer.meshes.normals.crease_normals; build: build_mesh without "
             "normals (cleanup, crease split, box uv); with_normals: build_mesh with the normals given; view_ms: "
             "renderer.meshes.framing.default_view",
             "the machine may be shared with other processes: timings are noisy"]
    md = [machine_header(info, title="One-off cost of the crease-aware normals", notes=notes), "",
          table(rows, COLUMNS), ""] + [f"- {f}" for f in fits]
    write_text(out / f"{stem}.md", "\n".join(md) + "\n")
    print("\n".join(md))
    return 0


if __name__ == "__main__":
    sys.exit(main())
