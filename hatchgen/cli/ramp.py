"""``hatchgen ramp``: write a 1D toon ramp as an N×1 PNG plus a JSON sidecar."""
from __future__ import annotations

import click

from hatchgen.cli import nonempty_path

from hatchgen.errors import InputError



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
    context_settings={"help_option_names": ["-h", "--help"]},
    epilog="""\b
Examples:
  hatchgen ramp --kind diffuse --out out/ramps                 # 2 bands, threshold 0.5
  hatchgen ramp --kind diffuse --bands 3 --softness 0.2 --out out/ramps
  hatchgen ramp --kind diffuse --bands 3 --threshold 0.3,0.7 --name diffuse3 --out out/ramps
  hatchgen ramp --kind specular --threshold 0.6 --out out/ramps
  hatchgen ramp --kind edge --threshold 0.25 --width 64 --out out/ramps

\b
Exit codes: 0 written, 2 bad input (one line on stderr, nothing written).""",
)
@click.option("--kind", required=True, help="diffuse (bands of max(N·L,0)), specular (step of the highlight term) "
              "or edge (silhouette ramp of max(N·V,0)).")
@click.option("--width", default=256, show_default=True, type=int, help="Texels, 2..4096.")
@click.option("--bands", default=2, show_default=True, type=int, help="Diffuse bands, 1..256 (band k has value (k+1)/bands).")
@click.option("--threshold", default=None, metavar="T[,T...]",
              help="Step position(s) in [0,1]. Defaults: diffuse 0.5 (2 bands) or evenly spaced; specular 0.5; "
                   "edge 0.3 (the silhouette width). Diffuse with N bands takes N-1 increasing values.")
@click.option("--softness", default=0.0, show_default=True, type=float,
              help="0 = the seed's hard steps; up to 1 widens each step into a smooth, area-anti-aliased transition.")
@click.option("--name", default=None, help="File stem (default: the kind).")
@click.option("--out", "out_dir", callback=nonempty_path, required=True, type=click.Path(file_okay=True, dir_okay=True),
              help="Output directory (created if needed).")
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
