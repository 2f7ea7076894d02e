"""``hatchrender uv``: write a mesh with its seamless atlas coordinates, for an engine's own material."""
from __future__ import annotations

import click

from hatchgen.cli.conventions import EXIT_REPORTED, Command
from hatchgen.errors import InputError
from renderer.meshes.formats import SUFFIX

__all__ = ["uv", "seamless_model_bytes", "UV_SUFFIXES"]

UV_SUFFIXES = (SUFFIX.glb, SUFFIX.obj, SUFFIX.ply)


def seamless_model_bytes(mesh, *, density: float, suffix: str) -> bytes:
    """The mesh with its seamless uv (:func:`renderer.meshes.seamless.seamless_mesh`) as a GLB, OBJ or PLY file.

    Positions as the renderer draws them (centred, scaled to a unit bounding sphere), the mesh's normals,
    uv in atlas tiles (the atlas repeats), the vertices split where the coordinates step by whole tiles.

    Examples
    --------
    >>> from renderer.meshes import sphere
    >>> data = seamless_model_bytes(sphere(16), density=2.0, suffix=".obj")
    >>> text = data.decode()
    >>> text.count("\\nvt ") > 0, text.count("\\nf ") == sphere(16).n_faces
    (True, True)
    """
    import trimesh

    from renderer.meshes.seamless import seamless_mesh

    if suffix not in UV_SUFFIXES:
        raise InputError(f"--out: {suffix!r} is not a model file type (allowed: {', '.join(UV_SUFFIXES)})")
    out = seamless_mesh(mesh, density=density)
    model = trimesh.Trimesh(vertices=out.positions, faces=out.faces, vertex_normals=out.normals,
                            visual=trimesh.visual.TextureVisuals(uv=out.uv), process=False)
    if suffix == SUFFIX.obj:     # uv and normals, no material file beside it
        data = trimesh.exchange.obj.export_obj(model, include_normals=True, include_texture=True,
                                               write_texture=False, mtl_name=None)
    else:
        data = model.export(file_type=suffix[1:])
    return data.encode() if isinstance(data, str) else data


@click.command("uv", cls=Command, epilog=f"""\b
Examples:
  hatchrender uv scan.ply --out scan_uv.glb
  hatchrender uv teapot --density 3 --out teapot_uv.obj

\b
The model keeps its faces, normals and part order; its positions are the renderer's (centred,
scaled to a unit bounding sphere) and its uv the seamless coordinates in atlas tiles, so an
engine material that samples the atlas by uv (hatchgen export three / blender) hatches it as
hatchrender's default does.
{EXIT_REPORTED}""")
@click.argument("mesh_source", metavar="MESH")
@click.option("--out", "out_file", required=True, help="The model file to write: .glb, .obj or .ply.")
@click.option("--density", type=float, default=2.0, show_default=True,
              help="Atlas tiles per unit length ([style].stroke_density).")
def uv(mesh_source, out_file, density):
    """Write MESH (a built-in name or a mesh file) with its seamless atlas coordinates.

    The coordinates are the default mapping's (renderer.meshes.seamless: two stripe patterns, continuous
    over the surface), computed once per mesh and density and cached.
    """
    import math
    from pathlib import Path

    from hatchgen.io.atomic import atomic_write_bytes, check_output_file
    from renderer.meshes import load_mesh

    if not (math.isfinite(density) and 1e-3 <= density <= 1e4):
        raise InputError(f"--density: {density!r} is out of range (allowed: 0.001 to 10000 tiles per unit)")
    source = Path(mesh_source)
    path = check_output_file(out_file, what="--out", suffixes=UV_SUFFIXES, inputs=[source] if source.exists() else [])
    mesh = load_mesh(mesh_source, label="MESH")
    atomic_write_bytes(path, seamless_model_bytes(mesh, density=density, suffix=path.suffix.lower()))
    click.echo(f"hatchrender: wrote {path} ({mesh.n_faces} faces, seamless uv at {density:g} tiles per unit)",
               err=True)
