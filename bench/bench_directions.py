"""One-off CPU cost of the per-mesh direction field against triangle count, and its disk cache.

Meshes: the displaced blob of ``renderer.meshes.shapes`` at icosphere subdivisions 3..8
(1,280 .. 1,310,720 triangles). Per mesh: ``compute_direction_field`` wall time (median of
``--repeats``), the cache miss (``direction_field`` into an empty cache: compute + write) and the
cache hit (read), and the fitted exponent ms ∝ triangles^k. Writes
``bench/results/directions_<date>.md`` and ``.csv`` with the date and CPU name.

    python bench/bench_directions.py [--max-subdivisions 8] [--repeats 3] [--out bench/results]
"""
from __future__ import annotations

import argparse
import csv
import datetime as dt
import io
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from hatchgen.benchkit import cpu_name  # noqa: E402


def time_mesh(mesh, repeats: int) -> dict:
    from renderer.meshes.directions import compute_direction_field, direction_field

    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        compute_direction_field(mesh.positions, mesh.faces)
        runs.append(time.perf_counter() - t0)
    with tempfile.TemporaryDirectory() as cache:
        t0 = time.perf_counter()
        direction_field(mesh, cache_dir=cache)
        miss = time.perf_counter() - t0
        t0 = time.perf_counter()
        direction_field(mesh, cache_dir=cache)
        hit = time.perf_counter() - t0
    return {"compute_ms": statistics.median(runs) * 1e3, "cache_miss_ms": miss * 1e3, "cache_hit_ms": hit * 1e3}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--min-subdivisions", type=int, default=3)
    ap.add_argument("--max-subdivisions", type=int, default=8)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", default="bench/results")
    args = ap.parse_args(argv)
    from renderer.meshes.shapes import blob

    rows = []
    for sub in range(args.min_subdivisions, args.max_subdivisions + 1):
        mesh = blob(sub)
        t = time_mesh(mesh, args.repeats if mesh.n_faces < 300_000 else 1)
        rows.append({"triangles": mesh.n_faces, "vertices": len(mesh.positions),
                     **{k: round(v, 1) for k, v in t.items()}})
        print(f"{mesh.n_faces:9d} triangles: {t['compute_ms']:9.1f} ms compute, cache miss {t['cache_miss_ms']:9.1f} "
              f"ms, hit {t['cache_hit_ms']:7.1f} ms", file=sys.stderr)
    tri = np.array([r["triangles"] for r in rows], float)
    ms = np.array([r["compute_ms"] for r in rows], float)
    big = tri >= 20_000
    k_all = float(np.polyfit(np.log(tri), np.log(ms), 1)[0])
    k_big = float(np.polyfit(np.log(tri[big]), np.log(ms[big]), 1)[0]) if big.sum() >= 2 else float("nan")
    date = dt.date.today().isoformat()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    from hatchgen.io.atomic import atomic_write_bytes

    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=["date", "cpu", *rows[0].keys()], lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({"date": date, "cpu": cpu_name(), **row})
    atomic_write_bytes(out / f"directions_{date}.csv", buf.getvalue().encode())
    lines = [f"# Direction field: one-off CPU cost per mesh, {date}", "", f"- CPU: {cpu_name()}",
             "- mesh: renderer.meshes.shapes.blob(subdivisions) (no uv: box-projected, so vertices are split "
             "and welded again)", f"- compute: median of {args.repeats} runs (1 above 300k triangles); cache miss "
             "= compute + .npz write into an empty cache; hit = read", "",
             "| triangles | vertices | compute ms | cache miss ms | cache hit ms |", "|---|---|---|---|---|"]
    lines += [f"| {r['triangles']} | {r['vertices']} | {r['compute_ms']} | {r['cache_miss_ms']} | {r['cache_hit_ms']} |"
              for r in rows]
    lines += ["", f"ms ∝ triangles^k: k = {k_all:.2f} over all sizes, {k_big:.2f} from 20k triangles up"]
    atomic_write_bytes(out / f"directions_{date}.md", ("\n".join(lines) + "\n").encode())
    print(f"k = {k_all:.2f} (all), {k_big:.2f} (>= 20k); wrote {out / f'directions_{date}.md'} and .csv")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
