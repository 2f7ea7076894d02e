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
   anisotropy; umbilic and flat regions have ``A ~ 0``;
4. combed: ``+A`` and ``-A`` are the two directions of the same cross of
   principal directions; per vertex the sign agreeing with the smoothed field
   is kept, starting from a guide (strokes around the vertical axis, like
   contour hatching), in ``COMB_ITERATIONS`` rounds, so the field does not
   turn by 90 degrees where the curvatures swap order; the guide is added
   with weight ``FALLBACK`` of the median ``|A|`` so flat and umbilic
   regions are filled consistently;
5. smoothed in space by a Gaussian of sigma ``radius`` in world units
   (area-weighted normalized convolution on a voxel grid: linear in the
   vertex count whatever the mesh's resolution), then projected back onto
   each vertex's tangent plane;
6. ``T`` = the principal eigenvector of the tangent part of the smoothed tensor.

The shader receives ``T T^T`` per vertex (sign-free, so it interpolates across
a triangle whatever the signs of its vertices' ``T``).
"""
from __future__ import annotations

import hashlib
import io

import numpy as np

__all__ = ["direction_field", "compute_direction_field", "field_tensor", "weld_vertices", "curvature_tensors",
           "FIELD_VERSION", "SMOOTHING_RADIUS", "FALLBACK", "COMB_RADIUS", "COMB_ITERATIONS"]

FIELD_VERSION = "2"
#: smoothing radius in units of the bounding-sphere radius (the mesh fits a unit sphere)
SMOOTHING_RADIUS = 0.12
#: weight of the default direction, as a share of the median tensor magnitude
FALLBACK = 0.05
#: combing (choosing +A or -A per vertex): smoothing radius and rounds
COMB_RADIUS = 0.25
COMB_ITERATIONS = 4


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


def _smooth(values, positions, weights, *, radius):
    """Gaussian smoothing (sigma = ``radius``) of per-vertex ``values`` (V, k) in space, by normalized
    convolution on a voxel grid of cell ``radius / 2``: splat ``weights * values`` and ``weights``
    trilinearly, blur both, read both back at the vertices, divide.

    The cost is linear in the vertex count and independent of the mesh's resolution (a
    mesh-Laplacian solve at a fixed world radius gets stiffer as the mesh gets finer).
    """
    from scipy import ndimage

    cell = radius / 2.0
    low = positions.min(axis=0) - 3 * radius
    shape = tuple(int(np.ceil(x)) + 1 for x in (positions.max(axis=0) + 3 * radius - low) / cell)
    g = (positions - low) / cell
    base = np.floor(g).astype(np.int64)
    frac = g - base
    corners = []
    for corner in range(8):
        offset = np.array([(corner >> k) & 1 for k in range(3)])
        w = np.prod(np.where(offset[None] == 1, frac, 1.0 - frac), axis=1)
        index = np.ravel_multi_index(tuple((base + offset).T), shape)
        corners.append((index, w))
    size = int(np.prod(shape))

    def blurred(column):
        grid = np.zeros(size)
        for index, w in corners:
            grid += np.bincount(index, weights=w * column, minlength=size)
        grid = ndimage.gaussian_filter(grid.reshape(shape), 2.0, mode="constant", truncate=3.0)
        return ndimage.map_coordinates(grid, g.T, order=1, mode="nearest")

    total = blurred(weights)
    out = np.empty_like(values)
    for k in range(values.shape[1]):
        out[:, k] = blurred(weights * values[:, k]) / np.maximum(total, 1e-300)
    return out


def _vertex_areas(positions, faces):
    cross = np.cross(positions[faces[:, 1]] - positions[faces[:, 0]], positions[faces[:, 2]] - positions[faces[:, 0]])
    area = np.sqrt(np.einsum("ij,ij->i", cross, cross)) / 6.0
    out = np.zeros(len(positions))
    for k in range(3):
        out += np.bincount(faces[:, k], weights=area, minlength=len(positions))
    return out


def _frobenius(a, b):
    """<a, b> of symmetric tensors stored as (xx, yy, zz, xy, yz, xz)."""
    return (a[:, :3] * b[:, :3]).sum(1) + 2.0 * (a[:, 3:] * b[:, 3:]).sum(1)


def _comb(flat_a, flat_guide, positions, weights, *, radius, iterations=COMB_ITERATIONS):
    """Pick per vertex ``+A`` or ``-A`` (the two line fields of one cross of principal directions) so the
    field is smooth: start from the guide, smooth, take the sign agreeing with the smoothed field, repeat.

    Without this, the largest-curvature direction turns by 90 degrees wherever the two curvatures swap
    order (the teapot's body, every bump of a blob): a seam line in the strokes.
    """
    current = flat_guide
    sign = np.ones(len(flat_a))
    for _ in range(int(iterations)):
        smoothed = _smooth(current, positions, weights, radius=radius)
        agree = _frobenius(flat_a, smoothed)
        sign = np.where(agree < 0.0, -1.0, 1.0)
        current = sign[:, None] * flat_a
    return current


def compute_direction_field(positions, faces, *, radius=SMOOTHING_RADIUS, fallback=FALLBACK):
    """Unit tangent directions ``T`` (N, 3) per vertex of a mesh (the module's steps 1-6), not cached.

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
    guide = max(fallback * scale, 1e-12) * _default_tensor(wp, wn)
    flat_a = A.reshape(-1, 9)[:, [0, 4, 8, 1, 5, 2]]  # xx yy zz xy yz xz
    flat_g = guide.reshape(-1, 9)[:, [0, 4, 8, 1, 5, 2]]
    area = _vertex_areas(wp, wf)
    combed = _comb(flat_a, flat_g / fallback, wp, area, radius=COMB_RADIUS) + flat_g
    smooth = _smooth(combed, wp, area, radius=radius)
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
