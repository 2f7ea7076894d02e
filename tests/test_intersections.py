"""Where mesh parts pierce each other (renderer.meshes.intersections) and edge AA drawing those curves."""
from __future__ import annotations

import numpy as np

from renderer.gpu import aa_edge
from renderer.meshes.intersections import part_crossings, triangle_crossings
from renderer.meshes.primitives import quad, sphere


def _sphere_and_plane(height):
    """A unit UV sphere (group 0) and a 3 x 3 plane y = height through it (group 1), as one face list."""
    ball, plane = sphere(48), quad(half_size=1.5, axis="y")
    positions = np.concatenate([ball.positions, plane.positions + [0.0, height, 0.0]])
    faces = np.concatenate([ball.faces, plane.faces + len(ball.positions)])
    group = np.r_[np.zeros(len(ball.faces), int), np.ones(len(plane.faces), int)]
    return positions, faces, group


def test_sphere_cut_by_a_plane_gives_its_circle():
    height = 0.3
    positions, faces, group = _sphere_and_plane(height)
    segments = part_crossings(positions, faces, group)
    ends = segments.reshape(-1, 3)
    radius = np.sqrt(1.0 - height ** 2)
    assert np.abs(ends[:, 1] - height).max() < 1e-9                       # on the plane
    assert np.abs(np.linalg.norm(ends[:, [0, 2]], axis=1) - radius).max() < 0.01   # on the sphere (48 segments)
    length = np.linalg.norm(segments[:, 1] - segments[:, 0], axis=1).sum()
    assert abs(length - 2 * np.pi * radius) < 0.01 * 2 * np.pi * radius    # the whole circle, once


def test_parts_that_do_not_meet_and_one_group_give_nothing():
    positions, faces, group = _sphere_and_plane(1.2)                        # the plane passes above the sphere
    assert part_crossings(positions, faces, group).shape == (0, 2, 3)
    positions, faces, group = _sphere_and_plane(0.3)
    assert part_crossings(positions, faces, np.zeros_like(group)).shape == (0, 2, 3)


def test_touching_and_coplanar_triangles_do_not_cross():
    a = np.array([[[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]])
    beside = np.array([[[2.0, 0, 0], [3, 0, 0], [2, 1, 0]]])               # same plane, apart
    above = a + [0.0, 0.0, 0.5]                                               # parallel
    corner = np.array([[[1.0, 0, 0], [2, 0, 1], [2, 0, -1]]])               # meets a at one vertex only
    _, hit = triangle_crossings(np.repeat(a, 3, axis=0), np.concatenate([beside, above, corner]))
    assert hit.tolist() == [False, False, False]


def test_teapot_crossings_are_where_spout_and_handle_enter_the_body(renderer):
    from renderer.bench.sweep import base_scene

    mesh = renderer.mesh(base_scene(size=64))
    group = np.zeros(mesh.n_faces, int)
    for k, members in enumerate(mesh.groups.values()):
        group[members] = k
    segments = part_crossings(mesh.positions, mesh.faces, group)
    assert len(segments) > 50
    for part in ("spout", "handle"):                                          # each pierces the body
        own = mesh.positions[mesh.faces[mesh.groups[part]]].reshape(-1, 3)
        lo, hi = own.min(axis=0) - 1e-9, own.max(axis=0) + 1e-9
        inside = ((segments >= lo) & (segments <= hi)).all(axis=(1, 2))
        assert inside.sum() > 20, part
    lid = mesh.positions[mesh.faces[mesh.groups["lid"]]].reshape(-1, 3)
    assert (segments.reshape(-1, 3)[:, 1] < lid[:, 1].min()).all()            # none on the lid


def test_edge_aa_smooths_the_crossing_curve(renderer, monkeypatch):
    """Pixels along a sphere-plane crossing: none changed without the crossing lines, some with them."""
    from renderer.meshes.mesh import Mesh
    from renderer.scene import parse_scene

    positions, faces, group = _sphere_and_plane(0.0)
    ball = sphere(48)
    normals = np.concatenate([ball.normals, np.tile([0.0, 1.0, 0.0], (4, 1))])
    mesh = Mesh(positions, normals, np.zeros((len(positions), 2)), faces,
                {"ball": np.flatnonzero(group == 0), "plane": np.flatnonzero(group == 1)})
    scene = parse_scene({"style": {"shader": "basic"}, "output": {"size": [96, 96], "aa": "edge", "samples": 4},
                         "camera": {"theta": 1.1, "r": 4.0}})
    with_lines = renderer.render(scene, mesh=mesh).astype(int)
    plain = renderer.render(scene.replace(**{"output.aa": "none"}), mesh=mesh).astype(int)
    monkeypatch.setattr(aa_edge, "part_crossings", lambda *a, **k: np.zeros((0, 2, 3)))
    renderer.forget(mesh)
    without = renderer.render(scene, mesh=mesh).astype(int)
    changed_by_lines = np.abs(with_lines - without).sum(axis=-1) > 0
    assert changed_by_lines.sum() > 40                                        # along the curve where they cross
    assert (np.abs(with_lines - plain).sum(axis=-1) > 0).sum() > changed_by_lines.sum()
