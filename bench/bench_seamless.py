"""One-off CPU cost of the seamless mapping per mesh against triangle count, its memory and its disk cache.

Meshes: the displaced blob of ``renderer.meshes.shapes`` at icosphere subdivisions 3..8 (1,280 ..
1,310,720 triangles) and the torus knot. Each mesh runs in its own process (so its peak resident memory
is its own): ``seamless_uv`` into an empty cache (the miss: weld, fields, the three solves, corner
phases, the write), again from the cache (the hit), and ``seamless_mesh`` (the split vertex buffer a draw
uploads) from the cache; the solver path (sparse LU up to ``renderer.meshes.seamless.DIRECT_MAX``
unknowns, multigrid above), the singular share of the area, and the fitted exponent s ∝ triangles^k.
Writes ``bench/results/seamless_<date>[-label].md`` and ``.csv`` with the date and the CPU name.

    python bench/bench_seamless.py [--max-subdivisions 8] [--out bench/results] [--label NAME]
"""
from __future__ import annotations

import argparse
import csv
import io
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

CHILD = r"""
import json, resource, sys, tempfile, time
import numpy as np
import renderer.meshes.seamless as S
from renderer.meshes.shapes import blob, torus_knot
which = sys.argv[1]
mesh = torus_knot() if which == "knot" else blob(int(which))
with tempfile.TemporaryDirectory() as cache:
    t0 = time.perf_counter()
    uv, singular = S.seamless_uv(mesh, density=2.0, cache_dir=cache)
    miss = time.perf_counter() - t0
    t0 = time.perf_counter()
    S.seamless_uv(mesh, density=2.0, cache_dir=cache)
    hit = time.perf_counter() - t0
    t0 = time.perf_counter()
    split = S.seamless_mesh(mesh, density=2.0, cache_dir=cache)
    upload = time.perf_counter() - t0
p, f = mesh.positions, mesh.faces
area = np.linalg.norm(np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]]), axis=1)
print(json.dumps({"triangles": int(mesh.n_faces), "vertices_in": int(len(p)), "vertices_out": int(len(split.positions)),
                  "miss_s": miss, "hit_s": hit, "split_s": upload,
                  "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
                  "solver": "multigrid" if 2 * len(np.unique(np.round(p / 1e-9), axis=0)) > S.DIRECT_MAX else "LU",
                  "singular_area_pct": float(100 * area[singular].sum() / area.sum())}))
"""


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max-subdivisions", type=int, default=8)
    ap.add_argument("--out", default="bench/results")
    ap.add_argument("--label", default="", help="appended to the file name (a second run on one date)")
    args = ap.parse_args(argv)
    from hatchgen.benchkit import cpu_name, machine_info, results_stem, write_text

    rows = []
    for which in ["knot"] + [str(s) for s in range(3, args.max_subdivisions + 1)]:
        done = subprocess.run([sys.executable, "-c", CHILD, which], capture_output=True, text=True, check=True)
        row = {"mesh": "torus knot" if which == "knot" else f"blob({which})", **json.loads(done.stdout.strip().splitlines()[-1])}
        rows.append(row)
        print(" ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in row.items()),
              file=sys.stderr, flush=True)
    blobs = [r for r in rows if r["mesh"].startswith("blob") and r["triangles"] >= 20_000]
    k = float(np.polyfit(np.log([r["triangles"] for r in blobs]), np.log([r["miss_s"] for r in blobs]), 1)[0]) \
        if len(blobs) >= 2 else float("nan")
    info = machine_info()
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=["date", "cpu", *rows[0].keys()], lineterminator="\n")
    writer.writeheader()
    for r in rows:
        writer.writerow({"date": info["date"], "cpu": cpu_name(), **{key: (round(v, 4) if isinstance(v, float) else v)
                                                                    for key, v in r.items()}})
    stem = results_stem("seamless", date=info["date"], label=args.label)
    write_text(Path(args.out) / f"{stem}.csv", buf.getvalue())
    lines = [f"# Seamless mapping: one-off cost per mesh, {info['date']}", "", f"- CPU: {cpu_name()}",
             "- renderer.meshes.seamless.seamless_uv at 2 tiles per unit; each mesh in its own process (peak = its "
             f"max resident set); fitted exponent (blobs from 20k triangles): s ∝ triangles^{k:.2f}", "",
             "| mesh | triangles | vertices in → out | solver | miss (compute + write) s | cache hit s | split mesh s "
             "| peak MB | singular area % |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['mesh']} | {r['triangles']:,} | {r['vertices_in']:,} → {r['vertices_out']:,} | {r['solver']} | "
                     f"{r['miss_s']:.2f} | {r['hit_s']:.3f} | {r['split_s']:.3f} | {r['peak_mb']:.0f} | "
                     f"{r['singular_area_pct']:.2f} |")
    path = write_text(Path(args.out) / f"{stem}.md", "\n".join(lines) + "\n")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
