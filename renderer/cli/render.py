"""``hatchrender render``: render a scene (or the default teapot) to a PNG; flags override the scene."""
from __future__ import annotations

import sys
from pathlib import Path

import click

from hatchgen.errors import InputError
from renderer.cli.helpers import parse_size, scene_inputs, write_png
from hatchgen.names import HANDDRAWN_PRESETS, STYLES
from renderer.meshes.formats import BUILTIN_MESHES
from renderer.scene import MODES, SHADERS
from renderer.scene.sections import AA_METHODS, LIGHTING

__all__ = ["render"]


@click.command("render")
@click.argument("scene_file", required=False, type=click.Path(dir_okay=False))
@click.option("--mesh", help=f"{' | '.join(BUILTIN_MESHES)} | a mesh file path")
@click.option("--shader", type=click.Choice(list(SHADERS)))
@click.option("--atlas", help=f"{' | '.join(STYLES + HANDDRAWN_PRESETS)} | an atlas .json")
@click.option("--mode", type=click.Choice(list(MODES)))
@click.option("--size", help="WxH, e.g. 1024x1024")
@click.option("--samples", type=int, help="MSAA samples (0 = off)")
@click.option("--aa", type=click.Choice(list(AA_METHODS)), help="anti-aliasing (auto: edge for penink and toon)")
@click.option("--lighting", type=click.Choice(list(LIGHTING)))
@click.option("--theta", type=float, help="camera polar angle (rad)")
@click.option("--phi", type=float, help="camera azimuth (rad)")
@click.option("--r", "radius", type=float, help="camera distance")
@click.option("--light-theta", type=float)
@click.option("--light-phi", type=float)
@click.option("--no-highlights", is_flag=True)
@click.option("--no-silhouettes", is_flag=True)
@click.option("--out", required=True, type=click.Path(dir_okay=False), help="output PNG")
def render(scene_file, mesh, shader, atlas, mode, size, samples, aa, lighting, theta, phi, radius, light_theta,
           light_phi, no_highlights, no_silhouettes, out):
    """Render SCENE_FILE (TOML; default: the teapot in pen-and-ink array mode) to --out.

    \b
    Examples:
      hatchrender render --shader toon --size 512x512 --out out/toon.png
      hatchrender render assets/scenes/teapot_penink.toml --mode seed --out out/seed.png
    """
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
