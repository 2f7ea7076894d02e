"""The Newell teapot: 32 bicubic Bézier patches tessellated with analytic normals.

Data: ``assets/meshes/teapot.bpt`` (first line the patch count; each patch
"3 3" then 16 control points ``x y z``, row by row; Z up). Patch ``k`` of the
standard 32-patch data, checked against the geometry (tests/test_teapot.py):

======  ========  ===========================================================
group   patches   geometry (Z up, original units)
======  ========  ===========================================================
body    0-3       rim: the lip, z 2.4..2.53, radius 1.4..1.5
body    4-11      body: z 0.15..2.4, radius up to 2
handle  12-15     x in [-3, -1.5]
spout   16-19     x in [1.7, 3.52]
lid     20-27     knob (20-23, collapsed to a point at the top, z = 3.15) and lid (24-27)
body    28-31     bottom, z 0..0.15, collapsed to a point at the centre
======  ========  ===========================================================

Each patch gets its own ``(t+1) x (t+1)`` vertices with uv = the patch
parameters in [0, 1]² (no welding: uv is patch-local). Normals are
``du x dv`` from the Bernstein derivatives, so they agree across seams. Where
an edge collapses to a point (knob top, bottom centre) ``du x dv`` vanishes;
there the normal is evaluated a parameter step of 1e-6 into the patch (the
limit normal, to ~1e-6 rad). Orientation is decided per patch by a ray
parity test on a coarse tessellation (a ray leaving along an outward normal
crosses the surface an even number of times), so every normal points out.
The result is rotated to Y up, ``(x, y, z) -> (x, z, -y)``, and scaled to
the unit bounding sphere.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

from hatchgen.errors import InputError
from renderer.meshes.mesh import Mesh, normalize_to_unit_sphere, orient_faces, safe_normalize
from renderer.meshes.primitives import grid_faces
from renderer.resources import mesh_path

__all__ = ["teapot", "read_bpt", "TEAPOT_PATH", "TEAPOT_GROUPS", "bezier_patch"]

TEAPOT_PATH = mesh_path("teapot.bpt")
TEAPOT_GROUPS = {
    "body": np.r_[0:12, 28:32],
    "handle": np.arange(12, 16),
    "spout": np.arange(16, 20),
    "lid": np.arange(20, 28),
}
_Z_UP_TO_Y_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
_NUDGE = 1e-6


def read_bpt(path=TEAPOT_PATH):
    """Parse a ``.bpt`` file into control points ``(P, 16, 3)`` float64.

    Examples
    --------
    >>> read_bpt().shape
    (32, 16, 3)
    """
    return _read_bpt_cached(str(path)).copy()


@lru_cache(maxsize=4)
def _read_bpt_cached(path):
    try:
        text = Path(path).read_text(encoding="ascii")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read the patch file ({exc.__class__.__name__}: {exc})") from None
    lines = [line.split() for line in text.splitlines()]
    lines = [(number, words) for number, words in enumerate(lines, 1) if words]
    if not lines or len(lines[0][1]) != 1 or not lines[0][1][0].isdigit() or int(lines[0][1][0]) < 1:
        got = " ".join(lines[0][1]) if lines else "an empty file"
        raise InputError(f"{path}: line 1: {got!r} is not a patch count (allowed: a positive integer)")
    count = int(lines[0][1][0])
    if len(lines) != 1 + 17 * count:
        raise InputError(
            f"{path}: {len(lines) - 1} data lines for {count} patches (allowed: exactly {17 * count}: "
            f"'3 3' then 16 points per patch)"
        )
    control = np.empty((count, 16, 3))
    for patch in range(count):
        number, words = lines[1 + 17 * patch]
        if words != ["3", "3"]:
            raise InputError(f"{path}: line {number}: {' '.join(words)!r} (allowed: '3 3', a bicubic patch)")
        for k in range(16):
            number, words = lines[2 + 17 * patch + k]
            try:
                point = [float(w) for w in words]
            except ValueError:
                point = []
            if len(point) != 3 or not np.isfinite(point).all():
                raise InputError(f"{path}: line {number}: {' '.join(words)!r} (allowed: three finite numbers x y z)")
            control[patch, k] = point
    return control


def _bernstein(t):
    t = np.asarray(t, dtype=np.float64)[:, None]
    s = 1.0 - t
    basis = np.hstack([s**3, 3 * s * s * t, 3 * s * t * t, t**3])
    deriv = np.hstack([-3 * s * s, 3 * s * s - 6 * s * t, 6 * s * t - 3 * t * t, 3 * t * t])
    return basis, deriv


def bezier_patch(control, u, v):
    """Evaluate patches on the grid ``u x v``: positions, du, dv, each ``(P, len(u), len(v), 3)``.

    ``control[p, 4*i + j]`` multiplies ``B_i(u) B_j(v)``.

    Examples
    --------
    >>> c = read_bpt()[:1]
    >>> p, du, dv = bezier_patch(c, np.array([0.0]), np.array([0.0]))
    >>> p[0, 0, 0].tolist() == c[0, 0].tolist()
    True
    """
    grid = np.asarray(control, dtype=np.float64).reshape(-1, 4, 4, 3)
    bu, dbu = _bernstein(u)
    bv, dbv = _bernstein(v)
    position = np.einsum("ai,pijc,bj->pabc", bu, grid, bv, optimize=True)
    du = np.einsum("ai,pijc,bj->pabc", dbu, grid, bv, optimize=True)
    dv = np.einsum("ai,pijc,bj->pabc", bu, grid, dbv, optimize=True)
    return position, du, dv


def _patch_normals(control, t, s=None):
    """Unit ``du x dv`` on the grid ``t x s`` (``s = t`` by default), nudged into the patch where it vanishes."""
    s = t if s is None else s
    position, du, dv = bezier_patch(control, t, s)
    normal = np.cross(du, dv)
    size2 = np.ptp(control, axis=1).max(axis=1) ** 2  # patch extent squared, (P,)
    length2 = np.einsum("...i,...i->...", normal, normal)
    weak = length2 <= (1e-10 * size2[:, None, None]) ** 2
    if weak.any():
        p, a, b = np.nonzero(weak)
        uu = t[a] + _NUDGE * np.sign(0.5 - t[a])
        vv = s[b] + _NUDGE * np.sign(0.5 - s[b])
        grid = control.reshape(-1, 4, 4, 3)[p]
        bu, dbu = _bernstein(uu)
        bv, dbv = _bernstein(vv)
        ndu = np.einsum("ni,nijc,nj->nc", dbu, grid, bv)
        ndv = np.einsum("ni,nijc,nj->nc", bu, grid, dbv)
        normal[p, a, b] = np.cross(ndu, ndv)
    return position, safe_normalize(normal, np.array([0.0, 0.0, 1.0]))


def _outward_signs(control, *, coarse=6):
    """+1 where ``du x dv`` points out of the teapot, -1 where in, per patch.

    Two steps. (1) Consistent winding: patches sharing a boundary curve are
    linked, with the relative sign of their normals at the curve's midpoint.
    (2) Ray parity: from 8 interior points of each patch a ray leaves on the
    ``du x dv`` side; crossing a coarse tessellation of all patches an even
    number of times means that side is outside. Votes are summed over each
    linked component (the rim's votes alone are split: the gap between lid
    and rim lets some rays out), and the majority orients the component.
    """
    relative, component = _linked_patches(control)
    votes = _parity_votes(control, coarse=coarse)
    signs = np.empty(len(control))
    for label in np.unique(component):
        members = component == label
        total = (votes[members] * relative[members]).sum()
        signs[members] = relative[members] * (1.0 if total >= 0 else -1.0)
    return signs


@lru_cache(maxsize=4)
def _signs_for_file(path):
    return _outward_signs(_read_bpt_cached(path))


_EDGES = {  # control indices of each boundary curve and the (u, v) of its midpoint
    "u0": ([0, 1, 2, 3], (0.0, 0.5)),
    "u1": ([12, 13, 14, 15], (1.0, 0.5)),
    "v0": ([0, 4, 8, 12], (0.5, 0.0)),
    "v1": ([3, 7, 11, 15], (0.5, 1.0)),
}


def _linked_patches(control):
    """Relative orientation (+1/-1) and component label per patch, linking patches across shared edges."""
    n_patches = len(control)
    owners = {}
    for p in range(n_patches):
        for name, (index, _) in _EDGES.items():
            curve = np.round(control[p, index], 9)
            if np.all(curve == curve[0]):
                continue  # collapsed edge: a point, links nothing
            key = min(curve.tobytes(), curve[::-1].tobytes())
            owners.setdefault(key, []).append((p, name))
    parent = list(range(n_patches))
    parity = [1.0] * n_patches  # orientation relative to the parent

    def find(p):
        sign = 1.0
        while parent[p] != p:
            sign *= parity[p]
            p = parent[p]
        return p, sign

    for shared in owners.values():
        for (p, edge_p), (q, edge_q) in zip(shared, shared[1:]):
            n_p = _normal_at(control[p], *_EDGES[edge_p][1])
            n_q = _normal_at(control[q], *_EDGES[edge_q][1])
            relation = 1.0 if float(n_p @ n_q) >= 0 else -1.0
            (root_p, sign_p), (root_q, sign_q) = find(p), find(q)
            if root_p != root_q:
                parent[root_q] = root_p
                parity[root_q] = sign_p * sign_q * relation
    resolved = [find(p) for p in range(n_patches)]
    return np.array([s for _, s in resolved]), np.array([r for r, _ in resolved])


def _normal_at(control_points, u, v):
    grid = control_points.reshape(1, 16, 3)
    _, normal = _patch_normals(grid, np.array([u]), np.array([v]))
    return normal[0, 0, 0]


def _parity_votes(control, *, coarse):
    """Per patch: (# rays that say the ``du x dv`` side is outside) − (# that say inside)."""
    t = np.linspace(0.0, 1.0, coarse + 1)
    position, normal = _patch_normals(control, t)
    n_patches = len(control)
    cell = grid_faces(coarse, coarse)
    vertices = position.reshape(n_patches, -1, 3)
    vertex_normals = normal.reshape(n_patches, -1, 3)
    triangles = vertices[:, cell].reshape(-1, 3, 3)
    # interior cells only (a collapsed edge makes its neighbouring triangles zero-area)
    rows, cols = np.meshgrid(np.arange(1, coarse - 1), np.arange(1, coarse - 1), indexing="ij")
    interior = (2 * (rows * coarse + cols)).reshape(-1)
    pick = interior[np.linspace(0, len(interior) - 1, 8).astype(int)]
    own = vertices[:, cell[pick]].reshape(-1, 3, 3)
    analytic = vertex_normals[:, cell[pick]].sum(axis=2).reshape(-1, 3)
    geometric = np.cross(own[:, 1] - own[:, 0], own[:, 2] - own[:, 0])
    side = safe_normalize(geometric * np.sign(np.einsum("ij,ij->i", geometric, analytic))[:, None], analytic)
    tilt = safe_normalize(side + np.array([0.0123, 0.0071, 0.0047]), side)
    origin = own.mean(axis=1) + 1e-6 * side
    hits = _count_hits(origin, tilt, triangles)
    return np.where(hits % 2 == 0, 1, -1).reshape(n_patches, len(pick)).sum(axis=1)


def _count_hits(origin, direction, triangles, *, chunk=64):
    """Möller–Trumbore: number of triangles each ray crosses at t > 0."""
    a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    e1, e2 = b - a, c - a
    counts = np.zeros(len(origin), dtype=np.int64)
    for start in range(0, len(origin), chunk):
        o = origin[start : start + chunk, None, :]
        d = direction[start : start + chunk, None, :]
        pvec = np.cross(d, e2)
        det = np.einsum("rtk,tk->rt", pvec, e1)
        ok = np.abs(det) > 1e-14
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
        tvec = o - a
        u = np.einsum("rtk,rtk->rt", tvec, pvec) * inv
        qvec = np.cross(tvec, e1)
        v = np.einsum("rtk,rtk->rt", d * np.ones_like(qvec), qvec) * inv
        dist = np.einsum("rtk,tk->rt", qvec, e2) * inv
        hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (dist > 1e-9)
        counts[start : start + chunk] = hit.sum(axis=1)
    return counts


def teapot(tessellation=16, *, path=TEAPOT_PATH):
    """The Newell teapot, ``tessellation`` x ``tessellation`` quads per patch, Y up, unit bounding sphere.

    Examples
    --------
    >>> m = teapot(4)
    >>> m.positions.shape, m.faces.shape, sorted(m.groups)
    ((800, 3), (992, 3), ['body', 'handle', 'lid', 'spout'])
    >>> bool(np.isfinite(m.normals).all()) and bool(np.allclose(np.linalg.norm(m.normals, axis=1), 1))
    True
    """
    if isinstance(tessellation, bool) or not isinstance(tessellation, (int, np.integer)) or not 1 <= tessellation <= 256:
        raise InputError(f"tessellation: {tessellation!r} (allowed: an integer 1..256)")
    t = int(tessellation)
    control = read_bpt(path)
    n_patches = len(control)
    params = np.linspace(0.0, 1.0, t + 1)
    position, normal = _patch_normals(control, params)
    normal *= _signs_for_file(str(path))[:, None, None, None]
    per_patch = (t + 1) ** 2
    positions = position.reshape(-1, 3) @ _Z_UP_TO_Y_UP.T
    normals = normal.reshape(-1, 3) @ _Z_UP_TO_Y_UP.T
    uu, vv = np.meshgrid(params, params, indexing="ij")
    uv = np.tile(np.stack([uu, vv], -1).reshape(-1, 2), (n_patches, 1))
    cell = grid_faces(t, t)
    faces = (cell[None] + per_patch * np.arange(n_patches)[:, None, None]).reshape(-1, 3)
    positions, centre, scale = normalize_to_unit_sphere(positions)
    patch_of_face = np.repeat(np.arange(n_patches), len(cell))
    # a collapsed edge (knob top, bottom centre) makes one triangle per cell there zero-area: drop it
    corner = positions[faces]
    collapsed = np.zeros(len(faces), dtype=bool)
    for a, b in ((0, 1), (1, 2), (0, 2)):
        collapsed |= np.abs(corner[:, a] - corner[:, b]).max(axis=1) <= 1e-12
    faces, patch_of_face = faces[~collapsed], patch_of_face[~collapsed]
    faces, _ = orient_faces(positions, normals, faces)
    if n_patches == 32:
        groups = {name: np.flatnonzero(np.isin(patch_of_face, patches)) for name, patches in TEAPOT_GROUPS.items()}
    else:
        groups = {"teapot": np.arange(len(faces))}
    notes = [
        f"teapot: {n_patches} Bézier patches at tessellation {t}, rotated Z-up to Y-up, "
        f"centred and scaled by {scale:.6g} to a unit bounding sphere"
    ]
    return Mesh(positions, normals, uv, faces, groups, notes)
