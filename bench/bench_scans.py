"""Scan clean-up of ``hatchgen import``: the degraded-scan suite, and import time with all steps on vs off.

Usage (repository root)::

    .venv/bin/python bench/bench_scans.py suite --cases 12 --out bench/results
    .venv/bin/python bench/bench_scans.py time --side 1024 --repeat 3 --out bench/results

``suite`` degrades each clean set (shipped pencil and comic, hatchgen crosshatch) with ``--cases``
seeded random scanner settings (:func:`hatchgen.handdrawn.degrade.random_case`, plus the hardest
corner case) and writes every figure of :func:`hatchgen.handdrawn.scan_checks.compare_imports`.
``time`` times the import of a 6-image scan set of ``--side``² with the clean-up on and off, in one run
(interleaved, median of ``--repeat``).
"""
from __future__ import annotations

import argparse
import datetime
import json
import platform
import statistics
import sys
import time
from pathlib import Path


from hatchgen.benchkit import cpu_name

HARDEST = {"skew": -3.0, "falloff": 0.25, "direction": 30.0, "paper": 0.75, "noise": 0.03, "quality": 70,
           "frame": 24, "lid": 10, "seed": 99}


def run_suite(cases: int, side: int = 256) -> dict:
    from hatchgen.handdrawn import import_tones
    from hatchgen.handdrawn.degrade import random_case, simulate_set
    from hatchgen.handdrawn.scan_checks import LIMITS, compare_imports, source_sets

    rows = []
    for name, tiles in source_sets(side).items():
        clean, clean_report = import_tones(tiles, tones=5, size=side, name=name)
        for case in [HARDEST] + [random_case(s, side=side) for s in range(cases)]:
            scans = simulate_set(tiles, case)
            t0 = time.perf_counter()
            atlas, report = import_tones(scans, tones=5, size=side, name=name)
            seconds = time.perf_counter() - t0
            geometry = dict(case, falloff=0.0, paper=1.0, noise=0.0, quality=None)
            control, _ = import_tones(simulate_set(tiles, geometry), tones=5, size=side, name=name)
            figures = compare_imports(atlas, report, clean, control, clean_report)
            rows.append({"set": name, "case": case, "seconds": round(seconds, 2), **figures})
            print(name, case["seed"], {k: v for k, v in figures.items()}, file=sys.stderr)
    keys = ["gradient_vs_clean", "gradient_vs_control", "gradient_abs", "darkness_error", "orientation_vs_clean",
            "deskewed_vs_clean", "breaks_wrap",
            "breaks_cuts", "seam_ratio"]
    worst = {k: max(r[k] for r in rows) for k in keys}
    return {"limits": LIMITS, "worst": worst, "all_ok": all(r["ok"] for r in rows), "rows": rows}


def run_time(side: int, repeat: int) -> dict:
    from hatchgen.handdrawn import import_tones
    from hatchgen.handdrawn.degrade import simulate_set
    from hatchgen.handdrawn.scan_checks import source_sets
    from hatchgen.names import PRESET
    from hatchgen.handdrawn.seams import resample_periodic

    tiles = [resample_periodic(t, side) for t in source_sets(256)[PRESET.pencil]]
    case = dict(HARDEST, frame=side // 10, lid=side // 25)
    scans = simulate_set(tiles, case)
    on, off = [], []
    for _ in range(repeat):
        for flag, store in ((True, on), (False, off)):
            t0 = time.perf_counter()
            import_tones(scans, tones=5, size=side, flat_field=flag, deskew=flag, crop_border=flag)
            store.append(time.perf_counter() - t0)
    return {"side": side, "images": len(scans), "repeat": repeat, "on_s": [round(x, 3) for x in on],
            "off_s": [round(x, 3) for x in off], "median_on_s": round(statistics.median(on), 3),
            "median_off_s": round(statistics.median(off), 3),
            "ratio_on_off": round(statistics.median(on) / statistics.median(off), 3)}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("what", choices=["suite", "time"])
    p.add_argument("--cases", type=int, default=12)
    p.add_argument("--side", type=int, default=1024)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--out", default="bench/results")
    args = p.parse_args(argv)
    result = run_suite(args.cases) if args.what == "suite" else run_time(args.side, args.repeat)
    stamp = datetime.datetime.now(datetime.timezone.utc)
    result = {"date": stamp.strftime("%Y-%m-%d %H:%M UTC"), "cpu": cpu_name(), "python": platform.python_version(),
              "command": "bench/bench_scans.py " + " ".join(argv if argv is not None else sys.argv[1:]),
              **result}
    out = Path(args.out) / f"scans_{args.what}_{stamp.strftime('%Y%m%d')}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=1) + "\n")
    print(json.dumps({k: v for k, v in result.items() if k != "rows"}, indent=1))
    print(f"wrote {out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
