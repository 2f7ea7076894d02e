"""load_mesh: a built-in name or a mesh file (through trimesh) -> a clean :class:`Mesh`.

Files: OBJ, PLY, STL, GLB/glTF, OFF. trimesh is used with ``process=False``
(it would otherwise merge vertices and silently drop NaN rows); validation
and cleanup are ours (:func:`renderer.meshes.mesh.build_mesh`). Any failure
is an :class:`~hatchgen.errors.InputError` naming the file and the problem.

Limits: files up to ``MAX_FILE_BYTES`` (512 MiB) and ``MAX_FACES`` (20 M)
triangles after loading.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from hatchgen.errors import InputError
from renderer.meshes.formats import BUILTIN_MESHES, MESH, MESH_SUFFIXES, SUFFIX
from renderer.meshes.mesh import build_mesh

__all__ = ["load_mesh", "BUILTIN", "MESH_EXTENSIONS", "MAX_FILE_BYTES", "MAX_FACES"]

BUILTIN = BUILTIN_MESHES          # declared in renderer.meshes.formats
MESH_EXTENSIONS = MESH_SUFFIXES
MAX_FILE_BYTES = 512 * 2**20
MAX_FACES = 20_000_000


def load_mesh(source, *, base_dir=None, tessellation=16, label="[mesh].source", crease_angle=None, normals="file"):
    """Return the mesh ``source``: "teapot", "sphere", "torus" or a file path.

    Parameters
    ----------
    source : str or Path
        Built-in name or a path; a relative path is resolved against ``base_dir``
        (the scene file's folder) when given.
    base_dir : str or Path, optional
    tessellation : int
        Quads per patch side for the teapot; segments for sphere and torus are ``4 * tessellation``.
    label : str
        How the input is named in error messages.
    crease_angle : float, optional
        Degrees: where a file brings no normals, faces meeting at more than this keep their own normals
        (default :data:`renderer.meshes.normals.CREASE_ANGLE`); normals a file brings are used as they are.
    normals : {"file", "computed"}
        ``"computed"`` ignores the normals a file brings (for files whose normals smooth their creases away).

    Examples
    --------
    >>> m = load_mesh("teapot", tessellation=4)
    >>> m.faces.shape[1], m.notes[0].startswith("teapot:")
    (3, True)
    >>> load_mesh("cube.xyz")
    Traceback (most recent call last):
    ...
    hatchgen.errors.InputError: [mesh].source: 'cube.xyz' has an unknown extension '.xyz' (allowed: teapot, sphere, torus, or a .obj, .ply, .stl, .glb, .gltf, .off file)
    """
    allowed = f"{', '.join(BUILTIN)}, or a {', '.join(MESH_EXTENSIONS)} file"
    name = str(source)
    if name == MESH.teapot:
        from renderer.meshes.teapot import teapot

        return teapot(tessellation)
    if name in (MESH.sphere, MESH.torus):
        from renderer.meshes import primitives

        segments = min(max(4 * int(tessellation), 8), 4096)
        return getattr(primitives, name)(segments=segments)
    path = Path(name).expanduser()
    if not path.is_absolute() and base_dir is not None:
        path = Path(base_dir) / path
    extension = path.suffix.lower()
    if extension not in MESH_EXTENSIONS:
        raise InputError(f"{label}: {name!r} has an unknown extension {extension or '(none)'!r} (allowed: {allowed})")
    if not path.is_file():
        raise InputError(f"{label}: {str(path)!r} does not exist or is not a file (allowed: {allowed})")
    try:
        size = path.stat().st_size
        with open(path, "rb"):
            pass
    except OSError as exc:
        raise InputError(f"{label}: {str(path)!r} cannot be read ({exc.strerror or exc})") from None
    if size == 0:
        raise InputError(f"{label}: {str(path)!r} is empty (allowed: a mesh file with faces)")
    if size > MAX_FILE_BYTES:
        raise InputError(f"{label}: {str(path)!r} is {size / 2**20:.0f} MiB (allowed: up to {MAX_FILE_BYTES // 2**20} MiB)")
    return _load_file(path, label, crease_angle, normals == "computed")


def _check_obj_texcoords(path: Path, where: str) -> None:
    """Faces of an OBJ that reference texture coordinates past the ``vt`` list are bad input (trimesh
    silently drops the uv); the same rule as for vertex indices."""
    import re

    data = path.read_bytes()
    faces = b"\n".join(re.findall(rb"(?m)^f[ \t]+([^\r\n]*)", data))
    refs = re.findall(rb"\d+/(-?\d+)", faces)
    if not refs:
        return
    count = len(re.findall(rb"(?m)^vt[ \t]", data))
    idx = np.array(refs).astype(np.int64)
    bad = idx[(idx == 0) | (idx > count) | (idx < -count)]
    if bad.size:
        allowed = f"1..{count} or -{count}..-1" if count else "no texture indices: the file has no vt lines"
        raise InputError(f"{where}: a face references texture coordinate {int(bad[0])} of {count} (allowed: {allowed})")


def _load_file(path, label, crease_angle=None, ignore_normals=False):
    import trimesh

    where = f"{label}: {str(path)!r}"
    if path.suffix.lower() == SUFFIX.obj:
        _check_obj_texcoords(path, where)
    try:
        loaded = trimesh.load(str(path), process=False)
    except ImportError:
        # trimesh falls back to charset detection (an optional package) for text it cannot decode:
        # for a mesh file that means binary garbage or a truncated binary file
        raise InputError(f"{where} cannot be parsed as a mesh (neither valid binary nor UTF-8 text "
                         f"{path.suffix.lstrip('.').upper()} data: truncated or corrupt?)") from None
    except Exception as exc:  # trimesh raises many kinds on bad data; none may escape as a traceback
        detail = " ".join(str(exc).split())[:200] or exc.__class__.__name__
        raise InputError(f"{where} cannot be parsed as a mesh ({exc.__class__.__name__}: {detail})") from None
    parts = _triangle_meshes(loaded)
    if not parts:
        raise InputError(f"{where} has no triangle faces (allowed: a mesh file with faces; truncated or not a mesh?)")
    n_faces = sum(len(p.faces) for _, p in parts)
    if n_faces > MAX_FACES:
        raise InputError(f"{where} has {n_faces} faces (allowed: up to {MAX_FACES})")

    positions, faces, normals, uvs, groups = [], [], [], [], {}
    offset = face_offset = 0
    for part_name, part in parts:
        vertices = np.asarray(part.vertices, dtype=np.float64)
        part_faces = np.asarray(part.faces)
        if part_faces.size and (part_faces.min() < 0 or part_faces.max() >= len(vertices)):
            raise InputError(
                f"{where}: a face indexes vertex {int(part_faces.max())} of {len(vertices)} (allowed: 0..{len(vertices) - 1})"
            )
        positions.append(vertices)
        faces.append(part_faces.astype(np.int64) + offset)
        normals.append(_file_normals(part))
        uvs.append(_file_uv(part))
        key = part_name if part_name not in groups else f"{part_name}.{len(groups)}"
        groups[key] = np.arange(face_offset, face_offset + len(part_faces))
        offset += len(vertices)
        face_offset += len(part_faces)

    normal_data = None
    ignored = ignore_normals and any(n is not None for n in normals)
    if ignored:
        normals = [None] * len(normals)
    if any(n is not None for n in normals):
        normal_data = np.concatenate([np.full((len(p), 3), np.nan) if n is None else n for p, n in zip(positions, normals)])
    uv_data = None
    if all(u is not None for u in uvs):
        uv_data = np.concatenate(uvs)
    elif any(u is not None for u in uvs):
        uv_data = None  # mixed: box-project everything so the density is uniform
    mesh = build_mesh(
        np.concatenate(positions), np.concatenate(faces), normals=normal_data, uv=uv_data, groups=groups, name=path.name,
        crease_angle=crease_angle,
    )
    if ignored:
        mesh.notes.insert(0, f"{path.name}: ignored the file's normals ([mesh].normals = \"computed\")")
    if len(parts) > 1:
        mesh.notes.insert(0, f"{path.name}: concatenated {len(parts)} geometries as groups {', '.join(groups)}")
    return mesh


def _triangle_meshes(loaded):
    """``[(name, trimesh.Trimesh)]`` with faces, transforms applied."""
    import trimesh

    if isinstance(loaded, trimesh.Trimesh):
        return [(loaded.metadata.get("name") or "mesh", loaded)] if len(loaded.faces) else []
    if isinstance(loaded, trimesh.Scene):
        out = []
        try:
            dumped = loaded.dump(concatenate=False)
        except Exception:
            dumped = list(loaded.geometry.values())
        for geometry in dumped:
            if isinstance(geometry, trimesh.Trimesh) and len(geometry.faces):
                name = geometry.metadata.get("name") or geometry.metadata.get("node") or f"part{len(out)}"
                out.append((str(name), geometry))
        return out
    return []


def _file_normals(part):
    """The file's per-vertex normals, or None (trimesh would compute them on access)."""
    cached = part._cache.cache.get("vertex_normals") if hasattr(part, "_cache") else None
    if cached is None:
        return None
    cached = np.asarray(cached, dtype=np.float64)
    return cached if cached.shape == part.vertices.shape else None


def _file_uv(part):
    uv = getattr(getattr(part, "visual", None), "uv", None)
    if uv is None:
        return None
    uv = np.asarray(uv, dtype=np.float64)
    return uv if uv.shape == (len(part.vertices), 2) else None
