"""What several ``hatchrender`` commands share: the SCENE argument (a file or a shipped scene's name)."""
from __future__ import annotations

import click

from hatchgen.cli.conventions import name_completer

__all__ = ["scene_argument", "shipped_scene_names", "SCENE_HELP"]

SCENE_HELP = """SCENE is a .toml scene file or the name of a shipped scene (`hatchrender scenes`
lists them)."""


def shipped_scene_names() -> list:
    """Names of the shipped scenes (:func:`renderer.resources.scene_names`)."""
    from renderer.resources import scene_names

    return scene_names()


def scene_argument(func):
    """The optional ``[SCENE]`` argument; completion offers the shipped scenes' names and files."""
    return click.argument("scene_file", required=False, metavar="[SCENE]", type=click.Path(dir_okay=False),
                          shell_complete=name_completer(shipped_scene_names))(func)
