"""Mesh parts for multi-part drawing: validate [parts.<group>] names, order faces so each group is contiguous.

Plain numpy (no GL): the pipeline uploads the ordered faces as one index
buffer and draws each part as a range of it, with its own program and
texture bindings.
"""
from __future__ import annotations

import numpy as np

from hatchgen.errors import InputError

__all__ = ["part_ranges"]


def part_ranges(groups: dict, n_faces: int, names, *, mesh_name: str = "mesh") -> tuple:
    """``(face order, [(group or None, first index, index count)])`` for drawing groups as index ranges.

    Groups come in the mesh's order; faces in no group (or repeated in a later
    group) form a last range named ``None``. A name in ``names`` that is not a
    group raises :class:`InputError` listing the mesh's groups.

    Examples
    --------
    >>> groups = {"body": np.array([0, 2]), "lid": np.array([1])}
    >>> order, ranges = part_ranges(groups, 4, ["lid"])
    >>> order.tolist(), ranges
    ([0, 2, 1, 3], [('body', 0, 6), ('lid', 6, 3), (None, 9, 3)])
    >>> part_ranges(groups, 4, ["spout"], mesh_name="teapot")
    Traceback (most recent call last):
    ...
    hatchgen.errors.InputError: [parts.spout]: 'spout' is not a part of teapot (allowed: body, lid)
    """
    for name in names:
        if name not in groups:
            raise InputError(f"[parts.{name}]: {name!r} is not a part of {mesh_name} (allowed: {', '.join(groups)})")
    taken = np.zeros(n_faces, bool)
    order, ranges, first = [], [], 0
    for name, faces in groups.items():
        faces = np.asarray(faces, np.int64)
        faces = faces[~taken[faces]]
        faces = faces[np.unique(faces, return_index=True)[1]] if len(faces) else faces
        if not len(faces):
            continue
        taken[faces] = True
        order.append(faces)
        ranges.append((name, first, 3 * len(faces)))
        first += 3 * len(faces)
    rest = np.flatnonzero(~taken)
    if len(rest):
        order.append(rest)
        ranges.append((None, first, 3 * len(rest)))
    return np.concatenate(order) if order else np.zeros(0, np.int64), ranges
