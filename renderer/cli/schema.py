"""``hatchrender schema``: the JSON Schema of a scene file (or the README's table of scene keys)."""
from __future__ import annotations

import json

import click

from hatchgen.cli.conventions import EXIT_REPORTED, Command

__all__ = ["schema", "schema_text"]


def schema_text() -> str:
    """The JSON Schema as ``hatchrender schema`` prints it (sorted keys off, 2-space indent, final newline)."""
    from renderer.scene.describe import json_schema

    return json.dumps(json_schema(), indent=2, ensure_ascii=False) + "\n"


@click.command(
    "schema",
    cls=Command,
    epilog=f"""\b
Examples:
  hatchrender schema > scene.schema.json        # for Taplo / VS Code "Even Better TOML"
  hatchrender schema --markdown                 # the README's table of scene keys

\b
Every key's type, default, range and help come from the declared schema
(renderer/scene/sections.py); assets/scene.schema.json is a committed copy.
Writes no file: the schema (or table) goes to stdout.
{EXIT_REPORTED}""",
)
@click.option("--markdown", is_flag=True, help="Print the table of scene keys (Markdown) instead.")
def schema(markdown):
    """Print the JSON Schema (draft 2020-12) of a hatchrender scene file on stdout."""
    if markdown:
        from renderer.scene.describe import markdown_table

        click.echo(markdown_table(), nl=False)
    else:
        click.echo(schema_text(), nl=False)
