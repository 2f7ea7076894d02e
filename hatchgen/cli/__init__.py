"""``hatchgen`` command line: subcommands are imported only when used (fast start-up)."""
from __future__ import annotations

import importlib

import click

from hatchgen.errors import run_cli

# name -> (module, attribute, one-line help)
COMMANDS = {
    "ramp": ("hatchgen.cli.ramp", "ramp", "Write a 1D toon ramp (diffuse, specular or edge) as PNG + JSON."),
    "atlas": ("hatchgen.cli.atlas", "atlas", "Generate a tone atlas (crosshatch, stipple, bricks)."),
    "measure": ("hatchgen.cli.measure", "measure", "Measure an atlas's tones; exit 3 when not monotone."),
    "import": ("hatchgen.cli.import_", "import_", "Import a hand-drawn tone set as an atlas."),
    "export": ("hatchgen.cli.export", "export", "Export an atlas for three.js or Blender, with a material that uses it."),
    "bench": ("hatchgen.cli.bench", "bench", "Benchmark atlas generation: accuracy versus time."),
}


def nonempty_path(ctx, param, value):
    """click callback: refuse an empty or blank path (``Path("")`` would silently mean the current directory)."""
    if value is not None and not str(value).strip():
        raise click.BadParameter(f"{value!r} is empty (allowed: a path)", ctx=ctx, param=param)
    return value


def main_module(group, prog: str) -> None:
    """``python -m hatchgen`` / ``python -m renderer``: run ``group`` as ``prog`` and exit with its code."""
    raise SystemExit(run_cli(group, prog))


class LazyGroup(click.Group):
    """A click group whose subcommands live in their own modules, imported on demand."""

    def __init__(self, *args, commands_map=None, **kwargs):
        super().__init__(*args, **kwargs)
        self._lazy = dict(commands_map or {})

    def list_commands(self, ctx):
        return sorted(set(super().list_commands(ctx)) | set(self._lazy))

    def get_command(self, ctx, name):
        if name in self._lazy:
            mod, attr, _ = self._lazy[name]
            try:
                return getattr(importlib.import_module(mod), attr)
            except ModuleNotFoundError as exc:
                if exc.name == mod:
                    return None
                raise
        return super().get_command(ctx, name)

    def format_commands(self, ctx, formatter):
        rows = [(n, self._lazy[n][2]) for n in sorted(self._lazy)]
        with formatter.section("Commands"):
            formatter.write_dl(rows)


GROUP_EPILOG = """\b
stdout: the path of each result written, one per line (--json: one JSON document);
messages, tables and progress go to stderr. Add --debug to any command to see a
traceback instead of a one-line error.
\b
Exit codes: 0 success, 2 bad input (one line on stderr, nothing written),
3 a measurement outside its bound."""


@click.group(cls=LazyGroup, commands_map=COMMANDS, context_settings={"help_option_names": ["-h", "--help"]},
             epilog=GROUP_EPILOG)
@click.version_option(package_name="hatchgen", prog_name="hatchgen", help="Show the version and exit.")
def cli():
    """Procedural toon ramps and pen-and-ink tone atlases.

    \b
    Examples:
      hatchgen atlas --style crosshatch --size 512 --out out/atlases
      hatchgen measure out/atlases/crosshatch.json
      hatchgen ramp --kind diffuse --bands 3 --out out/ramps
      hatchgen COMMAND --help
    """


def main(argv=None) -> int:
    return run_cli(cli, "hatchgen", argv)


if __name__ == "__main__":
    raise SystemExit(main())
