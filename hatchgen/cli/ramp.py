"""``hatchgen ramp``: write a 1D toon ramp as an N×1 PNG plus a JSON sidecar."""
from __future__ import annotations

import click

from hatchgen.cli.conventions import EXIT_WRITTEN, Command, NamedChoice, out_dir_callback
from hatchgen.errors import InputError
from hatchgen.ramps import KINDS


def parse_thresholds(text):
    """``"0.5"`` → 0.5, ``"0.2,0.6"`` → [0.2, 0.6], None → None (raises InputError naming --threshold)."""
    if text is None:
        return None
    parts = [p.strip() for p in str(text).split(",")]
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise InputError(f"--threshold: {text!r} is not a number or comma-separated numbers (allowed: 0..1)") from None
    return values[0] if len(values) == 1 else values


@click.command(
    "ramp",
    cls=Command,
    epilog=f"""\b
Examples:
  hatchgen ramp --kind diffuse --out out/ramps                 # 2 bands, threshold 0.5
  hatchgen ramp --kind diffuse --bands 3 --softness 0.2 --out out/ramps
  hatchgen ramp --kind diffuse --bands 3 --threshold 0.3,0.7 --name diffuse3 --out out/ramps
  hatchgen ramp --kind specular --threshold 0.6 --out out/ramps
  hatchgen ramp --kind edge --threshold 0.25 --width 64 --out out/ramps

\b
Prints the PNG's path on stdout (the JSON sidecar is beside it, same stem).
{EXIT_WRITTEN}""",
)
@click.option("--kind", required=True, type=NamedChoice(KINDS, what="a ramp kind"), help="diffuse (bands of max(N·L,0)), specular (step of the highlight term) "
              "or edge (silhouette ramp of max(N·V,0)).")
@click.option("--width", default=256, show_default=True, type=int, help="Texels, 2..4096.")
@click.option("--bands", default=2, show_default=True, type=int, help="Diffuse bands, 1..256 (band k has value (k+1)/bands).")
@click.option("--threshold", default=None, metavar="T[,T...]", show_default="diffuse 0.5 (2 bands) or evenly spaced; specular 0.5; edge 0.3",
              help="Step position(s) in [0,1]; diffuse with N bands takes N-1 increasing values, edge the "
                   "silhouette width.")
@click.option("--softness", default=0.0, show_default=True, type=float,
              help="0 = the seed's hard steps; up to 1 widens each step into a smooth, area-anti-aliased transition.")
@click.option("--name", default=None, show_default="the kind", help="File stem of the PNG and JSON.")
@click.option("--out", "out_dir", callback=out_dir_callback, required=True, type=click.Path(file_okay=True, dir_okay=True),
              help="Output folder (created if needed); NAME.png and NAME.json go inside it.")
def ramp(kind, width, bands, threshold, softness, name, out_dir):
    """Write a 1D toon ramp: DIR/NAME.png (WIDTH×1, 8-bit grayscale) + DIR/NAME.json.

    The ramp is a lookup texture for toon shading, left = unlit/dark end,
    texel i at x = (i + 0.5) / width. Sample it with NEAREST filtering,
    CLAMP_TO_EDGE wrapping, as linear (non-sRGB) data and without mipmaps —
    the conventions of three.js MeshToonMaterial.gradientMap, Godot toon ramps
    and Unity toon shaders.
    """
    from hatchgen.io.ramp_files import write_ramp

    path = write_ramp(out_dir, kind, name=name, width=width, bands=bands, threshold=parse_thresholds(threshold),
                      softness=softness)
    click.echo(str(path))
