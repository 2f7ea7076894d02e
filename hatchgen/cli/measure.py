"""``hatchgen measure``: tone metrics of an atlas; exit 3 when darkness is not monotone."""
from __future__ import annotations

import click

from hatchgen.cli.conventions import Command


@click.command(
    "measure",
    cls=Command,
    epilog="""\b
Examples:
  hatchgen measure out/atlases/crosshatch.json
  hatchgen measure out/atlases/stipple.json --json > stipple-metrics.json

\b
Writes no file: the report (table, or JSON with --json) goes to stdout.
\b
Exit codes:
  0  darkness strictly increases with tone at every level (monotone)
  2  bad input: missing, corrupt or inconsistent atlas (one line on stderr)
  3  not monotone: some darker tone is not darker at some level
     (the report is still printed on stdout)""",
)
@click.argument("atlas_json", metavar="ATLAS.json", type=click.Path())
@click.option("--json", "as_json", is_flag=True, help="Print the metrics as one JSON document instead of a table.")
@click.option("--nesting-tolerance", default=1, show_default=True, type=click.IntRange(0, 255),
              help="Intensity rise (0..255) from tone t to t+1 not counted as lost ink.")
def measure(atlas_json, as_json, nesting_tolerance):
    """Measure an atlas: darkness per tone and level, monotonicity margin, mip
    drift, target error, nesting loss, seam ratio and crispness per level
    (definitions: python -m pydoc hatchgen.measure)."""
    from hatchgen.errors import MeasurementError
    from hatchgen.io.png_json import dumps_json, jsonable, read_atlas
    from hatchgen.measure import format_report, measure_atlas

    atlas = read_atlas(atlas_json)
    m = measure_atlas(atlas, nesting_tolerance=nesting_tolerance)
    if as_json:
        click.echo(dumps_json(jsonable({"atlas": str(atlas_json), **m})).decode("utf-8"), nl=False)
    else:
        click.echo(format_report(m, title=f"{atlas_json}: {atlas.style}, {atlas.tones} tones, {atlas.size}², "
                                           f"mips {atlas.mips}, seed {atlas.seed}"))
    if not m["monotone"]:
        t, lv = m["worst_step"]
        raise MeasurementError(
            f"{atlas_json}: not monotone: darkness of tone {t + 1} minus tone {t} at level {lv} is "
            f"{m['monotonicity_margin']:.4f} (must be > 0)"
        )
