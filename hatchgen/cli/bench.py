"""``hatchgen bench``: atlas generation accuracy versus time, CSV + Markdown + Pareto plot."""
from __future__ import annotations

import click

from hatchgen.atlas import STYLES
from hatchgen.cli.conventions import EXIT_WRITTEN, Command, name_completer, out_dir_callback


@click.command(
    "bench",
    cls=Command,
    epilog=f"""\b
Examples:
  hatchgen bench --quick                      # 128..512, about a minute on 2 cores
  hatchgen bench --out bench/results          # full sweep, 128..2048
  hatchgen bench --quick --styles crosshatch,bricks --repeats 1

\b
Writes DIR/atlas_bench.csv, .md and .png (atlas_bench_quick.* with --quick),
prints their paths on stdout and the Markdown table on stderr. Pareto rows
(per style) are marked with a star.
Definitions of error and time: python -m pydoc hatchgen.bench
{EXIT_WRITTEN}""",
)
@click.option("--quick", is_flag=True, help="Sizes 128, 256, 512 and 2 repeats (full: 128..2048, 3 repeats).")
@click.option("--out", "out_dir", callback=out_dir_callback, default="bench/results", type=click.Path(),
              help="Output folder (created if needed); the result files go inside it.")
@click.option("--styles", default="crosshatch,stipple,bricks", shell_complete=name_completer(lambda: STYLES),
              help="Comma-separated styles to sweep.")
@click.option("--repeats", type=int, default=None, show_default="3, or 2 with --quick",
              help="Timed repeats per configuration (median reported).")
@click.option("--seed", type=int, default=0, show_default=True, help="Stroke seed.")
def bench(quick, out_dir, styles, repeats, seed):
    """Sweep atlas size, mip mode (none/box/strokes) and supersampling (1/2/4) per
    style; measure generation time and accuracy (target error, mip drift, nesting
    loss, crispness) of each configuration in one run; mark the Pareto front."""
    import sys
    from pathlib import Path

    from hatchgen.bench import FULL_SIZES, QUICK_SIZES, run_atlas_sweep, write_atlas_results
    from hatchgen.benchkit import machine_info
    from hatchgen.errors import InputError
    from hatchgen.io.atomic import check_writable_dir

    chosen = tuple(dict.fromkeys(s.strip() for s in str(styles).split(",") if s.strip()))
    bad = [s for s in chosen if s not in STYLES]
    if not chosen or bad:
        raise InputError(f"--styles: {styles!r} names {'no style' if not chosen else 'unknown ' + ','.join(bad)} "
                         f"(allowed: comma-separated {'|'.join(STYLES)})")
    if repeats is None:
        repeats = 2 if quick else 3
    if not 1 <= repeats <= 20:
        raise InputError(f"--repeats: {repeats} is out of range (allowed: 1..20)")
    if seed < 0:
        raise InputError(f"--seed: {seed} is negative (allowed: 0, 1, 2, ...)")
    out = check_writable_dir(Path(out_dir), what="--out")
    info = machine_info(gl_renderer="n/a")
    rows = run_atlas_sweep(styles=chosen, sizes=QUICK_SIZES if quick else FULL_SIZES, repeats=repeats, seed=seed)
    notes = ["quick sweep (sizes 128, 256, 512)" if quick else "full sweep (sizes 128..2048)"]
    _, text, paths = write_atlas_results(rows, out, stem="atlas_bench_quick" if quick else "atlas_bench",
                                         info=info, notes=notes)
    click.echo(text, nl=False, err=True)
    for path in paths.values():
        click.echo(str(path))
    sys.stdout.flush()
