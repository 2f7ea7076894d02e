"""``hatchrender render``: render a scene (or the default teapot) to a PNG; flags override the scene."""
from __future__ import annotations

import sys
from pathlib import Path

import click

from hatchgen.cli.conventions import EXIT_WRITTEN, Command, NamedChoice, name_completer
from hatchgen.errors import InputError
from renderer.cli.helpers import SCENE_HELP, parse_size, scene_argument, scene_inputs, write_png
from renderer.scene.sections import AA_METHODS, ATLAS_PRESETS, BUILTIN_MESHES, LIGHTING, MODES, SHADERS

__all__ = ["render"]


ATLAS_HELP = "A preset (" + ", ".join(ATLAS_PRESETS) + ") or an atlas .json."
MESH_HELP = "A built-in mesh (" + ", ".join(BUILTIN_MESHES) + ") or a mesh file (OBJ, PLY, STL, GLB/glTF, OFF)."


@click.command("render", cls=Command, epilog=f"""\b
Examples:
  hatchrender render --shader toon --size 512x512 --out out/toon.png
  hatchrender render multi_atlas_teapot --size 512x512 --out out/multi.png
  hatchrender render my_scene.toml --mode seed --out out/seed.png

\b
{SCENE_HELP} Without SCENE: the teapot in pen-and-ink array mode.
Flags override the scene. Prints the PNG's path on stdout, notes on stderr.
{EXIT_WRITTEN}""")
@scene_argument
@click.option("--mesh", show_default="the scene's", help=MESH_HELP, shell_complete=name_completer(lambda: BUILTIN_MESHES))
@click.option("--shader", type=NamedChoice(SHADERS, what="a shader"), show_default="the scene's", help="Shading model.")
@click.option("--atlas", show_default="the scene's", help=ATLAS_HELP,
              shell_complete=name_completer(lambda: ATLAS_PRESETS))
@click.option("--mode", type=NamedChoice(MODES, what="a pen-and-ink mode"), show_default="the scene's",
              help="Pen-and-ink mode: seed (the seed's strip lookup), array (texture array, hatchgen's mips) or "
                   "threshold (one threshold texture).")
@click.option("--size", metavar="WxH", show_default="the scene's", help="Frame size, e.g. 1024x1024.")
@click.option("--samples", type=int, show_default="the scene's", help="MSAA samples (0 = off).")
@click.option("--aa", type=NamedChoice(AA_METHODS, what="an anti-aliasing method"), show_default="the scene's",
              help="Anti-aliasing (auto: edge for penink and toon).")
@click.option("--lighting", type=NamedChoice(LIGHTING, what="a lighting mode"), show_default="the scene's",
              help="Per-vertex (the seed's) or per-fragment lighting.")
@click.option("--theta", type=float, show_default="the scene's", help="Camera polar angle (rad).")
@click.option("--phi", type=float, show_default="the scene's", help="Camera azimuth (rad).")
@click.option("--r", "radius", type=float, show_default="the scene's", help="Camera distance.")
@click.option("--light-theta", type=float, show_default="the scene's", help="Light polar angle (rad).")
@click.option("--light-phi", type=float, show_default="the scene's", help="Light azimuth (rad).")
@click.option("--no-highlights", is_flag=True, help="Turn specular highlights off.")
@click.option("--no-silhouettes", is_flag=True, help="Turn silhouettes/outlines off.")
@click.option("--out", required=True, type=click.Path(dir_okay=False), help="Output file: a .png (its folder must exist).")
def render(scene_file, mesh, shader, atlas, mode, size, samples, aa, lighting, theta, phi, radius, light_theta,
           light_phi, no_highlights, no_silhouettes, out):
    """Render SCENE (a .toml file or a shipped scene's name) to the PNG --out."""
    from renderer.scene import load_scene

    overrides = {}
    for key, value in (("mesh.source", mesh), ("style.shader", shader), ("style.atlas", atlas),
                       ("style.mode", mode), ("output.samples", samples), ("output.aa", aa),
                       ("style.lighting", lighting),
                       ("camera.theta", theta), ("camera.phi", phi), ("camera.r", radius),
                       ("light.theta", light_theta), ("light.phi", light_phi)):
        if value is not None:
            overrides[key] = value
    if size is not None:
        overrides["output.size"] = parse_size(size)
    if no_highlights:
        overrides["style.highlights"] = False
    if no_silhouettes:
        overrides["style.silhouettes"] = False
    # CLI paths are relative to the working directory, not to the scene file
    for key in ("mesh.source", "style.atlas"):
        value = overrides.get(key)
        if value is not None and (value.endswith(".json") or "/" in value or Path(value).suffix):
            overrides[key] = str(Path(value).resolve())
    from hatchgen.io.atomic import check_output_file

    out_path = check_output_file(out, what="--out", suffixes=(".png",), inputs=[scene_file])
    scene = load_scene(scene_file, overrides=overrides)
    check_output_file(out_path, what="--out", suffixes=(".png",), inputs=scene_inputs(scene))

    from renderer.gpu.pipeline import Renderer

    with Renderer() as renderer:
        image = renderer.render(scene)
        for note in renderer.notes:
            print(f"hatchrender: {note}", file=sys.stderr)
        write_png(out_path, image)
    print(f"hatchrender: wrote {out_path} ({image.shape[1]}x{image.shape[0]})", file=sys.stderr)
    click.echo(str(out_path))
