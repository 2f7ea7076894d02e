"""A seamless stroke parameterization per mesh: two stripe patterns (Knöppel et al. 2015), cached by mesh content.

Atlas coordinates ``(u, v)`` in tiles, continuous over the surface: across every edge the two faces'
coordinates differ by whole tiles (the atlas repeats) or, across a ridge of the height, by a half turn
plus whole tiles, except at a few *singular* faces (a zero of a stripe pattern, a flip of the field).
``density`` tiles per unit length (the mesh fits a unit sphere). Steps (:func:`compute_seamless_uv`):

1. weld vertices at the same position unless their normals differ by more than CREASE_ANGLE
   (:func:`weld_smooth`: uv and box-projection splits are not cuts, a crease is);
2. a line field ``X`` (:func:`smooth_line_field`): the smoothest field near a guide, the height's gradient
   (the up axis projected onto the tangent plane: rings along the level sets, as on the teapot's own
   patch uv) and, on parts that are tubes (:func:`_tube_guide`), the direction around the tube; a tube's
   field is combed (:func:`comb`);
3. two stripe patterns (:func:`stripe_phases`): ``v`` climbs along ``X``, ``u`` along ``X x N`` (to the
   right seen from outside, so an atlas keeps its handedness). Each is the smallest eigenvector of
   ``sum_ij c_ij w_ij |psi_j - T_ij psi_i|^2`` against the vertex areas (``T_ij``: the rotation by the
   target phase change ``2 pi density <X, e_ij>``, conjugated where the field flips; ``c_ij`` cotangent
   weights; ``w_ij`` ANISOTROPY along the stripe's direction): inverse iteration on one sparse LU up to
   DIRECT_MAX unknowns, LOBPCG with algebraic multigrid (pyamg) above, each connected part on its own;
4. per corner ``arg psi`` plus the whole turns that keep each edge's change nearest its target
   (:func:`corner_phases`); vertices are split where their corners differ (:func:`seamless_mesh`).

Computed once per mesh and density on the CPU and cached on disk under ``$HATCHGEN_CACHE/seamless/``,
keyed by a SHA-256 of the positions, faces and every parameter (:func:`param_key`).
"""
from __future__ import annotations

import hashlib
import io

import numpy as np

__all__ = ["seamless_mesh", "seamless_uv", "compute_seamless_uv", "param_key", "smooth_line_field", "comb", "weld_smooth",
           "stripe_phases", "corner_phases", "PARAM_VERSION", "INVERSE_ITERATIONS", "DIRECT_MAX"]

PARAM_VERSION = "8"
#: inverse iterations of the eigenvector (each one solve with the factorization)
INVERSE_ITERATIONS = 12
#: unknowns up to which a sparse LU solves (above: LOBPCG and conjugate gradients with algebraic multigrid;
#: a blob of 327,680 triangles: 32 s and 1.7 GB with the LU, 12 s and 0.8 GB with multigrid)
DIRECT_MAX = 200_000
#: LOBPCG iterations at most (the eigenvector of a large part) and the conjugate gradients' tolerance and cap
EIGEN_ITERATIONS = 40
CG_TOLERANCE = 1e-6
CG_MAX_ITERATIONS = 400
#: distance (units of the mesh, which fits a unit sphere) over which the stripes' field may turn away from
#: the height's gradient (smooth_line_field); 0: the gradient itself
FIELD_LENGTH = 0.1
#: weight of the target along each stripe's own direction (u, v), against 1 across it: below 1 the
#: stripes may widen or narrow a little instead of forking (a fork is a defect a tile wide)
ANISOTROPY = (0.1, 0.3)
#: a connected part is a tube where its area-weighted median k1 - k2 times its half-diagonal exceeds this
#: (a tube thinner than about a third of the part's extent: 8.2 on the torus knot, 4.8 on a torus, 4.0
#: on the teapot's spout; 1.6 on the blob and the handle, 1.5 on the teapot's body, 0 on a sphere)
TUBE_SLENDERNESS = 3.0
#: the tube guide's weight (the height's gradient weighs sin^2 of the slope, at most 1)
TUBE_WEIGHT = 2.0
#: faces meeting at more than this (degrees; renderer.meshes.normals.CREASE_ANGLE) are apart: their edge weighs
#: CREASE_WEIGHT of its cotangent weight in the field's and the stripes' energies
CREASE_ANGLE = 60.0
CREASE_WEIGHT = 1e-3
_UP = np.array([0.0, 1.0, 0.0])


def _cotangent_weights(positions, faces):
    """Per (face, corner k) the cotangent of the angle at corner k, halved: the weight of the opposite edge."""
    out = np.empty((len(faces), 3))
    for k in range(3):
        a = positions[faces[:, k]]
        b = positions[faces[:, (k + 1) % 3]] - a
        c = positions[faces[:, (k + 2) % 3]] - a
        cross = np.linalg.norm(np.cross(b, c), axis=1)
        out[:, k] = 0.5 * np.einsum("ij,ij->i", b, c) / np.maximum(cross, 1e-300)
    return out


def _edges(faces, cot, positions=None):
    """Unique undirected edges ``(i, j)`` with i < j and their summed, clamped cotangent weights.

    With ``positions``, an edge between two faces that meet at more than CREASE_ANGLE degrees (a crease: a
    box's edge, a CAD model's) weighs CREASE_WEIGHT of its own: the field and the stripes on either side
    barely pull on each other, so a level top keeps its own straight strokes instead of bending to meet
    the sides' (the crease is drawn as a line anyway).
    """
    ij = np.concatenate([faces[:, [1, 2]], faces[:, [2, 0]], faces[:, [0, 1]]])     # edge opposite corner 0, 1, 2
    weight = cot.T.reshape(-1)
    key = np.sort(ij, axis=1)
    unique, inverse = np.unique(key, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    w = np.bincount(inverse, weights=weight, minlength=len(unique))
    scale = np.median(np.abs(w)) if len(w) else 1.0
    w = np.maximum(w, 1e-3 * max(scale, 1e-300))
    if positions is not None and len(faces):
        normal = np.cross(positions[faces[:, 1]] - positions[faces[:, 0]], positions[faces[:, 2]] - positions[faces[:, 0]])
        normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-300)
        half = np.tile(normal, (3, 1))                              # the face of each half-edge
        total = np.stack([np.bincount(inverse, weights=half[:, k], minlength=len(unique)) for k in range(3)], 1)
        count = np.bincount(inverse, minlength=len(unique))
        cosine = 0.5 * np.einsum("ij,ij->i", total, total) - 1.0    # two unit normals: |n1 + n2|^2 = 2 + 2 cos
        crease = (count == 2) & (cosine < np.cos(np.radians(CREASE_ANGLE)))
        w = np.where(crease, CREASE_WEIGHT * w, w)
    return unique, w


def _vertex_areas(positions, faces):
    """Lumped vertex areas (renderer.meshes.directions'), kept positive for the mass matrix."""
    from renderer.meshes.directions import _vertex_areas as areas

    return np.maximum(areas(positions, faces), 1e-300)


def _steepest_ascent(normals):
    """Per vertex the up axis projected onto the tangent plane, normalized (FIELD_LENGTH 0: the field itself;
    exactly level: the x axis projected, the stripe pattern puts a zero there)."""
    g = _UP[None, :] - normals * normals[:, 1:2]
    length = np.linalg.norm(g, axis=1, keepdims=True)
    flat = length[:, 0] < 1e-9
    if flat.any():
        g[flat] = np.array([1.0, 0.0, 0.0]) - normals[flat] * normals[flat, 0:1]
        length[flat] = np.linalg.norm(g[flat], axis=1, keepdims=True)
    return g / np.maximum(length, 1e-300)


def _multigrid(K, B):
    """pyamg's smoothed-aggregation hierarchy of ``K`` (near-null space ``B``), the same for the same matrix.

    pyamg estimates the smoother's spectral radius from a start drawn from NumPy's global generator:
    it is seeded for the call (and the caller's generator state restored), so same mesh, same bytes.
    """
    import pyamg

    state = np.random.get_state()
    try:
        np.random.seed(0)
        return pyamg.smoothed_aggregation_solver(K, B=B, symmetry="symmetric", max_coarse=500)
    finally:
        np.random.set_state(state)


def _smallest_eigenvector(A, mass, start):
    """The eigenvector of ``A x = l diag(mass) x`` with the smallest ``l`` (A real symmetric, the 2-block form).

    LOBPCG (scipy) preconditioned by smoothed-aggregation multigrid (pyamg) on ``A`` plus a mass shift
    (the near-null space: the constant on each half), from ``start``, EIGEN_ITERATIONS at most.
    """
    import warnings

    import scipy.sparse as sp
    from scipy.sparse.linalg import lobpcg

    n = A.shape[0] // 2
    M = sp.diags(mass)
    B = np.zeros((2 * n, 2))
    B[:n, 0] = B[n:, 1] = 1.0
    shift = 1e-3 * A.diagonal().mean() / mass.mean()
    ml = _multigrid(sp.csr_matrix(A + shift * M), B)
    with warnings.catch_warnings():      # "not reaching the requested tolerance": the iterations are capped
        warnings.simplefilter("ignore")
        _, X = lobpcg(A, start[:, None], B=M, M=ml.aspreconditioner(), largest=False, tol=1e-5,
                      maxiter=EIGEN_ITERATIONS)
    return X[:, 0]


def _solver(K, *, blocks=1):
    """``solve(b)`` for the sparse symmetric positive definite ``K`` (complex Hermitian with ``blocks`` 1).

    Up to DIRECT_MAX unknowns one sparse LU (SuperLU, minimum degree on K + K^T); above, conjugate
    gradients preconditioned by smoothed-aggregation algebraic multigrid (pyamg), whose cost grows about
    linearly with the mesh where the LU's fill grows faster (328k triangles: 32 s and 1.7 GB with the LU).
    ``blocks`` 2: ``K`` is the real form of a complex system, ``[Re; Im]``, each half a near-Laplacian.
    """
    import scipy.sparse as sp

    n = K.shape[0]
    if n <= DIRECT_MAX:
        from scipy.sparse.linalg import splu

        lu = splu(sp.csc_matrix(K), permc_spec="MMD_AT_PLUS_A")
        return lu.solve
    from scipy.sparse.linalg import cg

    K = sp.csr_matrix(K)
    if np.iscomplexobj(K.data):       # Hermitian complex -> the real symmetric form [[Re, -Im], [Im, Re]]
        re, im = sp.csr_matrix(K.real), sp.csr_matrix(K.imag)
        real = sp.bmat([[re, -im], [im, re]], format="csr")
        inner = _solver(real, blocks=2)
        m = n

        def solve_complex(b):
            x = inner(np.concatenate([b.real, b.imag]))
            return x[:m] + 1j * x[m:]
        return solve_complex
    half = n // blocks
    B = np.zeros((n, blocks))
    for k in range(blocks):
        B[k * half:(k + 1) * half, k] = 1.0
    ml = _multigrid(K, B)
    M = ml.aspreconditioner(cycle="V")

    def solve(b):
        x, _ = cg(K, b, rtol=CG_TOLERANCE, maxiter=CG_MAX_ITERATIONS, M=M)
        return x
    return solve


def _frames(normals):
    """Per-vertex tangent frames ``(e1, e2)``: the x axis projected (the z axis where the normal is near x)."""
    ref = np.where(np.abs(normals[:, 0:1]) < 0.9, np.array([[1.0, 0.0, 0.0]]), np.array([[0.0, 0.0, 1.0]]))
    e1 = ref - normals * np.einsum("ij,ij->i", ref, normals)[:, None]
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    return e1, np.cross(normals, e1)


def _tube_guide(positions, faces, normals, areas):
    """Doubled-angle guide (N,) complex in :func:`_frames`: around the tubes, on the parts that are tubes.

    The curvature tensor's traceless part (renderer.meshes.directions.curvature_tensors) gives the direction
    of largest curvature ``e1`` and the anisotropy ``k1 - k2``. A connected part is a tube where its
    area-weighted median ``k1 - k2`` times its half-diagonal exceeds TUBE_SLENDERNESS (a tube thinner than
    about a third of its extent: the torus knot, a torus, the teapot's spout; not a sphere, the blob, the
    teapot's body); on a tube the guide is ``e1`` (around it) with weight TUBE_WEIGHT (the height's gradient
    weighs at most 1), so ``v`` climbs around the tube and ``u`` runs along it however the tube turns. Other
    parts get no guide here (the height's level sets). Decided per part, never per vertex: two guides that
    disagree by 90 degrees must not meet inside a part (where a blend crosses over, the field has a
    singularity).
    """
    import scipy.sparse as sp
    from scipy.sparse.csgraph import connected_components

    from renderer.meshes.directions import curvature_tensors

    A = curvature_tensors(positions, faces, normals)
    e1, e2 = _frames(normals)
    a = (np.einsum("ni,nij,nj->n", e1, A, e1) - np.einsum("ni,nij,nj->n", e2, A, e2)
         + 2j * np.einsum("ni,nij,nj->n", e1, A, e2))        # doubled angle of e1, |a| = k1 - k2
    spread = np.abs(a)
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    n_comp, label = connected_components(sp.csr_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])),
                                                       shape=(len(positions),) * 2), directed=False)
    # per part: the area-weighted median of k1 - k2 (sorted by part, then spread) and the box's half-diagonal
    order = np.lexsort((spread, label))
    cum = np.cumsum(areas[order])
    total = np.bincount(label, weights=areas, minlength=n_comp)
    before = np.concatenate([[0.0], np.cumsum(total)[:-1]])
    pos = np.searchsorted(cum, before + 0.5 * total)
    median = spread[order][np.minimum(pos, len(order) - 1)]
    low = np.full((n_comp, 3), np.inf)
    high = np.full((n_comp, 3), -np.inf)
    np.minimum.at(low, label, positions)
    np.maximum.at(high, label, positions)
    slender = median * 0.5 * np.linalg.norm(high - low, axis=1)
    tube = slender[label] >= TUBE_SLENDERNESS
    return np.where(tube, TUBE_WEIGHT * a / np.maximum(spread, 1e-300), 0.0)


def comb(field, edges, guide):
    """``field`` (N, 3) with signs chosen so neighbours agree: a vector field wherever the line field allows.

    Signs propagate along a maximum spanning tree of ``|<X_i, X_j>|`` over ``edges`` (E, 2) (scipy's
    minimum_spanning_tree on ``2 - |<X_i, X_j>|``), so the edges left where neighbours disagree gather
    at the line field's half-turn singularities; each connected part keeps the sign that agrees with
    ``guide`` (the height's gradient) over most of it. Without it a tube's field, which runs around the
    tube, would flip twice around every cross-section (wherever it crosses the up direction).

    Examples
    --------
    >>> x = np.array([[1.0, 0, 0], [-1.0, 0.1, 0], [1.0, -0.1, 0]]); x /= np.linalg.norm(x, axis=1, keepdims=True)
    >>> comb(x, np.array([[0, 1], [1, 2]]), np.array([[1.0, 0, 0]] * 3))[:, 0].round(2).tolist()
    [1.0, 1.0, 1.0]
    """
    import scipy.sparse as sp
    from scipy.sparse.csgraph import breadth_first_order, connected_components, minimum_spanning_tree

    n = len(field)
    i, j = edges[:, 0], edges[:, 1]
    dot = np.einsum("ij,ij->i", field[i], field[j])
    tree = minimum_spanning_tree(sp.csr_matrix((2.0 - np.abs(dot), (i, j)), shape=(n, n)))
    tree = tree + tree.T
    n_comp, label = connected_components(tree, directed=False)
    sign = np.ones(n)
    for root in np.unique(label, return_index=True)[1]:
        order, parent = breadth_first_order(tree, root, directed=False, return_predecessors=True)
        child = order[1:]
        step = np.where(np.einsum("ij,ij->i", field[child], field[parent[child]]) < 0.0, -1.0, 1.0)
        for c, p, s in zip(child, parent[child], step):      # parents come first in breadth-first order
            sign[c] = sign[p] * s
    out = field * sign[:, None]
    vote = np.bincount(label, weights=np.einsum("ij,ij->i", out, guide), minlength=n_comp)
    return np.where((vote[label] < 0.0)[:, None], -out, out)


def smooth_line_field(positions, faces, normals, guide, *, length, areas=None, edges=None, extra=None):
    """The smoothest line field near ``guide`` (N, 3): unit tangents (N, 3), their sign taken along ``guide``.

    Minimizes ``sum_ij c_ij |z_j - r_ij z_i|^2 + length^-2 sum_i M_i |z_i - q_i|^2`` over the doubled-angle
    values ``z`` (Knöppel et al. 2013, with the guide's term): ``r_ij`` the discrete Levi-Civita transport
    (each edge's angle in both vertices' frames), ``q = (guide in the frame)^2``, so a short guide (the
    height's gradient on a near-horizontal top) pulls weakly and the smooth field fills in; one sparse LU
    solve. ``length`` (units of the mesh) is the distance over which the field may turn away from the guide.

    Examples
    --------
    >>> from renderer.meshes.shapes import icosphere
    >>> p, f = icosphere(3)
    >>> g = np.array([0.0, 1.0, 0.0]) - p * p[:, 1:2]
    >>> x = smooth_line_field(p, f, p, g, length=0.2)
    >>> bool(np.allclose(np.linalg.norm(x, axis=1), 1.0)), bool(np.abs((x * p).sum(1)).max() < 1e-9)
    (True, True)
    """
    import scipy.sparse as sp
    n = len(positions)
    if edges is None:
        edges = _edges(faces, _cotangent_weights(positions, faces), positions)
    (ij, weight) = edges
    i, j = ij[:, 0], ij[:, 1]
    e1, e2 = _frames(normals)
    e = positions[j] - positions[i]
    angle_i = np.arctan2(np.einsum("ij,ij->i", e, e2[i]), np.einsum("ij,ij->i", e, e1[i]))
    angle_j = np.arctan2(np.einsum("ij,ij->i", e, e2[j]), np.einsum("ij,ij->i", e, e1[j]))
    rho = np.exp(2j * (angle_j - angle_i))
    mass = _vertex_areas(positions, faces) if areas is None else areas
    lam = 1.0 / float(length) ** 2
    diag = np.bincount(i, weights=weight, minlength=n) + np.bincount(j, weights=weight, minlength=n) + lam * mass
    rows = np.concatenate([np.arange(n), j, i])
    cols = np.concatenate([np.arange(n), i, j])
    vals = np.concatenate([diag.astype(complex), -weight * rho, -weight * np.conj(rho)])
    A = sp.csc_matrix((vals, (rows, cols)), shape=(n, n))
    q = (np.einsum("ij,ij->i", guide, e1) + 1j * np.einsum("ij,ij->i", guide, e2)) ** 2
    if extra is not None:
        q = q + extra
    z = _solver(A)(lam * mass * q)
    half = 0.5 * np.angle(z)
    x = np.cos(half)[:, None] * e1 + np.sin(half)[:, None] * e2
    return np.where((np.einsum("ij,ij->i", x, guide) < 0.0)[:, None], -x, x)


def stripe_phases(positions, faces, field, *, frequency, sign=None, areas=None, edges=None, anisotropy=1.0,
                  iterations=INVERSE_ITERATIONS):
    """Vertex values ``psi`` (N,) complex of the stripe pattern of the line field ``field`` at ``frequency``.

    ``field`` (N, 3) unit tangents; the stripes' phase climbs ``frequency`` radians per unit along it.
    Where an edge's two ends point opposite ways (``<X_i, X_j> < 0``, or ``sign`` (E,) < 0 when given)
    the field is a line field there (a ridge of the height, the top of a torus): the transport across
    that edge conjugates the phase (as in Knöppel et al. 2015), so the minimizer is real-linear in
    ``(Re psi, Im psi)``: a 2N real symmetric system. ``anisotropy`` weighs an edge's term by how far it
    runs along the field: 1 - a + a ``anisotropy`` for ``a`` = cos² of its angle to the field (1: isotropic;
    below 1 the stripes may widen along the field instead of forking).

    Returns ``(psi, edges, sign)``: ``edges`` (E, 2) vertex pairs ``i < j`` and their ``sign`` (+1 / -1).

    Examples
    --------
    >>> from renderer.meshes.shapes import icosphere
    >>> p, f = icosphere(2)
    >>> x = np.cross(p, [0.0, 1.0, 0.0]); x /= np.linalg.norm(x, axis=1, keepdims=True) + 1e-12
    >>> psi, e, s = stripe_phases(p, f, x, frequency=6.0)
    >>> psi.shape, bool(np.isfinite(psi).all()), e.shape, sorted(set(s.tolist()))
    ((162,), True, (480, 2), [1])
    """
    import scipy.sparse as sp
    from scipy.sparse.csgraph import connected_components
    n = len(positions)
    if edges is None:
        edges = _edges(faces, _cotangent_weights(positions, faces), positions)
    (ij, weight) = edges
    i, j = ij[:, 0], ij[:, 1]
    if sign is None:
        sign = np.where(np.einsum("ij,ij->i", field[i], field[j]) < 0.0, -1, 1)
    x = 0.5 * (field[i] + sign[:, None] * field[j])            # in i's orientation
    omega = frequency * np.einsum("ij,ij->i", x, positions[j] - positions[i])
    if anisotropy != 1.0:
        e = positions[j] - positions[i]
        e = e / np.maximum(np.linalg.norm(e, axis=1, keepdims=True), 1e-300)
        xn = x / np.maximum(np.linalg.norm(x, axis=1, keepdims=True), 1e-300)
        along = np.einsum("ij,ij->i", e, xn) ** 2
        weight = weight * ((1.0 - along) + anisotropy * along)
    c, s = np.cos(omega), np.sin(omega)
    # residual psi_j - T psi_i on (Re, Im): T = R(omega), or conj . R(omega) where the field flips
    t = np.stack([c, -s, sign * s, sign * c], 1)               # T00, T01, T10, T11
    diag = np.bincount(i, weights=weight, minlength=n) + np.bincount(j, weights=weight, minlength=n)
    rows, cols, vals = [np.arange(2 * n)], [np.arange(2 * n)], [np.concatenate([diag, diag])]
    for (r, q), k in (((0, 0), 0), ((0, 1), 1), ((1, 0), 2), ((1, 1), 3)):
        rows += [j + r * n, i + q * n]
        cols += [i + q * n, j + r * n]
        vals += [-weight * t[:, k], -weight * t[:, k]]
    A = sp.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(2 * n, 2 * n))
    mass = _vertex_areas(positions, faces) if areas is None else areas
    mass2 = np.concatenate([mass, mass])
    shift = 1e-8 * diag.sum() / mass.sum()
    n_comp, label = connected_components(sp.csr_matrix((np.ones(len(i)), (i, j)), shape=(n, n)), directed=False)
    start = frequency * (positions @ np.array([0.31, 0.17, 0.93]))     # a fixed start (deterministic)
    v = np.concatenate([np.cos(start), np.sin(start)])
    size = np.bincount(label, minlength=n_comp)
    large = np.flatnonzero(2 * size > DIRECT_MAX)
    small = ~np.isin(label, large)
    A = sp.csr_matrix(A)
    for c in large:              # each large part on its own: LOBPCG with an algebraic multigrid preconditioner
        sel = np.flatnonzero(label == c)
        idx = np.concatenate([sel, sel + n])
        v[idx] = _smallest_eigenvector(A[idx][:, idx], mass2[idx], v[idx])
    if small.any():              # the rest together: inverse iteration on one LU, normalized part by part
        sel = np.flatnonzero(small)
        idx = np.concatenate([sel, sel + n])
        sub = A if small.all() else A[idx][:, idx]
        lu = _solver(sub + sp.diags(shift * mass2[idx]))
        lab, m = np.concatenate([label[sel], label[sel]]), mass2[idx]
        w = v[idx]
        for _ in range(iterations):
            w = lu(m * w)
            norm = np.sqrt(np.bincount(lab, weights=m * w * w, minlength=n_comp))
            w = w / np.maximum(norm[lab], 1e-300)
        v[idx] = w
    return v[:n] + 1j * v[n:], ij, sign


def corner_phases(positions, faces, psi, field, *, frequency, reference=None):
    """Per-corner phases (M, 3) in radians, each triangle in the orientation of the field at its corner 0.

    A corner whose ``reference`` field (default ``field``) points against corner 0's takes the conjugate
    phase; corners 1 and 2 get the
    whole turns that keep their change from corner 0 nearest the field's target. Returns
    ``(phase, singular)``; ``singular`` (M,) bool marks triangles whose edges do not close (a net turn).
    """
    def wrap(x):
        return x - 2.0 * np.pi * np.round(x / (2.0 * np.pi))

    angle = np.angle(psi)
    x = field[faces]                                                        # (M, 3, 3)
    ref = x if reference is None else reference[faces]
    flip = np.where(np.einsum("mj,mkj->mk", ref[:, 0], ref) < 0.0, -1.0, 1.0)   # (M, 3), corner 0: +1
    theta = flip * angle[faces]
    xs = flip[:, :, None] * x
    p = positions[faces]

    def target(a, b):
        return frequency * np.einsum("ij,ij->i", 0.5 * (xs[:, a] + xs[:, b]), p[:, b] - p[:, a])

    w01, w02, w12 = target(0, 1), target(0, 2), target(1, 2)
    t1 = np.round((w01 + wrap(theta[:, 1] - theta[:, 0] - w01) + theta[:, 0] - theta[:, 1]) / (2.0 * np.pi))
    t2 = np.round((w02 + wrap(theta[:, 2] - theta[:, 0] - w02) + theta[:, 0] - theta[:, 2]) / (2.0 * np.pi))
    phase = theta + 2.0 * np.pi * np.stack([np.zeros_like(t1), t1, t2], 1)
    closing = phase[:, 2] - phase[:, 1] - w12 - wrap(theta[:, 2] - theta[:, 1] - w12)
    # a net turn (a zero of psi inside), or a corner whose field points the other way (the face straddles a
    # flip of the line field, a ridge: its neighbours across may see the half-turned coordinates)
    singular = (np.round(closing / (2.0 * np.pi)) != 0) | (flip < 0.0).any(axis=1)
    return phase, singular


def compute_seamless_uv(positions, faces, normals, *, density, field_length=FIELD_LENGTH, anisotropy=ANISOTROPY,
                        iterations=INVERSE_ITERATIONS):
    """Per-corner atlas coordinates (M, 3, 2) in tiles and the singular triangles (M,) of a mesh, not cached.

    ``positions`` / ``faces`` should be welded (one vertex per position); ``normals`` (N, 3) unit.
    Both coordinates flip sign together where the field does (``R = G x N`` turns with ``G``), so
    across a ridge the atlas is turned by 180 degrees, never mirrored.
    """
    positions = np.asarray(positions, np.float64)
    faces = np.asarray(faces, np.int64)
    edges = _edges(faces, _cotangent_weights(positions, faces), positions)
    areas = _vertex_areas(positions, faces)
    normals = np.asarray(normals, np.float64)
    raw = _UP[None, :] - normals * normals[:, 1:2]          # the height's gradient: short where the surface is level
    if field_length:
        tube = _tube_guide(positions, faces, normals, areas)
        g = smooth_line_field(positions, faces, normals, raw, length=field_length, areas=areas, edges=edges,
                              extra=tube)
        tubes = tube != 0.0
        if tubes.any():          # a tube's field runs around it: comb it (the height's sign flips it twice a turn)
            on_tube = tubes[edges[0][:, 0]] & tubes[edges[0][:, 1]]
            g[tubes] = comb(g, edges[0][on_tube], raw)[tubes]
    else:
        g = _steepest_ascent(normals)
    r = np.cross(g, normals)
    frequency = 2.0 * np.pi * float(density)
    uv = np.empty((len(faces), 3, 2))
    singular = np.zeros(len(faces), bool)
    sign = np.where(np.einsum("ij,ij->i", g[edges[0][:, 0]], g[edges[0][:, 1]]) < 0.0, -1, 1)
    for k, field in enumerate((r, g)):
        psi, _, _ = stripe_phases(positions, faces, field, frequency=frequency, sign=sign, areas=areas, edges=edges,
                                  anisotropy=anisotropy[k], iterations=iterations)
        phase, sing = corner_phases(positions, faces, psi, field, frequency=frequency, reference=g)
        uv[:, :, k] = phase / (2.0 * np.pi)
        singular |= sing
    return uv, singular


def weld_smooth(positions, faces, normals):
    """``(positions, faces)`` with vertices at one position merged unless their normals differ by more than
    CREASE_ANGLE: uv and box-projection splits are welded, crease splits kept (a box's top and sides become
    separate parts, each with its own field and stripes).

    Examples
    --------
    >>> p = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0.0, 0, 0], [1, 0, 0], [0, 0, 1]])
    >>> n = np.array([[0.0, 0, 1]] * 3 + [[0.0, 1, 0]] * 3)                 # two faces at 90 degrees
    >>> wp, wf = weld_smooth(p, np.array([[0, 1, 2], [3, 5, 4]]), n)
    >>> len(wp), len(np.intersect1d(wf[0], wf[1]))                         # no vertex shared across the crease
    (6, 0)
    >>> len(weld_smooth(p, np.array([[0, 1, 2], [3, 5, 4]]), np.array([[0.0, 0, 1]] * 6))[0])
    4
    """
    from renderer.meshes.directions import weld_vertices

    wp, _, index = weld_vertices(positions, faces)
    normals = np.asarray(normals, np.float64)
    order = np.argsort(index, kind="stable")
    starts = np.flatnonzero(np.r_[True, np.diff(index[order]) != 0])
    cluster = np.zeros(len(index), np.int64)            # per input vertex: its normal cluster at its position
    limit = np.cos(np.radians(CREASE_ANGLE))
    group = np.repeat(np.arange(len(starts)), np.diff(np.r_[starts, len(order)]))
    first = order[starts][group]                        # each vertex's group's first vertex, in sorted order
    agree = np.einsum("ij,ij->i", normals[order], normals[first]) >= limit
    for g in np.flatnonzero(np.logical_and.reduceat(agree, starts) == 0):   # a crease at this position
        members = order[starts[g]:(starts[g + 1] if g + 1 < len(starts) else len(order))]
        heads = []
        for v in members:                               # greedy: the first cluster whose head is close enough
            for h, head in enumerate(heads):
                if normals[v] @ normals[head] >= limit:
                    cluster[v] = h
                    break
            else:
                heads.append(v)
                cluster[v] = len(heads) - 1
    keys, inverse = np.unique(np.stack([index, cluster], 1), axis=0, return_inverse=True)
    return wp[keys[:, 0]], inverse.reshape(-1)[np.asarray(faces, np.int64)]


def param_key(positions, faces, *, density, field_length=FIELD_LENGTH, iterations=INVERSE_ITERATIONS) -> str:
    """Cache key: a SHA-256 of the mesh's positions and faces (float64 / int64 bytes) and the parameters."""
    settings = (PARAM_VERSION, float(density), float(field_length), ANISOTROPY, TUBE_SLENDERNESS, TUBE_WEIGHT,
                CREASE_ANGLE, CREASE_WEIGHT,
                int(iterations), EIGEN_ITERATIONS, DIRECT_MAX, CG_TOLERANCE)
    digest = hashlib.sha256(repr(settings).encode())
    digest.update(np.ascontiguousarray(positions, np.float64).tobytes())
    digest.update(np.ascontiguousarray(faces, np.int64).tobytes())
    return f"seamless-{digest.hexdigest()[:24]}"


def seamless_uv(mesh, *, density, cache_dir=None, field_length=FIELD_LENGTH, iterations=INVERSE_ITERATIONS):
    """:func:`compute_seamless_uv` of a :class:`~renderer.meshes.Mesh` (welded first), cached on disk by content.

    Returns ``(uv, singular)``: (M, 3, 2) float64 per-corner coordinates in tiles, (M,) bool.

    Examples
    --------
    >>> import tempfile
    >>> from renderer.meshes.primitives import sphere
    >>> d, m = tempfile.mkdtemp(), sphere(24)
    >>> (uv, singular), (again, _) = seamless_uv(m, density=2.0, cache_dir=d), seamless_uv(m, density=2.0, cache_dir=d)
    >>> uv.shape, bool(np.array_equal(uv, again)), int(singular.sum()) < 0.1 * m.n_faces   # the poles
    ((528, 3, 2), True, True)
    """
    from hatchgen.io.atomic import atomic_write_bytes, check_writable_dir
    from hatchgen.presets import cache_root
    from renderer.meshes.mesh import vertex_normals

    key = param_key(mesh.positions, mesh.faces, density=density, field_length=field_length, iterations=iterations)
    root = cache_root(cache_dir) / "seamless"
    path = root / f"{key}.npz"
    if path.is_file():
        try:
            with np.load(path, allow_pickle=False) as data:
                uv, singular = data["uv"], data["singular"]
            if uv.shape == (mesh.n_faces, 3, 2) and singular.shape == (mesh.n_faces,):
                return uv, singular
        except (OSError, ValueError, KeyError):
            pass
    wp, wf = weld_smooth(mesh.positions, mesh.faces, mesh.normals)
    uv, singular = compute_seamless_uv(wp, wf, vertex_normals(wp, wf), density=density, field_length=field_length,
                                       iterations=iterations)
    root.mkdir(parents=True, exist_ok=True)
    check_writable_dir(root, what="cache directory")
    buf = io.BytesIO()
    np.savez(buf, uv=uv, singular=singular)
    atomic_write_bytes(path, buf.getvalue())
    return uv, singular


def seamless_mesh(mesh, *, density, cache_dir=None, field_length=FIELD_LENGTH, iterations=INVERSE_ITERATIONS):
    """``mesh`` with its uv replaced by the seamless coordinates (tiles), vertices split where corners differ.

    Faces keep their order (face groups stay valid); positions and normals are the mesh's own, so
    lighting, creases and outlines are unchanged.

    Examples
    --------
    >>> from renderer.meshes.shapes import torus_knot
    >>> m = torus_knot(segments=96, sides=12)
    >>> s = seamless_mesh(m, density=2.0)
    >>> s.n_faces == m.n_faces, len(s.positions) >= len(m.positions), s.notes[-1].split(":")[1].strip()[:12]
    (True, True, 'seamless uv ')
    """
    from renderer.meshes.mesh import Mesh

    uv, singular = seamless_uv(mesh, density=density, cache_dir=cache_dir, field_length=field_length,
                               iterations=iterations)
    corner = mesh.faces.reshape(-1)
    flat = uv.reshape(-1, 2)
    # corners of one vertex with the same whole turns carry bit-identical coordinates: one vertex each
    _, first, inverse = np.unique(np.column_stack([corner, flat.view(np.int64)]), axis=0, return_index=True,
                                  return_inverse=True)
    vertex = corner[first]
    name = next(iter(mesh.groups), "mesh")
    note = (f"{name}: seamless uv at {float(density):g} tiles per unit (renderer.meshes.seamless), "
            f"{int(singular.sum())} singular triangles of {len(singular)}")
    return Mesh(mesh.positions[vertex], mesh.normals[vertex], flat[first], inverse.reshape(-1).reshape(-1, 3),
                dict(mesh.groups), list(mesh.notes) + [note])
