"""``hatchgen atlas``: generate a tone atlas and write PNG levels, strip, KTX2 and JSON."""
from __future__ import annotations

import click

from hatchgen.cli.conventions import EXIT_WRITTEN, Command, NamedChoice, closest, out_dir_callback
from hatchgen.atlas import MIP_MODES
from hatchgen.errors import InputError
from hatchgen.names import STYLES

SIZE_RANGE = (32, 4096)
TONES_RANGE = (2, 16)
SUPERSAMPLE_RANGE = (1, 8)


def parse_targets(text, tones: int):
    """Parse ``--targets`` ("0.04,0.2,...") into a tuple; None stays None.

    Values must be numbers in [0, 1], strictly increasing, one per tone.
    """
    if text is None:
        return None
    try:
        values = tuple(float(p) for p in str(text).split(","))
    except ValueError:
        raise InputError(f"--targets: {text!r} is not a comma-separated list of numbers (allowed: T values in [0, 1])") from None
    if len(values) != tones:
        raise InputError(f"--targets: {len(values)} values given for --tones {tones} (allowed: exactly {tones} values)")
    bad = [v for v in values if not 0.0 <= v <= 1.0]
    if bad:
        raise InputError(f"--targets: {bad[0]:g} is outside [0, 1] (allowed: darkness values in [0, 1])")
    if any(b <= a for a, b in zip(values, values[1:])):
        raise InputError(f"--targets: {text} is not strictly increasing (allowed: increasing darkness, lightest tone first)")
    return values


def validate_atlas_args(style, size, tones, mips, seed, supersample) -> None:
    """Check the atlas arguments before anything is generated or written."""
    if style not in STYLES:
        raise InputError(f"--style: {style!r} is not a style (allowed: {', '.join(STYLES)}){closest(style, STYLES)}")
    lo, hi = SIZE_RANGE
    if not lo <= size <= hi or size & (size - 1):
        raise InputError(f"--size: {size} is not a power of two in {lo}..{hi} (allowed: 32, 64, ..., 4096)")
    lo, hi = TONES_RANGE
    if not lo <= tones <= hi:
        raise InputError(f"--tones: {tones} is out of range (allowed: {lo}..{hi})")
    if mips not in MIP_MODES:
        raise InputError(f"--mips: {mips!r} is not a mip mode (allowed: {', '.join(MIP_MODES)}){closest(mips, MIP_MODES)}")
    if seed < 0 or seed >= 2**63:
        raise InputError(f"--seed: {seed} is out of range (allowed: 0..2^63-1)")
    lo, hi = SUPERSAMPLE_RANGE
    if not lo <= supersample <= hi:
        raise InputError(f"--supersample: {supersample} is out of range (allowed: {lo}..{hi})")


@click.command(
    "atlas",
    cls=Command,
    epilog=f"""\b
Examples:
  hatchgen atlas --style crosshatch --size 512 --out out/atlases
  hatchgen atlas --style stipple --size 256 --tones 7 --seed 3 --out out/atlases
  hatchgen atlas --style bricks --mips box --name bricks_box --out out/atlases
  hatchgen atlas --style crosshatch --tones 5 --targets 0.03,0.2,0.4,0.6,0.8 --out out/atlases

\b
Writes DIR/NAME.json, DIR/NAME/tone{{t}}_level{{l}}.png, DIR/NAME_strip.png and
DIR/NAME.ktx2 (NAME defaults to the style); prints the JSON path on stdout
(it names every other file of the atlas), the summary on stderr.
{EXIT_WRITTEN}""",
)
@click.option("--style", default=STYLES[0], type=NamedChoice(STYLES, what="a style"),
              help="Stroke style: " + ", ".join(STYLES) + ".")
@click.option("--size", default=256, show_default=True, type=int, help="Tile side, a power of two 32..4096.")
@click.option("--tones", default=5, show_default=True, type=int, help="Number of tones, 2..16 (tone 0 = paper).")
@click.option("--targets", default=None, metavar="D0,D1,...",
              show_default="hatchgen.tam.default_targets", help="Target darkness per tone, increasing, in [0,1].")
@click.option("--mips", default="strokes", type=NamedChoice(MIP_MODES, what="a mip mode"),
              help="strokes (re-rendered per level, crisp), box (area-filtered) or none (level 0 only).")
@click.option("--seed", default=0, show_default=True, type=int, help="Random seed; same seed, same bytes.")
@click.option("--supersample", default=2, show_default=True, type=int, help="Stroke anti-aliasing factor, 1..8.")
@click.option("--name", default=None, show_default="the style", help="File stem of the outputs.")
@click.option("--out", "out_dir", required=True, type=click.Path(), callback=out_dir_callback,
              help="Output folder (created if needed); the atlas's files go inside it.")
def atlas(style, size, tones, targets, mips, seed, supersample, name, out_dir):
    """Generate a tone atlas (tonal art map): T nested tones × a mip chain."""
    import sys
    import time

    from hatchgen.io.png_json import check_name, precheck_out_dir, write_atlas

    t0 = time.perf_counter()
    validate_atlas_args(style, size, tones, mips, seed, supersample)
    target_values = parse_targets(targets, tones)
    name = check_name(style if name is None else name, what="--name")
    precheck_out_dir(out_dir, what="--out")
    from hatchgen.tam import make_atlas

    result = make_atlas(style, size=size, tones=tones, targets=target_values, mips=mips, seed=seed,
                        supersample=supersample, progress=sys.stderr.isatty())
    path = write_atlas(result, out_dir, name=name)
    d = result.darkness()
    click.echo(str(path))
    click.echo(
        f"{name}: {style}, {result.tones} tones × {result.n_levels} levels, {size}², mips {mips}, seed {seed}, "
        f"darkness {d[0, 0]:.3f}..{d[-1, 0]:.3f}, {time.perf_counter() - t0:.2f} s",
        err=True,
    )
