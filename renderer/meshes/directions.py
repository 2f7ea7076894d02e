"""A smooth stroke-direction field per mesh: smoothed principal curvature directions, cached by mesh content.

Computed once per mesh on the CPU (numpy + scipy, vectorized; no loop over
faces) and cached on disk under ``$HATCHGEN_CACHE/directions/`` keyed by a
SHA-256 of the positions, faces and parameters, so a second load of the same
mesh costs one ``.npz`` read.

Steps (principal directions as in Rusinkiewicz 2004, smoothed as Hertzmann & Zorin 2000 suggest):

1. weld vertices at the same position (uv and box-projection seams split them;
   the field must not see those cuts);
2. per face the second fundamental form fitted to the normal differences
   along its edges (Rusinkiewicz 2004), averaged at the vertices by area: ``M_i``;
3. its traceless tangent part ``A_i = P M P - tr(P M P)/2 P`` = ``l (e1 e1^T - e2 e2^T)``
   with ``e1`` the direction of largest curvature and ``l`` half the
   anisotropy; umbilic and flat regions have ``A ~ 0``; a weak default
   (``FALLBACK`` of the median ``|A|``: strokes around the vertical axis, like
   contour hatching) is added so they are filled consistently;
4. smoothed by one implicit heat step of time ``radius^2 / 2`` in world units
   (``(diag(a) + t L) X = diag(a) A``, ``L`` the graph Laplacian, ``a`` a
   vertex area proxy), solved by conjugate gradients per component;
5. ``T`` = the principal eigenvector of the tangent part of the smoothed tensor.

The shader receives ``T T^T`` per vertex (sign-free, so it interpolates across
a triangle whatever the signs of its vertices' ``T``).
"""
from __future__ import annotations

import hashlib
import io

import numpy as np

__all__ = ["direction_field", "compute_direction_field", "field_tensor", "weld_vertices", "curvature_tensors",
           "FIELD_VERSION", "SMOOTHING_RADIUS", "FALLBACK"]

FIELD_VERSION = "1"
#: smoothing radius in units of the bounding-sphere radius (the mesh fits a unit sphere)
SMOOTHING_RADIUS = 0.12
#: weight of the default direction, as a share of the median tensor magnitude
FALLBACK = 0.05


def weld_vertices(positions, faces, *, tolerance=1e-9):
    """Merge vertices closer than ``tolerance`` (on a grid); return ``(positions, faces, index of each input vertex)``.

    Examples
    --------
    >>> p = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 0, 0]])
    >>> wp, wf, index = weld_vertices(p, np.array([[0, 1, 2], [3, 2, 1]]))
    >>> len(wp), index.tolist()
    (3, [0, 2, 1, 2])
    """
    positions = np.asarray(positions, np.float64)
    grid = np.round(positions / tolerance).astype(np.int64)
    _, first, inverse = np.unique(grid, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.reshape(-1)
    return positions[first], inverse[np.asarray(faces, np.int64)], inverse


def _vertex_normals(positions, faces):
    from renderer.meshes.mesh import vertex_normals

    return vertex_normals(positions, faces)


def curvature_tensors(positions, faces, normals):
    """Per-vertex curvature tensor, traceless tangent part ``A`` (N, 3, 3) (steps 2 and 3 of the module).

    Per face, the second fundamental form is fitted to the normal differences
    along its three edges (least squares, Rusinkiewicz 2004) and written as a
    3-D tensor in the face plane; vertices average their faces' tensors (area
    weights) and keep the traceless part in their tangent plane.

    Examples
    --------
    A cylinder of radius 1 around Y: the largest curvature runs around it (along x at the point (0, 0, 1)).

    >>> from renderer.meshes.primitives import grid_faces
    >>> a, y = np.meshgrid(np.linspace(-1, 1, 33), np.linspace(-1, 1, 9), indexing="ij")
    >>> p = np.stack([np.sin(a), y, np.cos(a)], -1).reshape(-1, 3)
    >>> A = curvature_tensors(p, grid_faces(32, 8), p * [1, 0, 1])
    >>> w, v = np.linalg.eigh(A[16 * 9 + 4])
    >>> np.abs(v[:, -1]).round(3).tolist(), round(float(w[-1]), 3)
    ([1.0, 0.0, 0.0], 0.5)
    """
    p = np.asarray(positions, np.float64)
    n = np.asarray(normals, np.float64)
    f = np.asarray(faces, np.int64)
    pa, pb, pc = p[f[:, 0]], p[f[:, 1]], p[f[:, 2]]
    na, nb, nc = n[f[:, 0]], n[f[:, 1]], n[f[:, 2]]
    edges = np.stack([pc - pb, pa - pc, pb - pa], axis=1)          # (M, 3 edges, 3)
    dnormals = np.stack([nc - nb, na - nc, nb - na], axis=1)
    cross = np.cross(edges[:, 2], -edges[:, 1])
    twice_area = np.sqrt(np.einsum("ij,ij->i", cross, cross))
    from renderer.meshes.mesh import safe_normalize

    fn = safe_normalize(cross, np.array([0.0, 0.0, 1.0]))
    u = safe_normalize(edges[:, 0], np.array([1.0, 0.0, 0.0]))
    v = np.cross(fn, u)
    eu, ev = np.einsum("mkj,mj->mk", edges, u), np.einsum("mkj,mj->mk", edges, v)
    du, dv = np.einsum("mkj,mj->mk", dnormals, u), np.einsum("mkj,mj->mk", dnormals, v)
    # unknowns (e, f, g): du = e*eu + f*ev, dv = f*eu + g*ev
    rows = np.concatenate([np.stack([eu, ev, np.zeros_like(eu)], -1), np.stack([np.zeros_like(eu), eu, ev], -1)], 1)
    rhs = np.concatenate([du, dv], 1)
    normal_matrix = np.einsum("mki,mkj->mij", rows, rows) + 1e-18 * np.eye(3)[None]
    efg = np.linalg.solve(normal_matrix, np.einsum("mki,mk->mi", rows, rhs)[..., None])[..., 0]
    uu, vv = u[:, :, None] * u[:, None, :], v[:, :, None] * v[:, None, :]
    uv = u[:, :, None] * v[:, None, :]
    face_tensor = efg[:, 0, None, None] * uu + efg[:, 1, None, None] * (uv + uv.transpose(0, 2, 1)) \
        + efg[:, 2, None, None] * vv
    total = np.zeros((len(p), 9))
    flat = face_tensor.reshape(-1, 9) * twice_area[:, None]
    for k in range(9):
        for corner in range(3):
            total[:, k] += np.bincount(f[:, corner], weights=flat[:, k], minlength=len(p))
    wsum = np.zeros(len(p))
    for corner in range(3):
        wsum += np.bincount(f[:, corner], weights=twice_area, minlength=len(p))
    M = (total / np.where(wsum > 0, wsum, 1.0)[:, None]).reshape(-1, 3, 3)
    return _traceless_tangent(M, n)


def _traceless_tangent(M, n):
    P = np.eye(3)[None] - n[:, :, None] * n[:, None, :]
    T = P @ M @ P
    trace = np.trace(T, axis1=1, axis2=2)
    return T - 0.5 * trace[:, None, None] * P


def _default_tensor(positions, normals):
    """Strokes around the vertical (Y) axis: ``t t^T - b b^T``, t = normalize(Y x n), b = n x t (0 at the poles)."""
    t = np.cross(np.array([0.0, 1.0, 0.0]), normals)
    tlen = np.linalg.norm(t, axis=1, keepdims=True)
    t = np.where(tlen > 1e-6, t / np.maximum(tlen, 1e-12), 0.0)
    b = np.cross(normals, t)
    return t[:, :, None] * t[:, None, :] - b[:, :, None] * b[:, None, :]


def _smooth(values, positions, faces, *, radius):
    """One implicit heat step of time radius^2/2 on each column of ``values`` (V, k)."""
    from scipy.sparse import coo_matrix, diags
    from scipy.sparse.linalg import cg

    nv = len(positions)
    i = np.concatenate([faces[:, 0], faces[:, 1], faces[:, 2]])
    j = np.concatenate([faces[:, 1], faces[:, 2], faces[:, 0]])
    adj = coo_matrix((np.ones(len(i)), (i, j)), shape=(nv, nv)).tocsr()
    adj = ((adj + adj.T) > 0).astype(np.float64)
    rows, cols = adj.nonzero()
    d = positions[rows] - positions[cols]
    edge2 = np.bincount(rows, weights=np.einsum("ij,ij->i", d, d), minlength=nv)
    area = np.maximum(edge2 / 4.0, 1e-30)          # regular grid: sum |e|^2 / 4 = h^2 = the vertex's area
    degree = np.asarray(adj.sum(axis=1)).reshape(-1)
    t = 0.5 * radius * radius
    system = (diags(area + t * degree) - t * adj).tocsr()
    precondition = diags(1.0 / (area + t * degree))
    out = np.empty_like(values)
    for k in range(values.shape[1]):
        rhs = area * values[:, k]
        x, _ = cg(system, rhs, x0=values[:, k].copy(), rtol=1e-6, maxiter=400, M=precondition)
        out[:, k] = x
    return out


def compute_direction_field(positions, faces, *, radius=SMOOTHING_RADIUS, fallback=FALLBACK):
    """Unit tangent directions ``T`` (N, 3) per vertex of a mesh (the module's steps 1-5), not cached.

    Parameters
    ----------
    positions : ndarray (N, 3) float64, the mesh normalized to a unit bounding sphere
    faces : ndarray (M, 3) int
    radius : float
        Smoothing radius in world units.
    fallback : float
        Weight of the default direction (strokes around Y) as a share of the median curvature anisotropy.

    Returns
    -------
    ndarray (N, 3) float64, unit, tangent to the (welded) vertex normal; sign arbitrary.

    Examples
    --------
    On a torus the field runs around the tube (its largest curvature) or along the ring:

    >>> from renderer.meshes.primitives import torus
    >>> m = torus(segments=48)
    >>> T = compute_direction_field(m.positions, m.faces)
    >>> ring = np.cross([0.0, 1.0, 0.0], m.positions); ring /= np.linalg.norm(ring, axis=1, keepdims=True)
    >>> along_ring = np.abs(np.einsum("ij,ij->i", T, ring))
    >>> bool(np.median(np.minimum(along_ring, np.sqrt(1 - along_ring ** 2))) < 0.1)
    True
    """
    wp, wf, index = weld_vertices(positions, faces)
    wn = _vertex_normals(wp, wf)
    A = curvature_tensors(wp, wf, wn)
    size = np.sqrt(np.einsum("ijk,ijk->i", A, A))
    scale = float(np.median(size)) if np.isfinite(size).all() and len(size) else 0.0
    A = A + max(fallback * scale, 1e-12) * _default_tensor(wp, wn)
    flat = A.reshape(-1, 9)[:, [0, 4, 8, 1, 5, 2]]  # xx yy zz xy yz xz
    smooth = _smooth(flat, wp, wf, radius=radius)
    S = np.empty((len(wp), 3, 3))
    S[:, 0, 0], S[:, 1, 1], S[:, 2, 2] = smooth[:, 0], smooth[:, 1], smooth[:, 2]
    S[:, 0, 1] = S[:, 1, 0] = smooth[:, 3]
    S[:, 1, 2] = S[:, 2, 1] = smooth[:, 4]
    S[:, 0, 2] = S[:, 2, 0] = smooth[:, 5]
    S = _traceless_tangent(S, wn)
    _, vectors = np.linalg.eigh(S)
    T = vectors[:, :, -1]
    T = T - np.einsum("ij,ij->i", T, wn)[:, None] * wn
    from renderer.meshes.mesh import safe_normalize

    helper = np.where(np.abs(wn[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    T = safe_normalize(T, safe_normalize(np.cross(wn, helper), np.array([1.0, 0.0, 0.0])))
    return T[index]


def field_tensor(T):
    """``T T^T`` per vertex as (N, 6) float32: xx, yy, zz, xy, yz, xz (what the shader interpolates).

    Examples
    --------
    >>> field_tensor(np.array([[0.6, 0.8, 0.0]])).astype(float).round(2).tolist()
    [[0.36, 0.64, 0.0, 0.48, 0.0, 0.0]]
    """
    T = np.asarray(T, np.float64)
    return np.stack([T[:, 0] ** 2, T[:, 1] ** 2, T[:, 2] ** 2, T[:, 0] * T[:, 1], T[:, 1] * T[:, 2],
                     T[:, 0] * T[:, 2]], axis=1).astype(np.float32)


def field_key(positions, faces, *, radius=SMOOTHING_RADIUS, fallback=FALLBACK) -> str:
    """Cache key: a SHA-256 of the mesh's positions and faces (float64 / int64 bytes) and the parameters."""
    digest = hashlib.sha256(f"{FIELD_VERSION}|{radius!r}|{fallback!r}|".encode())
    digest.update(np.ascontiguousarray(positions, np.float64).tobytes())
    digest.update(np.ascontiguousarray(faces, np.int64).tobytes())
    return f"field-{digest.hexdigest()[:24]}"


def direction_field(mesh, *, cache_dir=None, radius=SMOOTHING_RADIUS, fallback=FALLBACK):
    """:func:`compute_direction_field` of a :class:`~renderer.meshes.Mesh`, cached on disk by its content.

    Returns (N, 3) float64 unit tangents, one per mesh vertex.

    Examples
    --------
    >>> import tempfile
    >>> from renderer.meshes.primitives import torus
    >>> d = tempfile.mkdtemp()
    >>> m = torus(segments=16)
    >>> first, again = direction_field(m, cache_dir=d), direction_field(m, cache_dir=d)
    >>> bool(np.array_equal(first, again)), first.shape
    (True, (153, 3))
    """
    from hatchgen.io.atomic import atomic_write_bytes, check_writable_dir
    from hatchgen.presets import cache_root

    key = field_key(mesh.positions, mesh.faces, radius=radius, fallback=fallback)
    root = cache_root(cache_dir) / "directions"
    path = root / f"{key}.npz"
    if path.is_file():
        try:
            with np.load(path, allow_pickle=False) as data:
                field = data["field"]
            if field.shape == mesh.positions.shape:
                return field
        except (OSError, ValueError, KeyError):
            pass
    field = compute_direction_field(mesh.positions, mesh.faces, radius=radius, fallback=fallback)
    root.mkdir(parents=True, exist_ok=True)
    check_writable_dir(root, what="cache directory")
    buf = io.BytesIO()
    np.savez(buf, field=field)
    atomic_write_bytes(path, buf.getvalue())
    return field
