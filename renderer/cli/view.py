"""``hatchrender view``: the interactive viewer (the seed's mouse and keys) on the ``render`` pipeline."""
from __future__ import annotations

from pathlib import Path

import click

from hatchgen.errors import InputError
from renderer.meshes.formats import BUILTIN_MESHES

__all__ = ["view", "window_size"]

#: largest default window side when the scene's [output].size is bigger (the scene's 1024² default)
MAX_DEFAULT_SIDE = 768


def window_size(scene_size, requested=None) -> list:
    """The initial window size: ``--size`` if given, else the scene's size scaled to fit 768x768.

    Examples
    --------
    >>> window_size((1024, 512))
    [768, 384]
    >>> window_size((1024, 1024), "300x200")
    [300, 200]
    """
    from renderer.cli.helpers import parse_size

    if requested is not None:
        return parse_size(requested)
    w, h = (int(v) for v in scene_size)
    scale = min(1.0, MAX_DEFAULT_SIDE / max(w, h))
    return [max(1, round(w * scale)), max(1, round(h * scale))]


@click.command("view")
@click.argument("scene_file", required=False, type=click.Path(dir_okay=False))
@click.option("--mesh", help=f"{' | '.join(BUILTIN_MESHES)} | a mesh file path")
@click.option("--size", help="window size WxH (default: the scene's [output].size, at most 768 a side)")
@click.option("--screenshot-dir", default=".", show_default=True, type=click.Path(file_okay=False),
              help="where the s key writes hatchrender_<n>.png")
def view(scene_file, mesh, size, screenshot_dir):
    """Open SCENE_FILE (TOML; default: the teapot in pen-and-ink) in a window.

    \b
    Mouse: left drag orbits the camera, right drag moves r, middle drag orbits the light, wheel zooms.
    Keys: b basic, t toon, p pencil hatching, o generated hatching, i comic stipple, u bricks,
          w wireframe, f textured, m seed/array mode, l vertex/fragment lighting,
          s screenshot (path on stdout), h help, Esc quit.
    \b
    Examples:
      hatchrender view
      hatchrender view assets/scenes/teapot_toon.toml --size 512x512
      xvfb-run -s '-screen 0 1024x768x24 +extension GLX' hatchrender view --mesh sphere
    """
    from hatchgen.io.atomic import check_writable_dir
    from renderer.scene import load_scene

    overrides = {}
    if mesh is not None:
        overrides["mesh.source"] = str(Path(mesh).resolve()) if Path(mesh).suffix or "/" in mesh else mesh
    scene = load_scene(scene_file, overrides=overrides)
    scene = scene.replace(**{"output.size": window_size(scene.output.size, size)})
    check_writable_dir(Path(screenshot_dir), what="--screenshot-dir")
    import os

    if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
        raise InputError("DISPLAY: not set (allowed: an X display, e.g. DISPLAY=:0; headless: "
                         "Xvfb :99 -screen 0 1024x768x24 +extension GLX & DISPLAY=:99 hatchrender view)")
    from renderer.viewer.window import Viewer

    return Viewer(scene, screenshot_dir=screenshot_dir).run()
