"""The Mesh data type and the float64 cleanup every mesh goes through.

A :class:`Mesh` is plain numpy data: float64 positions, unit normals and uv,
integer triangle indices, named face groups and a list of notes saying what
was done to the input (the CLI prints them). :func:`build_mesh` validates raw
arrays, drops degenerate faces, repairs normals and normalizes the mesh to a
unit bounding sphere, all vectorized (no Python loop over faces).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hatchgen.errors import InputError

__all__ = [
    "Mesh",
    "build_mesh",
    "safe_normalize",
    "face_normals",
    "vertex_normals",
    "normalize_to_unit_sphere",
    "chart_labels",
    "reduce_uv",
    "orient_faces",
]

#: squared length below which a vector counts as zero (the GLSL guard uses the same value)
ZERO_LENGTH2 = 1e-24
#: a face is degenerate when |e1 x e2| <= DEGENERATE_REL * (longest edge)^2 (after normalization)
DEGENERATE_REL = 1e-14
#: ... or when twice its area is below this absolute floor (the mesh fits a unit sphere)
DEGENERATE_ABS = 1e-30


def safe_normalize(v, fallback):
    """``v / |v|`` where ``|v|^2 > 1e-24``, else ``fallback`` (float64, broadcasting).

    Examples
    --------
    >>> safe_normalize(np.array([[3.0, 0, 4], [0, 0, 0]]), np.array([0.0, 1, 0]))
    array([[0.6, 0. , 0.8],
           [0. , 1. , 0. ]])
    """
    v = np.asarray(v, dtype=np.float64)
    fallback = np.asarray(fallback, dtype=np.float64)
    shape = np.broadcast_shapes(v.shape, fallback.shape)
    v, fallback = np.broadcast_to(v, shape), np.broadcast_to(fallback, shape)
    length2 = np.einsum("...i,...i->...", v, v)
    ok = np.isfinite(length2) & (length2 > ZERO_LENGTH2)
    with np.errstate(invalid="ignore", divide="ignore"):
        unit = v / np.sqrt(np.where(ok, length2, 1.0))[..., None]
    return np.where(ok[..., None], unit, fallback)


def face_normals(positions, faces):
    """Unnormalized face normals ``(b - a) x (c - a)`` (length = twice the area).

    Examples
    --------
    >>> face_normals(np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]), np.array([[0, 1, 2]]))
    array([[0., 0., 1.]])
    """
    a, b, c = (positions[faces[:, k]] for k in range(3))
    return np.cross(b - a, c - a)


def vertex_normals(positions, faces):
    """Area-weighted unit vertex normals; never zero or NaN.

    A vertex whose weighted sum cancels takes the unit normal of one of its
    faces; a vertex on no face gets +Y.

    Examples
    --------
    >>> p = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> vertex_normals(p, np.array([[0, 1, 2]]))
    array([[0., 0., 1.],
           [0., 0., 1.],
           [0., 0., 1.]])
    """
    n_vertices = len(positions)
    weighted = face_normals(positions, faces)
    summed = np.zeros((n_vertices, 3))
    for k in range(3):
        _bincount_add(summed, faces[:, k], weighted)
    one_face = np.tile([0.0, 1.0, 0.0], (n_vertices, 1))
    unit_face = safe_normalize(weighted, np.array([0.0, 1.0, 0.0]))
    for k in range(3):
        one_face[faces[:, k]] = unit_face
    return safe_normalize(summed, one_face)


def _bincount_add(out, index, values):
    for axis in range(out.shape[1]):
        out[:, axis] += np.bincount(index, weights=values[:, axis], minlength=len(out))


def normalize_to_unit_sphere(positions):
    """Centre on the bounding-box centre and scale so the farthest vertex is at 1.

    Returns ``(positions, centre, scale)`` with ``new = (old - centre) * scale``;
    computed in float64, so a mesh scaled by 1e-8 or 1e8 comes out the same.

    Examples
    --------
    >>> p, centre, scale = normalize_to_unit_sphere(np.array([[2.0, 0, 0], [4, 0, 0]]))
    >>> p.tolist(), centre.tolist(), scale
    ([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]], [3.0, 0.0, 0.0], 1.0)
    """
    positions = np.asarray(positions, dtype=np.float64)
    centre = 0.5 * (positions.min(axis=0) + positions.max(axis=0))
    offset = positions - centre
    # scale the offsets to O(1) before squaring so 1e-200 or 1e200 meshes neither underflow nor overflow
    extent = np.abs(offset).max()
    if not np.isfinite(extent) or extent <= 0.0:
        raise InputError(f"mesh: bounding box of extent {extent!r} is empty (allowed: a mesh with nonzero size)")
    offset = offset / extent
    radius = np.sqrt(np.einsum("ij,ij->i", offset, offset).max())
    scale = 1.0 / (radius * extent)
    return offset / radius, centre, float(scale)


def chart_labels(faces, n_vertices):
    """Label each vertex with its connected component (chart) over ``faces``.

    Examples
    --------
    >>> chart_labels(np.array([[0, 1, 2], [3, 4, 5]]), 6).tolist()
    [0, 0, 0, 1, 1, 1]
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    faces = np.asarray(faces, dtype=np.int64)
    rows = np.concatenate([faces[:, 0], faces[:, 1]])
    cols = np.concatenate([faces[:, 1], faces[:, 2]])
    graph = coo_matrix((np.ones(len(rows), dtype=np.int8), (rows, cols)), shape=(n_vertices, n_vertices))
    _, labels = connected_components(graph, directed=False)
    return labels


def reduce_uv(uv, labels):
    """Shift each chart's uv by the integer floor of its minimum (float64).

    An integer shift leaves a REPEAT-wrapped texture identical, and brings uv
    near 1e6 back to [0, chart extent) before the float32 cast.

    Examples
    --------
    >>> reduce_uv(np.array([[1e6 + 0.25, -3.5], [1e6 + 0.75, -3.0]]), np.array([0, 0])).tolist()
    [[0.25, 0.5], [0.75, 1.0]]
    """
    uv = np.asarray(uv, dtype=np.float64)
    n_charts = int(labels.max()) + 1 if len(labels) else 0
    low = np.full((n_charts, 2), np.inf)
    np.minimum.at(low, labels, uv)
    return uv - np.floor(low)[labels]


@dataclass
class Mesh:
    """A triangle mesh: float64 vertex data, int faces, named face groups, notes.

    Attributes
    ----------
    positions : ndarray (N, 3) float64
    normals : ndarray (N, 3) float64, unit length
    uv : ndarray (N, 2) float64
    faces : ndarray (M, 3) int64, counter-clockwise seen from outside
    groups : dict of str -> ndarray of face indices
    notes : list of str, what was done to the input

    Examples
    --------
    >>> from renderer.meshes.primitives import quad
    >>> m = quad()
    >>> m.vertex_array().shape, m.vertex_array().dtype, m.index_array().dtype
    ((4, 8), dtype('float32'), dtype('uint32'))
    """

    positions: np.ndarray
    normals: np.ndarray
    uv: np.ndarray
    faces: np.ndarray
    groups: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)

    def __post_init__(self):
        self.positions = np.ascontiguousarray(self.positions, dtype=np.float64)
        self.normals = np.ascontiguousarray(self.normals, dtype=np.float64)
        self.uv = np.ascontiguousarray(self.uv, dtype=np.float64)
        self.faces = np.ascontiguousarray(self.faces, dtype=np.int64)
        n = len(self.positions)
        if self.positions.shape != (n, 3) or self.normals.shape != (n, 3) or self.uv.shape != (n, 2):
            raise ValueError(
                f"Mesh: shapes positions {self.positions.shape}, normals {self.normals.shape}, "
                f"uv {self.uv.shape} do not match (N,3), (N,3), (N,2)"
            )
        if self.faces.ndim != 2 or self.faces.shape[1] != 3:
            raise ValueError(f"Mesh: faces shape {self.faces.shape} is not (M, 3)")
        if len(self.faces) and (self.faces.min() < 0 or self.faces.max() >= n):
            raise ValueError(f"Mesh: face indices outside 0..{n - 1}")
        if not self.groups:
            self.groups = {"mesh": np.arange(len(self.faces))}

    @property
    def n_faces(self) -> int:
        return len(self.faces)

    def uv_for_upload(self):
        """uv with each connected chart shifted by an integer (float64), see :func:`reduce_uv`."""
        if len(self.faces) == 0:
            return self.uv.copy()
        return reduce_uv(self.uv, chart_labels(self.faces, len(self.positions)))

    def vertex_array(self):
        """Interleaved float32 ``(N, 8)``: position xyz, normal xyz, uv (chart-reduced)."""
        data = np.empty((len(self.positions), 8), dtype=np.float32)
        data[:, 0:3] = self.positions
        data[:, 3:6] = self.normals
        data[:, 6:8] = self.uv_for_upload()
        return data

    def index_array(self):
        """Face indices flattened to ``(M*3,)`` uint32."""
        return np.ascontiguousarray(self.faces.reshape(-1), dtype=np.uint32)


def build_mesh(positions, faces, *, normals=None, uv=None, groups=None, name="mesh", uv_fallback=True,
               crease_angle=None):
    """Validate raw arrays and return a clean, unit-sphere-normalized :class:`Mesh`.

    Steps (each one that changes something adds a note): reject non-finite
    coordinates and bad indices; drop degenerate faces and unreferenced
    vertices; centre and scale to a unit bounding sphere (float64); keep the
    given normals where finite and nonzero (renormalized), else compute
    crease-aware ones (:func:`renderer.meshes.normals.crease_normals`: smooth
    groups split where faces meet at more than ``crease_angle`` degrees,
    default :data:`renderer.meshes.normals.CREASE_ANGLE`); without uv, use the
    box projection of :func:`renderer.meshes.uv.box_uv`.

    Examples
    --------
    >>> p = np.array([[0.0, 0, 0], [2, 0, 0], [0, 2, 0], [1, 1, 0]])
    >>> m = build_mesh(p, np.array([[0, 1, 2], [0, 3, 3]]), name="demo.obj")
    >>> m.n_faces, len(m.positions)
    (1, 3)
    >>> print(m.notes[0])
    demo.obj: dropped 1 degenerate (zero-area) face of 2
    """
    positions, faces = _checked_arrays(positions, faces, name)
    notes = []
    groups = {"mesh": np.arange(len(faces))} if groups is None else dict(groups)
    faces, groups = _drop_degenerate(positions, faces, groups, name, notes)
    positions, faces, normals, uv = _drop_unreferenced(positions, faces, normals, uv, name, notes)
    positions, centre, scale = normalize_to_unit_sphere(positions)
    notes.append(
        f"{name}: centred (bounding-box centre {_fmt(centre)}) and scaled by {scale:.6g} to a unit bounding sphere"
    )
    normals, valid = _given_normals(normals, len(positions), name, notes)
    if not valid.all():  # the file's normals are used as they are; the others are computed, split at creases
        positions, normals, uv, faces, note = _crease_split(positions, normals, valid, uv, faces, crease_angle, name)
        notes.append(note)
    if uv is None or not np.isfinite(np.asarray(uv, dtype=np.float64)).all():
        if uv is not None:
            notes.append(f"{name}: uv contained NaN or inf, ignored")
        if not uv_fallback:
            raise InputError(f"{name}: no usable uv (allowed: finite uv per vertex)")
        from renderer.meshes.uv import box_uv

        positions, normals, uv, faces = box_uv(positions, normals, faces)
        notes.append(f"{name}: no uv in the input, used the box projection by dominant normal axis (uv.box_uv)")
    return Mesh(positions, normals, np.asarray(uv, dtype=np.float64), faces, groups, notes)


def _checked_arrays(positions, faces, name):
    """``(positions float64, faces int64)``, or InputError: shapes, integer indices in range, finite coordinates."""
    positions = np.asarray(positions, dtype=np.float64)
    faces = np.asarray(faces)
    if positions.ndim != 2 or positions.shape[1] != 3 or len(positions) == 0:
        raise InputError(f"{name}: vertex array of shape {positions.shape} has no vertices (allowed: (N, 3), N >= 1)")
    if faces.ndim != 2 or faces.shape[1] != 3 or len(faces) == 0:
        raise InputError(f"{name}: {len(faces) if faces.ndim else 0} faces (allowed: a mesh with triangle faces)")
    if not np.issubdtype(faces.dtype, np.integer):
        raise InputError(f"{name}: face indices of type {faces.dtype} (allowed: integers)")
    faces = faces.astype(np.int64)
    bad = ~np.isfinite(positions).all(axis=1)
    if bad.any():
        first = int(np.flatnonzero(bad)[0])
        raise InputError(
            f"{name}: {int(bad.sum())} vertices with NaN or inf coordinates, first #{first} = "
            f"{positions[first].tolist()} (allowed: finite coordinates)"
        )
    if faces.min() < 0 or faces.max() >= len(positions):
        raise InputError(
            f"{name}: face index {int(faces.max()) if faces.max() >= len(positions) else int(faces.min())} "
            f"outside the {len(positions)} vertices (allowed: 0..{len(positions) - 1})"
        )
    return positions, faces


def _drop_degenerate(positions, faces, groups, name, notes):
    """Faces of zero area removed (InputError when all are), groups renumbered."""
    keep = ~_degenerate(positions, faces)
    if keep.all():
        return faces, groups
    dropped = int((~keep).sum())
    if dropped == len(faces):
        raise InputError(f"{name}: all {len(faces)} faces are degenerate (zero area) (allowed: a mesh with area)")
    notes.append(f"{name}: dropped {dropped} degenerate (zero-area) face{'s' if dropped > 1 else ''} of {len(faces)}")
    new_index = np.cumsum(keep) - 1
    groups = {k: new_index[v[keep[v]]] for k, v in groups.items()}
    return faces[keep], {k: v for k, v in groups.items() if len(v)}


def _drop_unreferenced(positions, faces, normals, uv, name, notes):
    """Vertices no face uses removed, with their normals and uv."""
    used = np.zeros(len(positions), dtype=bool)
    used[faces.reshape(-1)] = True
    if used.all():
        return positions, faces, normals, uv
    remap = np.cumsum(used) - 1
    notes.append(f"{name}: removed {int((~used).sum())} unreferenced vertices")
    return (positions[used], remap[faces], None if normals is None else np.asarray(normals)[used],
            None if uv is None else np.asarray(uv)[used])


def _given_normals(normals, count, name, notes):
    """``(unit normals, valid)``: the given normals renormalized where finite and nonzero (zero elsewhere)."""
    if normals is None:
        return np.zeros((count, 3)), np.zeros(count, dtype=bool)
    normals = np.asarray(normals, dtype=np.float64)
    length2 = np.einsum("ij,ij->i", normals, normals)
    valid = np.isfinite(length2) & (length2 > ZERO_LENGTH2)
    if valid.any() and not valid.all():
        notes.append(f"{name}: replaced {int((~valid).sum())} zero-length or NaN normals by computed ones")
    if (np.abs(length2[valid] - 1.0) > 1e-6).any():
        notes.append(f"{name}: renormalized {int((np.abs(length2[valid] - 1.0) > 1e-6).sum())} non-unit normals")
    return safe_normalize(np.where(valid[:, None], normals, 0.0), np.zeros(3)), valid


def _crease_split(positions, normals, valid, uv, faces, crease_angle, name):
    """Computed normals for the vertices without valid ones, split at creases; ``(..., note)``."""
    from renderer.meshes.normals import CREASE_ANGLE, crease_normals

    angle = CREASE_ANGLE if crease_angle is None else float(crease_angle)
    source, computed, faces, creases = crease_normals(positions, faces, crease_angle=angle,
                                                      keep=valid if valid.any() else None)
    normals = np.where(valid[source][:, None], normals[source], computed)
    uv = None if uv is None else np.asarray(uv)[source]
    added = len(source) - len(valid)
    what = "no normals in the input" if not valid.any() else f"{int((~valid).sum())} vertices without normals"
    split = (f"{creases} crease edges, {added} vertices split there" if creases else "smooth (no edge sharper)")
    return positions[source], normals, uv, faces, (
        f"{name}: {what}, computed vertex normals with creases above {angle:g} degrees "
        f"([mesh].crease_angle): {split}")


def _degenerate(positions, faces):
    repeated = (faces[:, 0] == faces[:, 1]) | (faces[:, 1] == faces[:, 2]) | (faces[:, 0] == faces[:, 2])
    # measure in normalized units so the test is scale invariant
    centre = 0.5 * (positions.min(axis=0) + positions.max(axis=0))
    extent = np.abs(positions - centre).max()
    p = (positions - centre) / (extent if extent > 0 else 1.0)
    a, b, c = (p[faces[:, k]] for k in range(3))
    cross = np.cross(b - a, c - a)
    twice_area = np.sqrt(np.einsum("ij,ij->i", cross, cross))
    longest2 = np.maximum.reduce([np.einsum("ij,ij->i", e, e) for e in (b - a, c - b, a - c)])
    return repeated | (twice_area <= np.maximum(DEGENERATE_REL * longest2, DEGENERATE_ABS))


def _fmt(vector):
    return "(" + ", ".join(f"{x:.6g}" for x in vector) + ")"


def orient_faces(positions, normals, faces):
    """Reverse the winding of faces whose geometric normal opposes their vertex normals.

    Returns ``(faces, n_flipped)``; afterwards every face is counter-clockwise
    seen from the side its normals point to.

    Examples
    --------
    >>> p = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> n = np.tile([0.0, 0, 1], (3, 1))
    >>> f, flipped = orient_faces(p, n, np.array([[0, 2, 1]]))
    >>> f.tolist(), flipped
    ([[0, 1, 2]], 1)
    """
    faces = np.asarray(faces, dtype=np.int64)
    geometric = face_normals(positions, faces)
    mean_normal = normals[faces].sum(axis=1)
    wrong = np.einsum("ij,ij->i", geometric, mean_normal) < 0
    out = faces.copy()
    out[wrong] = out[wrong][:, [0, 2, 1]]
    return out, int(wrong.sum())
