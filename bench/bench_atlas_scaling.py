"""Atlas generation time against atlas size (128² .. 2048²) per style and mip mode, with growth exponents.

Time = median of ``--repeats`` wall times (``time.perf_counter``) of one
``hatchgen.tam.make_atlas`` call (5 tones, seed 0, supersample ``--supersample``);
rounds interleave all configurations so load drift hits all alike. The growth
exponent ``k`` is the least-squares slope of log(time) against log(pixels)
(pixels = size²): ``time ∝ pixels**k``; ``k`` = 1 is linear in the pixel count.
It is given over all sizes and over the largest three (the asymptotic part,
once fixed costs such as stroke placement no longer dominate).

Writes ``bench/results/atlas_scaling_<date>.md`` and ``.csv`` (date, CPU, GPU
and renderer 'n/a' in both) and prints the Markdown.

    python bench/bench_atlas_scaling.py [--repeats 3] [--supersample 2] [--out bench/results]
"""
from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

from hatchgen.atlas import STYLES
from hatchgen.bench import FULL_SIZES, MIP_MODES, time_atlas
from hatchgen.benchkit import growth_exponent, machine_header, machine_info, write_csv, write_text

COLUMNS = ("stage", "shader", "config", "style", "mips", "supersample", "size", "pixels", "ms", "ms_min",
           "ms_max", "repeats", "renderer", "cpu", "gpu", "date")
FIT_COLUMNS = ("stage", "shader", "config", "style", "mips", "supersample", "exponent_all", "exponent_top3",
               "ms_128", "ms_2048", "renderer", "cpu", "gpu", "date")


def measure(*, styles, mips_modes, sizes, supersample, repeats, progress):
    configs = [(st, mp, sz) for st in styles for mp in mips_modes for sz in sizes]
    for st in styles:  # warm-up
        time_atlas(st, size=min(sizes), mips="strokes", supersample=1)
    times = {c: [] for c in configs}
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(configs) * repeats, desc="atlas scaling", unit="atlas", file=sys.stderr, leave=False)
    for _ in range(repeats):
        for st, mp, sz in configs:
            sec, atlas = time_atlas(st, size=sz, mips=mp, supersample=supersample)
            del atlas
            times[(st, mp, sz)].append(sec * 1000.0)
            if bar is not None:
                bar.update(1)
    if bar is not None:
        bar.close()
    return times


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--supersample", type=int, default=2)
    ap.add_argument("--out", default="bench/results")
    ap.add_argument("--styles", default=",".join(STYLES))
    args = ap.parse_args(argv)
    styles = tuple(s for s in args.styles.split(",") if s)
    info = machine_info(gl_renderer="n/a")
    sizes = FULL_SIZES
    times = measure(styles=styles, mips_modes=MIP_MODES, sizes=sizes, supersample=args.supersample,
                    repeats=args.repeats, progress=sys.stderr.isatty())
    machine = {"renderer": info["renderer"], "cpu": info["cpu"], "gpu": info["gpu"], "date": info["date"]}
    rows, fits = [], []
    for st in styles:
        for mp in MIP_MODES:
            ms = [statistics.median(times[(st, mp, sz)]) for sz in sizes]
            pixels = [sz * sz for sz in sizes]
            for sz, m in zip(sizes, ms):
                t = times[(st, mp, sz)]
                rows.append({"stage": "atlas", "shader": "-",
                             "config": f"{st} size={sz} mips={mp} ss={args.supersample}", "style": st, "mips": mp,
                             "supersample": args.supersample, "size": sz, "pixels": sz * sz, "ms": m,
                             "ms_min": min(t), "ms_max": max(t), "repeats": args.repeats, **machine})
            fits.append({"stage": "atlas", "shader": "-", "config": f"{st} mips={mp} ss={args.supersample}",
                         "style": st, "mips": mp, "supersample": args.supersample,
                         "exponent_all": growth_exponent(pixels, ms),
                         "exponent_top3": growth_exponent(pixels[-3:], ms[-3:]),
                         "ms_128": ms[0], "ms_2048": ms[-1], **machine})
    from hatchgen.benchkit import format_cell

    lines = [machine_header(info, title=f"Atlas generation time against size, {info['date']}", notes=[
        f"median of {args.repeats} interleaved repeats of hatchgen.tam.make_atlas (5 tones, seed 0, "
        f"supersample {args.supersample}), time.perf_counter",
        "exponent k: least-squares slope of log(ms) against log(pixels), ms ∝ pixels^k; "
        "'all' = 128²..2048², 'top 3' = 512²..2048²",
        "other processes were running on this machine during the run: timings are noisy",
    ]), "", "## Growth exponents", "",
        "| style | mips | k (all sizes) | k (512²..2048²) | ms at 128² | ms at 2048² |", "|---|---|---|---|---|---|"]
    for f in fits:
        lines.append(f"| {f['style']} | {f['mips']} | {f['exponent_all']:.2f} | {f['exponent_top3']:.2f} | "
                     f"{format_cell(f['ms_128'])} | {format_cell(f['ms_2048'])} |")
    lines += ["", "## Median generation ms", "",
              "| style | mips | " + " | ".join(f"{s}²" for s in sizes) + " |", "|---|---|" + "---|" * len(sizes)]
    for st in styles:
        for mp in MIP_MODES:
            cells = [format_cell(statistics.median(times[(st, mp, sz)])) for sz in sizes]
            lines.append(f"| {st} | {mp} | " + " | ".join(cells) + " |")
    text = "\n".join(lines) + "\n"
    out = Path(args.out)
    stem = f"atlas_scaling_{info['date']}"
    write_csv(out / f"{stem}.csv", rows, columns=COLUMNS)
    write_csv(out / f"{stem}_fit.csv", fits, columns=FIT_COLUMNS)
    write_text(out / f"{stem}.md", text)
    print(text, end="")
    print(f"wrote {out / stem}.md, .csv, _fit.csv", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
