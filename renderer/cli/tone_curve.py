"""``hatchrender tone-curve``: rendered brightness against lighting on a lit sphere; exit 3 when not monotone."""
from __future__ import annotations

import io
import json
import sys
from pathlib import Path

import click

from hatchgen.cli.conventions import EXIT_MEASURED, Command, NamedChoice, name_completer
from hatchgen.errors import InputError, MeasurementError
from renderer.cli.helpers import SCENE_HELP, scene_argument
from renderer.cli.helpers import PENINK_MEASURED_MODES
from renderer.scene.sections import ATLAS_PRESETS

__all__ = ["tone_curve", "plot_curve", "run_tone_curve"]

SIZE_RANGE = (32, 4096)


def plot_curve(stats: dict, *, title: str = "") -> bytes:
    """PNG bytes of the curve (matplotlib Agg, no version metadata: byte-identical for the same stats)."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    import numpy as np

    centers = np.asarray(stats["centers"], float)
    curve = np.array([np.nan if v is None else v for v in stats["curve"]], float)
    fig, ax = plt.subplots(figsize=(6, 4), dpi=100)
    try:
        ax.plot([0, 1], [0, 1], color="0.8", lw=1, ls="--", label="brightness = lighting")
        ax.plot(centers, curve, "o-", color="k", ms=3, lw=1.2, label=f"rendered (window {stats['window']} px)")
        if stats.get("reversal_from") is not None:
            ax.annotate("", xy=(stats["reversal_to"], curve[int(stats["reversal_to"] * stats["bins"])]),
                        xytext=(stats["reversal_from"], curve[int(stats["reversal_from"] * stats["bins"])]),
                        arrowprops={"arrowstyle": "->", "color": "red"})
        rho = stats["spearman"]
        verdict = "monotone" if stats["monotone"] else "NOT monotone"
        ax.set_title(f"{title}\nSpearman {rho:.4f}  reversal {stats['reversal']:.4f}  "
                     f"range {stats['tonal_range']:.3f}  ({verdict})", fontsize=9)
        ax.set_xlabel("lighting (G-buffer)")
        ax.set_ylabel("brightness (window mean)")
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1)
        ax.grid(True, color="0.92")
        ax.legend(loc="upper left", fontsize=8)
        fig.tight_layout()
        buf = io.BytesIO()
        fig.savefig(buf, format="png", metadata={"Software": None})
    finally:
        plt.close(fig)
    return buf.getvalue()


def run_tone_curve(scene, atlas, *, window="auto", renderer=None) -> dict:
    """Render ``scene`` with ``atlas`` and return the tone-curve stats (see :mod:`renderer.measure.tonecurve`)."""
    from renderer.measure.compare import measure_tone

    from renderer.gpu.pipeline import renderer_or_new

    with renderer_or_new(renderer) as r:
        stats = measure_tone(r, scene, atlas, window=window)
    stats.pop("frame")
    return stats


@click.command("tone-curve", cls=Command, epilog=f"""\b
Examples:
  hatchrender tone-curve --atlas pencil --out out/pencil_curve.png
  hatchrender tone-curve --atlas comic --size 256x256 --json --out out/c.png

\b
{SCENE_HELP}
Prints the plot's path on stdout, the figures on stderr (--json: the curve and
its figures as one JSON document on stdout instead).
{EXIT_MEASURED}""")
@scene_argument
@click.option("--atlas", show_default="the scene's", shell_complete=name_completer(lambda: ATLAS_PRESETS),
              help="A preset (" + ", ".join(ATLAS_PRESETS) + ") or an atlas .json.")
@click.option("--mode", type=NamedChoice(PENINK_MEASURED_MODES, what="a tone-curve mode"),
              show_default="the scene's", help="Pen-and-ink mode.")
@click.option("--size", metavar="WxH", show_default="the scene's, 512x512 for the sphere",
              help="Frame size, each side 32..4096.")
@click.option("--window", default="auto",
              help="Brightness averaging box in pixels: an odd number, or 'auto' (about one stroke period).")
@click.option("--out", required=True, type=click.Path(dir_okay=False),
              help="Output file: the plot, a .png (its folder must exist).")
@click.option("--json", "as_json", is_flag=True, help="Print the curve and its figures as one JSON document.")
def tone_curve(scene_file, atlas, mode, size, window, out, as_json):
    """Measure how rendered brightness follows lighting; exit 3 when it is not monotone.

    Renders SCENE (default: the shipped scene sphere_tone, a lit sphere with no highlights, no
    silhouettes, white background), takes each pixel's lighting from the G-buffer and the rendered
    brightness averaged over a box of about one stroke period ('auto': the atlas's dominant stroke
    wavelength over the projected texel density, odd, 9..H/16 px), bins it by lighting (32 bins,
    >= 20 px each) and reports the curve, its Spearman correlation, the largest reversal (largest
    drop of the curve as lighting increases, brightness 0..1) and the tonal range.

    Not monotone (exit 3, after writing the plot) means Spearman < 0.95 or a reversal > 0.03.
    """
    from hatchgen.io.atomic import atomic_write_bytes
    from renderer.cli.helpers import check_out, input_files, load_atlases, parse_size_range
    from renderer.measure.compare import atlas_label, tone_scene
    from renderer.measure.tonecurve import curve_json

    out_path = check_out(out, what="--out", suffix=".png", inputs=input_files(scene_file, [atlas] if atlas else []))
    if window != "auto":
        if not window.isdigit() or int(window) < 1 or int(window) % 2 == 0 or int(window) > 255:
            raise InputError(f"--window: {window!r} is not an odd pixel count (allowed: auto, or 1, 3, ..., 255)")
        window = int(window)
    overrides = {}
    if size is not None:
        overrides["output.size"] = parse_size_range(size, *SIZE_RANGE)
    if mode is not None:
        overrides["style.mode"] = mode
    scene = tone_scene(scene_file, overrides=overrides)
    spec = atlas if atlas is not None else scene.style.atlas
    loaded = load_atlases([spec], scene)[0]
    stats = run_tone_curve(scene, loaded, window=window)
    name = atlas_label(spec)
    title = f"{name} / {scene.style.mode} on {Path(scene_file).name if scene_file else 'the lit sphere'}"
    atomic_write_bytes(out_path, plot_curve(stats, title=title))
    if as_json:
        data = curve_json({"atlas": name, "mode": scene.style.mode, "size": list(scene.output.size), **stats})
        click.echo(json.dumps(data, sort_keys=True, indent=2))
    else:
        click.echo(str(out_path))
    print(f"hatchrender: {name}: Spearman {stats['spearman']:.4f}, reversal {stats['reversal']:.4f}, "
          f"range {stats['tonal_range']:.3f}, window {stats['window']} px; wrote {out_path}", file=sys.stderr)
    if not stats["monotone"]:
        raise MeasurementError(f"tone curve of {name} is not monotone: Spearman {stats['spearman']:.4f} "
                               f"(needs >= 0.95), largest reversal {stats['reversal']:.4f} (needs <= 0.03)")
