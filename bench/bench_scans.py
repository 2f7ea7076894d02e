"""Scan clean-up of ``hatchgen import``: the degraded-scan suite, and import time with all steps on vs off.

Usage (repository root)::

    .venv/bin/python bench/bench_scans.py suite --cases 12 --out bench/results
    .venv/bin/python bench/bench_scans.py time --side 1024 --repeat 3 --out bench/results
    .venv/bin/python bench/bench_scans.py level --out bench/results
    .venv/bin/python bench/bench_scans.py time-raw --side 1024 --repeat 1 --out bench/results

``suite`` degrades each clean set (shipped pencil and comic, hatchgen crosshatch) with ``--cases``
seeded random scanner settings (:func:`hatchgen.handdrawn.degrade.random_case`, plus the hardest
corner case) and writes every figure of :func:`hatchgen.handdrawn.scan_checks.compare_imports`.
``time`` times the import of a 6-image scan set of ``--side``² with the clean-up (and levelling) on and off, in one run
(interleaved, median of ``--repeat``). ``time-raw`` times the same set with the clean-up off and the
levelling on (``--no-flat-field --no-deskew --no-crop-border``: the raw scan, lid and frame kept, whose
levelled tones need the shared cut after calibration: the combination that was slowest). ``level`` compares ways of levelling a tile's low-frequency
darkness on each clean set, as drawn and drawn unevenly (darkness × 1 ± 0.3 across the tile), tone by
tone (no nesting): one global curve (no levelling), a gain on darkness (× mean / local coverage, after
the global curve) and the shipped smoothly varying curve (``calibrate_tone(..., level=True)``);
it reports the worst tile gradient, the stroke edge strength (mean |∇|: lower = softer strokes), the
share of mid-grey pixels (0.2..0.8) and the darkness error.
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
            import_tones(scans, tones=5, size=side, flat_field=flag, deskew=flag, crop_border=flag, level=flag)
            store.append(time.perf_counter() - t0)
    return {"side": side, "images": len(scans), "repeat": repeat, "on_s": [round(x, 3) for x in on],
            "off_s": [round(x, 3) for x in off], "median_on_s": round(statistics.median(on), 3),
            "median_off_s": round(statistics.median(off), 3),
            "ratio_on_off": round(statistics.median(on) / statistics.median(off), 3)}


def run_time_raw(side: int, repeat: int) -> dict:
    from hatchgen.handdrawn import import_tones
    from hatchgen.handdrawn.degrade import simulate_set
    from hatchgen.handdrawn.scan_checks import source_sets
    from hatchgen.handdrawn.seams import resample_periodic
    from hatchgen.names import PRESET

    tiles = [resample_periodic(t, side) for t in source_sets(256)[PRESET.pencil]]
    scans = simulate_set(tiles, dict(HARDEST, frame=side // 10, lid=side // 25))
    runs = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        _, report = import_tones(scans, tones=5, size=side, flat_field=False, deskew=False, crop_border=False)
        runs.append(time.perf_counter() - t0)
    return {"side": side, "images": len(scans), "repeat": repeat,
            "flags": "--no-flat-field --no-deskew --no-crop-border", "runs_s": [round(x, 3) for x in runs],
            "median_s": round(statistics.median(runs), 3), "fixed": report["fixed"]}


def _gain_level(tile, rounds: int = 4):
    """The alternative measured against: darkness × (tile mean / local coverage), a few rounds."""
    import numpy as np

    from hatchgen.handdrawn.level import local_darkness

    d = 1.0 - tile
    m = d.mean()
    for _ in range(rounds):
        d = np.clip(d * m / np.maximum(local_darkness(1.0 - d), 1e-3), 0.0, 1.0)
    return 1.0 - d


def run_level(side: int = 256) -> dict:
    import numpy as np

    from hatchgen.handdrawn.calibrate import calibrate_tone
    from hatchgen.handdrawn.continuity import tile_gradient
    from hatchgen.handdrawn.scan_checks import source_sets
    from hatchgen.tam import default_targets

    targets = default_targets(5)
    gain = 1.0 + 0.3 * np.cos(2 * np.pi * np.arange(side) / side)[None, :]
    rows = []
    for name, tiles in source_sets(side).items():
        for uneven in (False, True):
            out = {"global curve": [], "gain on darkness": [], "varying curve (shipped)": []}
            for t, tile in enumerate(tiles[:5]):
                tile = 1.0 - np.clip((1.0 - tile) * gain, 0.0, 1.0) if uneven else tile
                flat, info = calibrate_tone(tile, targets[t])
                out["global curve"].append(flat)
                out["gain on darkness"].append(_gain_level(flat))
                out["varying curve (shipped)"].append(calibrate_tone(tile, targets[t], level=True)[0])
            for variant, result in out.items():
                codes = [np.rint(r * 255.0) / 255.0 for r in result]
                rows.append({"set": name, "uneven": uneven, "variant": variant,
                             "gradient": round(max(float(np.abs(tile_gradient(c)).max()) for c in codes), 4),
                             "edge": round(float(np.mean([np.hypot(*np.gradient(c)).mean() for c in codes])), 4),
                             "mid_grey": round(float(np.mean([((c > 0.2) & (c < 0.8)).mean() for c in codes])), 4),
                             "darkness_error": round(max(abs(1.0 - c.mean() - targets[t])
                                                         for t, c in enumerate(codes)), 4)})
                print(rows[-1], file=sys.stderr)
    return {"side": side, "rows": rows}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("what", choices=["suite", "time", "time-raw", "level"])
    p.add_argument("--cases", type=int, default=12)
    p.add_argument("--side", type=int, default=1024)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--out", default="bench/results")
    args = p.parse_args(argv)
    runs = {"suite": lambda: run_suite(args.cases), "time": lambda: run_time(args.side, args.repeat),
            "time-raw": lambda: run_time_raw(args.side, args.repeat),
            "level": run_level}
    result = runs[args.what]()
    stamp = datetime.datetime.now(datetime.timezone.utc)
    result = {"date": stamp.strftime("%Y-%m-%d %H:%M UTC"), "cpu": cpu_name(), "python": platform.python_version(),
              "command": "bench/bench_scans.py " + " ".join(argv if argv is not None else sys.argv[1:]),
              **result}
    out = Path(args.out) / f"scans_{args.what.replace('-', '_')}_{stamp.strftime('%Y%m%d')}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=1) + "\n")
    print(json.dumps({k: v for k, v in result.items() if k != "rows"}, indent=1))
    print(f"wrote {out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
