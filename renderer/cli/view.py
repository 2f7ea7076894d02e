"""``hatchrender view``: the interactive viewer (the seed's mouse and keys) on the ``render`` pipeline."""
from __future__ import annotations

from pathlib import Path

import click

from hatchgen.cli.conventions import EXIT_REPORTED, Command, name_completer, out_dir_callback
from hatchgen.errors import InputError
from renderer.cli.helpers import SCENE_HELP, scene_argument
from renderer.scene.sections import BUILTIN_MESHES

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


@click.command("view", cls=Command, epilog=f"""\b
Examples:
  hatchrender view
  hatchrender view teapot_toon --size 512x512
  xvfb-run -s '-screen 0 1024x768x24 +extension GLX' hatchrender view --mesh sphere

\b
{SCENE_HELP}
Each screenshot's path goes to stdout as it is written; the state to stderr.
{EXIT_REPORTED}""")
@scene_argument
@click.option("--mesh", show_default="the scene's", shell_complete=name_completer(lambda: BUILTIN_MESHES),
              help="A built-in mesh (" + ", ".join(BUILTIN_MESHES) + ") or a mesh file.")
@click.option("--size", metavar="WxH", show_default="the scene's [output].size, at most 768 a side",
              help="Window size.")
@click.option("--screenshot-dir", default=".", type=click.Path(file_okay=False), callback=out_dir_callback,
              help="Folder where the s key writes hatchrender_<n>.png.")
def view(scene_file, mesh, size, screenshot_dir):
    """Open SCENE (default: the teapot in pen-and-ink) in a window.

    \b
    Mouse: left drag orbits the camera, right drag moves r, middle drag orbits the light, wheel zooms.
    Keys: b basic, t toon, p pencil hatching, o generated hatching, i comic stipple, u bricks,
          w wireframe, f textured, m seed/array mode, l vertex/fragment lighting,
          s screenshot (path on stdout), h help, Esc quit.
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
