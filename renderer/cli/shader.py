"""``hatchrender shader``: print the composed GLSL (vertex or fragment stage) a scene is drawn with."""
from __future__ import annotations

import click

from hatchgen.cli.conventions import EXIT_REPORTED, Command, NamedChoice
from hatchgen.errors import InputError
from renderer.cli.helpers import SCENE_HELP, scene_argument

__all__ = ["shader", "scene_stage_source"]

STAGE_NAMES = ("vertex", "fragment")


def scene_stage_source(scene, stage: str, *, part: str | None = None) -> str:
    """The composed (not compiled) GLSL of ``stage`` for the program that draws ``scene``.

    The same composition the renderer compiles: :func:`renderer.gpu.programs.scene_program_features`
    (the scene's effects plus the atlas's tone count in array mode) and
    :func:`renderer.gpu.shaderlib.compose`. With ``part`` it is the program of that mesh part.

    Examples
    --------
    >>> from renderer.scene import parse_scene
    >>> src = scene_stage_source(parse_scene({"style": {"shader": "toon"}}), "fragment")
    >>> src.splitlines()[0], "#define SHADER_TOON 1" in src, "#include" in src
    ('#version 330 core', True, False)
    """
    from renderer.gpu.programs import program_sources, scene_program_features

    if stage not in STAGE_NAMES:
        raise InputError(f"--stage: {stage!r} is not a stage (allowed: {', '.join(STAGE_NAMES)})")
    if part is not None:
        names = [p.name for p in scene.parts]
        if part not in names:
            raise InputError(f"--part: {part!r} is not a part of the scene (allowed: {', '.join(names) or 'none'})")
        scene = scene.part(part)

    def tones():
        from hatchgen.presets import load_atlas

        st = scene.style
        return load_atlas(st.atlas, size=st.atlas_size, tones=st.tones, mips=st.mips, seed=st.atlas_seed).tones

    fragment = scene.style.shader
    features, values = scene_program_features(scene, fragment, tones=tones)
    vertex_source, fragment_source = program_sources(fragment, features, values)
    return vertex_source if stage == "vertex" else fragment_source


@click.command("shader", cls=Command, epilog=f"""\b
Examples:
  hatchrender shader sphere_tone --stage fragment
  hatchrender shader teapot_penink --stage vertex > mesh.vert

\b
{SCENE_HELP}
Writes no file: the GLSL source goes to stdout.
{EXIT_REPORTED}""")
@scene_argument
@click.option("--stage", type=NamedChoice(STAGE_NAMES, what="a shader stage"), default="fragment",
              help="Which stage to print.")
@click.option("--part", show_default="the scene's own program", help="A mesh part of the scene ([parts.<name>]).")
def shader(scene_file, stage, part):
    """Print the composed GLSL of SCENE's program (default scene: the pen-and-ink teapot).

    Only the effects the scene calls for are in the source (one #define per effect, the chunks
    already included); the `// files:` line maps #line file numbers to shaders/ files. For porting
    the shading to another engine; the outline and paper passes are separate programs, not printed.
    """
    from renderer.scene import load_scene

    click.echo(scene_stage_source(load_scene(scene_file), stage, part=part), nl=False)
