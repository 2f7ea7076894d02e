"""``hatchrender compare``: one scene, several atlases (and modes) -> a labelled contact sheet + metrics."""
from __future__ import annotations

import sys
from pathlib import Path

import click

from hatchgen.cli.conventions import EXIT_WRITTEN, Command, NamedChoice, name_completer
from hatchgen.errors import InputError
from renderer.cli.helpers import (PENINK_MEASURED_MODES, SCENE_HELP, check_out, input_files, load_atlases,
                                  parse_size_range, scene_argument, write_png)
from renderer.scene.sections import ATLAS_PRESETS

__all__ = ["compare"]

SIZE_RANGE = (16, 2048)  # the 4x artifact reference must fit GL's 8192 limit of a scene


def _label(entry) -> list:
    t = entry.get("tone") or {}

    def f(v, d=3):
        return "-" if v is None or v != v else f"{v:.{d}f}"

    return [f"{entry['atlas']} / {entry['mode']}",
            f"rho {f(t.get('spearman'))}  rev {f(t.get('reversal'))}  range {f(t.get('tonal_range'), 2)}",
            f"artifact {f(entry.get('artifact'))}  margin {f(entry['monotonicity_margin'])}  "
            f"seam {f(entry['seam_ratio'], 2)}"]


@click.command("compare", cls=Command, epilog=f"""\b
Examples:
  hatchrender compare --atlas crosshatch --atlas stipple --atlas bricks --atlas pencil \\
      --atlas comic --mode seed --mode array --out out/sheet.png --metrics out/metrics.json
  hatchrender compare multi_atlas_teapot --atlas pencil --size 256x256 --out out/sheet.png

\b
{SCENE_HELP}
Prints the sheet's path (and the --metrics file's) on stdout, one per line; the
metrics table goes to stderr.
{EXIT_WRITTEN}""")
@scene_argument
@click.option("--atlas", "atlases", multiple=True, required=True, shell_complete=name_completer(lambda: ATLAS_PRESETS),
              help="An atlas to compare (repeat): a preset (" + ", ".join(ATLAS_PRESETS) + ") or an atlas .json.")
@click.option("--mode", "modes", multiple=True, type=NamedChoice(PENINK_MEASURED_MODES, what="a compare mode"),
              show_default="array", help="Pen-and-ink mode(s) to render (repeat).")
@click.option("--size", metavar="WxH", show_default="512x512 for the default teapot, else the scene's",
              help="Size of each frame, each side 16..2048.")
@click.option("--out", required=True, type=click.Path(dir_okay=False),
              help="Output file: the contact sheet, a .png (its folder must exist).")
@click.option("--metrics", type=click.Path(dir_okay=False), show_default="not written",
              help="Output file: the metrics, a .json (its folder must exist).")
def compare(scene_file, atlases, modes, size, out, metrics):
    """Render SCENE (default: the shipped scene teapot_penink at 512x512) with every
    --atlas (and --mode) into one contact sheet.

    Per frame: the atlas's tone metrics (monotonicity margin, mip drift, nesting loss, seam ratio),
    its rendered tone curve on the lit sphere (Spearman, largest reversal, tonal range: see
    'hatchrender tone-curve') and an artifact measure: the mean absolute brightness difference over
    the object from a 4x-supersampled render of the same scene and atlas (area-downsampled),
    plus 1 - SSIM. The table goes to stderr, the JSON to --metrics.
    """
    from hatchgen.io.atomic import atomic_write_bytes
    from renderer.measure.compare import compare as run_compare
    from renderer.measure.compare import format_table, metrics_json
    from renderer.measure.contact import contact_sheet
    from renderer.scene import load_scene

    inputs = input_files(scene_file, atlases)
    out_path = check_out(out, what="--out", suffix=".png", inputs=inputs)
    metrics_path = check_out(metrics, what="--metrics", suffix=".json", inputs=inputs) if metrics else None
    overrides = {}
    if size is not None:
        overrides["output.size"] = parse_size_range(size, *SIZE_RANGE)
    elif scene_file is None:
        overrides["output.size"] = [512, 512]
    from renderer.resources import scene_path

    default = scene_path("teapot_penink")
    scene = load_scene(scene_file if scene_file is not None or not default.is_file() else default,
                       overrides=overrides)
    if size is None and not all(SIZE_RANGE[0] <= v <= SIZE_RANGE[1] for v in scene.output.size):
        raise InputError(f"[output].size: {list(scene.output.size)} is out of range for compare "
                         f"(allowed: each side {SIZE_RANGE[0]}..{SIZE_RANGE[1]}, or pass --size)")
    modes = tuple(dict.fromkeys(modes)) or ("array",)
    loaded = load_atlases(atlases, scene)
    if "seed" in modes:
        for spec, atlas in zip(atlases, loaded):
            if atlas.tones != 5:
                raise InputError(f"--atlas: {spec!r} has {atlas.tones} tones; --mode seed needs 5 "
                                 "(allowed: 5-tone atlases, or --mode array only)")
    from renderer.measure.compare import atlas_label

    labels = [atlas_label(a) for a in atlases]
    entries = run_compare(scene, loaded, modes=modes, labels=labels,
                          progress=lambda msg: print(f"hatchrender: compare {msg}", file=sys.stderr))
    w, h = scene.output.size
    title = (f"{Path(scene_file).name if scene_file else 'default teapot'} {w}x{h}; tone curve on the lit sphere; "
             f"artifact = mean |frame - 4x supersampled|")
    sheet = contact_sheet([e["frame"] for e in entries], [_label(e) for e in entries], columns=len(modes),
                          title=title)
    meta = {"scene": Path(scene_file).name if scene_file else "default teapot", "size": [w, h],
            "supersample": 4, "modes": list(modes)}
    text = metrics_json(entries, meta=meta)
    write_png(out_path, sheet)
    if metrics_path is not None:
        atomic_write_bytes(metrics_path, text.encode("utf-8"))
    click.echo(format_table(entries), err=True)
    print(f"hatchrender: wrote {out_path} ({sheet.shape[1]}x{sheet.shape[0]})"
          + (f" and {metrics_path}" if metrics_path else ""), file=sys.stderr)
    click.echo(str(out_path))
    if metrics_path is not None:
        click.echo(str(metrics_path))
