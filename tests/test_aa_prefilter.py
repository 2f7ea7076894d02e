"""The edge AA pass's CPU prefilter (renderer.gpu.aa_prefilter): a superset of what the geometry stage keeps."""
from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from renderer.gpu import aa_edge
from renderer.gpu.aa_prefilter import edge_planes, silhouette_rows
from renderer.gpu.pipeline import Renderer, camera_setup
from renderer.meshes.load import load_mesh
from renderer.meshes.mesh import Mesh
from renderer.meshes.primitives import quad, sphere
from renderer.scene import parse_scene

SIZE = (160, 120)      # the rendered views
TWIN_SIZE = (1024, 768)   # the numpy twin of the geometry stage's test


def _scene(theta, phi, r, shader="toon", size=SIZE):
    return parse_scene({"style": {"shader": shader}, "output": {"size": list(size), "aa": "edge"},
                        "camera": {"theta": theta, "phi": phi, "r": r}})


def _views(seed, n):
    rng = np.random.default_rng(seed)
    return [_scene(rng.uniform(0.2, math.pi - 0.2), rng.uniform(0, 2 * math.pi), rng.uniform(2.2, 6.0))
            for _ in range(n)]


def _geometry_stage_keeps(positions, rows, setup, size=TWIN_SIZE):
    """What ``shaders/aa_edge.geom`` keeps, in float64: static rows and screen-space silhouettes, all in front."""
    p = np.asarray(positions, np.float32).astype(np.float64)
    clip = np.c_[p, np.ones(len(p))] @ setup["view_projection"].T
    px = (clip[:, :2] / clip[:, 3:] * 0.5 + 0.5) * np.array(size)
    o1, a, b, o2 = np.asarray(rows, np.int64).T
    front = (clip[np.asarray(rows, np.int64), 3] > 1e-6).all(axis=1)
    d = px[b] - px[a]
    length = np.linalg.norm(d, axis=1)
    n = np.c_[-d[:, 1], d[:, 0]] / np.maximum(length, 1e-300)[:, None]
    s1 = np.einsum("ij,ij->i", n, px[o1] - px[a])
    s2 = np.einsum("ij,ij->i", n, px[o2] - px[a])
    marked = (clip[o1] == clip[o2]).all(axis=1)
    return front & (length >= 1e-4) & (marked | (s1 * s2 > 0))


def _prefilter(planes, setup, size=TWIN_SIZE):
    scale = setup["projection"][1, 1] * size[1] / 2
    return silhouette_rows(planes, setup["eye"], pixels_per_unit=scale, margin_px=aa_edge.GRAZING_MARGIN * max(size))


def _rows(mesh, crease_angle=60.0):
    return aa_edge.feature_edges(mesh.positions, mesh.normals, mesh.faces, crease_angle=crease_angle)


def _bumpy_sphere():
    m = sphere(segments=48)
    rng = np.random.default_rng(5)
    return Mesh(m.positions * (1 + 0.04 * rng.standard_normal((len(m.positions), 1))), m.normals, m.uv, m.faces)


@pytest.mark.parametrize("name, share", [("teapot", 0.15), ("bumpy sphere", 0.5)])
def test_prefilter_is_a_superset_of_the_screen_space_silhouettes(name, share):
    mesh = load_mesh("teapot") if name == "teapot" else _bumpy_sphere()
    rows = _rows(mesh)
    planes = edge_planes(mesh.positions, rows)
    for scene in _views(11, 12):
        setup = camera_setup(scene.replace(**{"output.size": TWIN_SIZE}))
        gpu = _geometry_stage_keeps(mesh.positions, rows, setup)
        kept = _prefilter(planes, setup)
        assert not (gpu & ~kept).any(), np.flatnonzero(gpu & ~kept)[:5]
        # and it filters: beyond them it keeps only edges with a face near grazing, at most twice the silhouettes
        extra = kept & ~gpu
        assert kept.sum() < share * len(rows) and extra.sum() <= 2 * gpu.sum() + 10


def test_a_flat_sheet_has_no_silhouette_until_seen_edge_on():
    m = quad()                                       # two triangles in z = 0: four boundary rows, one diagonal
    rows = _rows(m)
    planes = edge_planes(m.positions, rows)
    boundary = rows[:, 0] == rows[:, 3]
    assert boundary.sum() == 4 and len(rows) == 5
    front = silhouette_rows(planes, np.array([0.2, 0.1, 3.0]), pixels_per_unit=500.0)
    assert front.tolist() == boundary.tolist()        # only the static rows: the sheet folds nowhere
    edge_on = silhouette_rows(planes, np.array([0.0, 3.0, 0.0]), pixels_per_unit=500.0)
    assert edge_on.all()                              # grazing: the geometry stage decides


def test_rows_with_degenerate_faces_are_kept():
    p = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, 1, 0], [2, 0, 0], [0.5, -1, 0]])
    f = np.array([[0, 1, 2], [1, 0, 3], [0, 4, 1]])  # face 1 has zero area (0, 1, 3 on a line)
    m = Mesh(p, np.tile([0.0, 0, 1], (5, 1)), np.zeros((5, 2)), f)
    rows = _rows(m)
    planes = edge_planes(m.positions, rows)
    kept = silhouette_rows(planes, np.array([0.3, 0.2, 4.0]), pixels_per_unit=500.0)
    assert kept.all()                                 # every row touches the zero-area face or is static


def _open_bowl():
    m = sphere(segments=32)
    keep = m.positions[m.faces].mean(axis=1)[:, 1] < 0.3     # the sphere cut open above y = 0.3: a boundary
    return Mesh(m.positions, m.normals, m.uv, m.faces[keep])


def _with_degenerate_faces():
    m = sphere(segments=24)
    f = np.r_[m.faces, [[0, 0, 1], [5, 6, 6], [10, 10, 10]]]  # faces with repeated vertices
    return Mesh(m.positions, m.normals, m.uv, f)


def _point():
    return Mesh(np.zeros((3, 3)), np.tile([0.0, 0, 1], (3, 1)), np.zeros((3, 2)), np.array([[0, 1, 2]]))


@pytest.mark.parametrize("name, make", [("teapot", lambda: load_mesh("teapot")), ("open bowl", _open_bowl),
                                        ("degenerate faces", _with_degenerate_faces), ("no edges", _point)])
def test_prefilter_draws_the_image_of_every_edge(gl_ctx, monkeypatch, name, make):
    mesh = make()
    views = _views(7, 4)
    images = {}
    real = aa_edge.EdgeResolve
    for prefilter in (False, True):
        monkeypatch.setattr(aa_edge, "EdgeResolve", functools.partial(real, prefilter=prefilter))
        with Renderer(gl_ctx) as r:
            images[prefilter] = [r.render(s, mesh=mesh) for s in views]
            plain = r.render(views[0].replace(**{"output.aa": "none"}), mesh=mesh)
    for k, (a, b) in enumerate(zip(images[False], images[True])):
        assert np.array_equal(a, b), (name, k, int((a != b).any(axis=-1).sum()))
    assert (images[True][0] != plain).any() == (name != "no edges")   # the pass did smooth edges
