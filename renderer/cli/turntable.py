"""``hatchrender turntable``: a turntable animation (GIF or MP4, imageio) and its flicker figure."""
from __future__ import annotations

import sys
from pathlib import Path

import click

from hatchgen.errors import InputError

__all__ = ["turntable", "write_animation"]


def write_animation(path, frames, *, fps: float) -> Path:
    """Write ``frames`` ((H, W, 3) uint8) to ``path`` (.gif loops forever; .mp4 needs imageio-ffmpeg), atomically."""
    import os
    import tempfile

    import imageio.v2 as imageio

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".mp4":
        try:
            import imageio_ffmpeg  # noqa: F401
        except ImportError:
            raise InputError(f"--out: {str(path)!r} needs imageio-ffmpeg for .mp4 (allowed: a .gif, "
                             "or pip install imageio-ffmpeg)") from None
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=suffix)
    os.close(fd)
    try:
        if suffix == ".gif":
            imageio.mimsave(tmp, list(frames), format="GIF", duration=1000.0 / fps, loop=0)
        else:
            imageio.mimsave(tmp, list(frames), format="FFMPEG", fps=fps, macro_block_size=1)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


@click.command("turntable", context_settings={"help_option_names": ["-h", "--help"]}, epilog="""\b
Examples:
  hatchrender turntable --frames 36 --out out/teapot.gif
  hatchrender turntable assets/scenes/teapot_penink.toml --frames 90 --size 512x512 --out out/t.mp4
  hatchrender turntable --frames 8 --degrees 16 --out out/slow.gif   # slow turn: flicker""")
@click.argument("scene_file", required=False, type=click.Path(dir_okay=False))
@click.option("--frames", type=click.IntRange(1, 10000), default=36, show_default=True, help="Number of frames.")
@click.option("--degrees", type=float, default=360.0, show_default=True, help="Camera turn over all frames.")
@click.option("--size", help="WxH (default: the scene's)")
@click.option("--fps", type=click.FloatRange(0.1, 240), default=12.0, show_default=True)
@click.option("--window", type=click.IntRange(1, 256), default=8, show_default=True,
              help="Block size of the windowed brightness the flicker figure uses.")
@click.option("--out", required=True, type=click.Path(dir_okay=False), help="output .gif or .mp4")
def turntable(scene_file, frames, degrees, size, fps, window, out):
    """Render SCENE_FILE (TOML; default: the teapot in pen-and-ink) while the camera
    orbits the Y axis, write the animation to --out and print its flicker: the mean
    |change| of windowed brightness between consecutive frames (0 = nothing changes)."""
    from renderer.cli.helpers import parse_size
    from renderer.gpu.pipeline import Renderer
    from renderer.scene import load_scene
    from renderer.measure.turntable import flicker, render_turntable

    from hatchgen.io.atomic import check_output_file
    from renderer.cli.helpers import scene_inputs

    out_path = check_output_file(out, what="--out", suffixes=(".gif", ".mp4"),
                                 inputs=[scene_file] if scene_file else [])
    if out_path.suffix.lower() == ".mp4":
        try:
            import imageio_ffmpeg  # noqa: F401
        except ImportError:
            raise InputError(f"--out: {out!r} needs imageio-ffmpeg for .mp4 (allowed: a .gif, "
                             "or pip install imageio-ffmpeg)") from None
    overrides = {"output.size": parse_size(size)} if size else None
    scene = load_scene(scene_file, overrides=overrides)
    check_output_file(out_path, what="--out", suffixes=(".gif", ".mp4"), inputs=scene_inputs(scene))
    bar = None
    if sys.stderr.isatty():
        from tqdm import tqdm

        bar = tqdm(total=frames, desc="turntable", unit="frame", file=sys.stderr)
    try:
        with Renderer() as renderer:
            images = render_turntable(renderer, scene, frames=frames, degrees=degrees,
                                      progress=bar.update if bar is not None else None)
    finally:
        if bar is not None:
            bar.close()
    write_animation(out_path, images, fps=fps)
    value = flicker(images, window=window)
    print(f"hatchrender: wrote {out_path} ({frames} frames, {scene.output.size[0]}x{scene.output.size[1]})",
          file=sys.stderr)
    click.echo(f"flicker: {value:.6f} (mean |Δ {window}x{window}-windowed brightness| between frames, "
               f"{degrees / frames:g}° a frame)")
