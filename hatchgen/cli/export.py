"""``hatchgen export``: an atlas (and its toon ramps) ready for an engine, with a material that uses it."""
from __future__ import annotations

import sys

import click

from hatchgen.cli.conventions import EXIT_WRITTEN, Command, NamedChoice, name_completer, out_dir_callback
from hatchgen.errors import InputError
from hatchgen.export import ENGINES

__all__ = ["export", "parse_bands"]


def parse_bands(text: str) -> tuple:
    """``"2,3,5"`` -> (2, 3, 5); InputError naming --bands otherwise.

    Examples
    --------
    >>> parse_bands("3, 2")
    (3, 2)
    """
    parts = [p.strip() for p in str(text).split(",")]
    if not all(p.isdigit() and 1 <= int(p) <= 128 for p in parts):
        raise InputError(f"--bands: {text!r} is not a list of band counts (allowed: e.g. 2,3,5; each 1..128)")
    return tuple(int(p) for p in parts)


def _atlas_names() -> tuple:
    from hatchgen.presets import ALLOWED

    return ALLOWED


@click.command(
    "export",
    cls=Command,
    epilog=f"""\b
Examples:
  hatchgen export crosshatch --engine three --out out/three      # then: cd out/three && npm install
  hatchgen export pencil --engine blender --out out/blender      # blender --python out/blender/pencil_material.py
  hatchgen export out/atlases/stipple.json --engine three --bands 2,4 --out out/three

\b
Prints the path of each file written on stdout, one per line; the summary on stderr.
{EXIT_WRITTEN}""",
)
@click.argument("atlas_spec", metavar="ATLAS", shell_complete=name_completer(_atlas_names))
@click.option("--engine", required=True, type=NamedChoice(ENGINES, what="an engine"), help="Target engine.")
@click.option("--out", "out_dir", required=True, type=click.Path(file_okay=False), callback=out_dir_callback,
              help="Output folder (created if needed); the exported files go inside it.")
@click.option("--size", default=512, type=int,
              help="Tile side of a generated preset (power of two 32..4096; ignored for hand-drawn sets and JSON).")
@click.option("--tones", default=5, type=int, help="Tones of a generated preset, 2..16.")
@click.option("--seed", default=0, type=int, help="Seed of a generated preset.")
@click.option("--bands", default="2,3,4,5", help="three: toon diffuse ramps to write (band counts).")
@click.option("--name", default=None, show_default="the atlas's name", help="File stem of the outputs.")
def export(atlas_spec, engine, out_dir, size, tones, seed, bands, name):
    """Export ATLAS (a preset name or an atlas .json) for ENGINE into --out.

    \b
    three:   <name>.hatching.bin/.json (packed RGBA layers, hatchgen's own mip levels), hatching.js
             (createHatchingMaterial: a ShaderMaterial toned by the scene's lights), ramps/ for
             MeshToonMaterial.gradientMap, index.html + package.json (three.js from npm, no CDN).
    blender: <name>_tone<t>.png images and <name>_material.py, which builds an EEVEE node material
             (Shader to RGB -> tone -> mix of the two neighbouring tone images).
    """
    from hatchgen.cli.atlas import validate_atlas_args
    from hatchgen.export import export_files, write_export
    from hatchgen.io.png_json import check_name, precheck_out_dir
    from hatchgen.names import STYLES
    from hatchgen.presets import load_atlas

    band_counts = parse_bands(bands)
    validate_atlas_args(STYLES[0], size, tones, "strokes", seed, 2)  # checks size, tones, seed (any style)
    if name is not None:
        check_name(name, what="--name")
    precheck_out_dir(out_dir, what="--out")
    atlas = load_atlas(atlas_spec, size=size, tones=tones, seed=seed, what="ATLAS")
    options = {"name": name}
    if engine == "three":
        options["bands"] = band_counts
    files = export_files(atlas, engine=engine, **options)
    last = next(f for f in files if f.endswith((".hatching.json", "_material.py")))
    written = write_export(out_dir, files, last=last)
    for path in written:
        click.echo(str(path))
    print(f"hatchgen: exported {atlas.name} ({atlas.tones} tones, {atlas.size}², {atlas.n_levels} levels) for {engine}: "
          f"{len(written)} files in {out_dir}", file=sys.stderr)
