"""``hatchrender`` command line: subcommands are imported only when used."""
from __future__ import annotations

import click

from hatchgen.cli import GROUP_EPILOG, LazyGroup
from hatchgen.errors import run_cli

COMMANDS = {
    "render": ("renderer.cli.render", "render", "Render a scene (or the teapot) to a PNG."),
    "scenes": ("renderer.cli.scenes", "scenes", "List the shipped scenes (render them by name)."),
    "compare": ("renderer.cli.compare", "compare", "Render one scene with several atlases into a contact sheet + metrics."),
    "tone-curve": ("renderer.cli.tone_curve", "tone_curve", "Measure rendered tone against lighting; exit 3 when not monotone."),
    "turntable": ("renderer.cli.turntable", "turntable", "Render a turntable animation (GIF/MP4) and its flicker."),
    "bench": ("renderer.cli.bench", "bench", "Benchmark rendering: accuracy versus time, Pareto table and plot."),
    "shader": ("renderer.cli.shader", "shader", "Print the composed GLSL (vertex or fragment) of a scene's program."),
    "view": ("renderer.cli.view", "view", "Open the interactive viewer (seed's mouse and keys)."),
    "schema": ("renderer.cli.schema", "schema", "Print the JSON Schema of a scene file (or the table of scene keys)."),
    "uv": ("renderer.cli.uv", "uv", "Write a mesh with its seamless atlas coordinates (GLB/OBJ/PLY) for an engine."),
}


@click.group(cls=LazyGroup, commands_map=COMMANDS, context_settings={"help_option_names": ["-h", "--help"]},
             epilog=GROUP_EPILOG)
@click.version_option(package_name="hatchgen", prog_name="hatchrender", help="Show the version and exit.")
def cli():
    """Draw meshes with hatchgen's ramps and atlases (moderngl, headless EGL or a window).

    \b
    Examples:
      hatchrender render --shader penink --atlas crosshatch --out out/teapot.png
      hatchrender scenes
      hatchrender render multi_atlas_teapot --size 512x512 --out out/a.png
      hatchrender COMMAND --help
    """


def main(argv=None) -> int:
    return run_cli(cli, "hatchrender", argv)


if __name__ == "__main__":
    raise SystemExit(main())
