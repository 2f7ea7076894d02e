"""``hatchrender turntable``: a turntable animation (GIF or MP4, imageio) and its flicker figure."""
from __future__ import annotations

import sys
from pathlib import Path

import click

from hatchgen.cli.conventions import EXIT_WRITTEN, Command
from renderer.cli.helpers import scene_argument

__all__ = ["turntable", "write_animation"]


def write_animation(path, frames, *, fps: float) -> Path:
    """Write ``frames`` (an iterable of (H, W, 3) uint8) to ``path`` as they come: :func:`renderer.animation.open_animation`."""
    from renderer.animation import open_animation

    with open_animation(path, fps=fps) as add:
        for frame in frames:
            add(frame)
    return Path(path)


@click.command("turntable", cls=Command, epilog=f"""\b
Examples:
  hatchrender turntable --frames 36 --out out/teapot.gif
  hatchrender turntable teapot_penink --frames 90 --size 512x512 --out out/t.mp4
  hatchrender turntable --frames 8 --degrees 16 --out out/slow.gif   # slow turn: flicker

\b
Frames are written as they are rendered (memory does not grow with --frames).
.mp4 needs the video extra: pip install 'hatchgen[video]'. Prints the animation's
path on stdout, the flicker figure on stderr (--json: one JSON document on
stdout with the path and the figures).
{EXIT_WRITTEN}""")
@scene_argument
@click.option("--frames", type=click.IntRange(1, 10000), default=36, help="Number of frames.")
@click.option("--degrees", type=float, default=360.0, help="Camera turn over all frames.")
@click.option("--size", metavar="WxH", show_default="the scene's", help="Frame size, e.g. 512x512.")
@click.option("--fps", type=click.FloatRange(0.1, 240), default=12.0, help="Frames per second of the file.")
@click.option("--window", type=click.IntRange(1, 256), default=8,
              help="Block size of the windowed brightness the flicker figure uses.")
@click.option("--out", required=True, type=click.Path(dir_okay=False),
              help="Output file: a .gif or .mp4 (its folder must exist).")
@click.option("--json", "as_json", is_flag=True, help="Print the path and the figures as one JSON document.")
def turntable(scene_file, frames, degrees, size, fps, window, out, as_json):
    """Render SCENE (a .toml file or a shipped scene's name; default: the teapot in
    pen-and-ink) while the camera orbits the Y axis, write the animation to --out and
    report its flicker: the mean |change| of windowed brightness between consecutive
    frames (0 = nothing changes)."""
    import json

    from hatchgen.io.atomic import check_output_file
    from renderer.animation import SUFFIXES, check_video_support, open_animation
    from renderer.cli.helpers import parse_size, scene_inputs
    from renderer.gpu.pipeline import Renderer
    from renderer.measure.turntable import FlickerMeter, iter_turntable
    from renderer.scene import load_scene

    out_path = check_output_file(out, what="--out", suffixes=SUFFIXES, inputs=[scene_file] if scene_file else [])
    check_video_support(out_path)
    overrides = {"output.size": parse_size(size)} if size else None
    scene = load_scene(scene_file, overrides=overrides)
    check_output_file(out_path, what="--out", suffixes=SUFFIXES, inputs=scene_inputs(scene))
    bar = None
    if sys.stderr.isatty():
        from tqdm import tqdm

        bar = tqdm(total=frames, desc="turntable", unit="frame", file=sys.stderr)
    meter = FlickerMeter(frames, window=window)
    try:
        with Renderer() as renderer, open_animation(out_path, fps=fps) as add:
            for image in iter_turntable(renderer, scene, frames=frames, degrees=degrees,
                                        progress=bar.update if bar is not None else None):
                add(image)
                meter.add(image)
    finally:
        if bar is not None:
            bar.close()
    value = meter.value
    w, h = scene.output.size
    print(f"hatchrender: wrote {out_path} ({frames} frames, {w}x{h})", file=sys.stderr)
    print(f"flicker: {value:.6f} (mean |Δ {window}x{window}-windowed brightness| between frames, "
          f"{degrees / frames:g}° a frame)", file=sys.stderr)
    if as_json:
        click.echo(json.dumps({"out": str(out_path), "frames": frames, "size": [w, h], "degrees": degrees,
                               "fps": fps, "window": window, "flicker": value}, sort_keys=True, indent=2))
    else:
        click.echo(str(out_path))
