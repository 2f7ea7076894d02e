"""``hatchrender scenes``: the shipped scenes, by name, with the first line of each one's comment."""
from __future__ import annotations

import click

from hatchgen.cli.conventions import EXIT_REPORTED, Command

__all__ = ["scenes", "format_scenes"]


def format_scenes(rows) -> str:
    """``(name, summary)`` rows as aligned lines, one scene a line.

    Examples
    --------
    >>> print(format_scenes([("a", "first"), ("bcd", "second")]))
    a    first
    bcd  second
    """
    rows = list(rows)
    width = max((len(name) for name, _ in rows), default=0)
    return "\n".join(f"{name:<{width}}  {summary}".rstrip() for name, summary in rows)


@click.command("scenes", cls=Command, epilog=f"""\\b
Examples:
  hatchrender scenes
  hatchrender scenes --names | xargs -I{{}} hatchrender render {{}} --size 256x256 --out out/{{}}.png
  hatchrender render multi_atlas_teapot --out out/multi.png

\\b
Writes no file: the list goes to stdout, one scene a line.
{EXIT_REPORTED}""")
@click.option("--names", "names_only", is_flag=True, help="Print only the names, one a line.")
def scenes(names_only):
    """List the scenes shipped with hatchrender: each NAME works wherever a SCENE file does
    (`hatchrender render NAME`, `turntable NAME`, `compare NAME`, `tone-curve NAME`, `view NAME`)."""
    from renderer.resources import scene_names, scene_summary

    names = scene_names()
    if names_only:
        click.echo("\n".join(names))
    else:
        click.echo(format_scenes((name, scene_summary(name)) for name in names))
