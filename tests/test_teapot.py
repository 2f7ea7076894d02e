"""The Newell teapot: parsing, groups, normals at the collapsed patch corners, orientation."""
from __future__ import annotations

import numpy as np
import pytest

from hatchgen.errors import InputError
from renderer.meshes.teapot import TEAPOT_GROUPS, TEAPOT_PATH, _outward_signs, bezier_patch, read_bpt, teapot


@pytest.fixture(scope="module")
def pot():
    return teapot(16)


def test_sizes_and_uv(pot):
    """Per-patch vertices, uv = patch parameters in [0, 1]^2; collapsed-edge triangles dropped."""
    assert pot.positions.shape == (32 * 17 * 17, 3)
    assert pot.faces.shape == (32 * 16 * 16 * 2 - 8 * 16, 3)  # 8 patches lose one triangle per edge cell
    assert pot.uv.min() == 0.0 and pot.uv.max() == 1.0
    radius = np.linalg.norm(pot.positions, axis=1).max()
    assert radius == pytest.approx(1.0, abs=1e-12)


def test_no_zero_or_nan_normals_at_collapsed_corners(pot):
    """Naive du x dv is exactly 0 on the knob top and bottom centre edges: normalizing gives NaN there
    (16 vertices per collapsed patch edge, 128 in all at tessellation 16)."""
    control = read_bpt()
    t = np.linspace(0, 1, 17)
    _, du, dv = bezier_patch(control, t, t)
    naive = np.linalg.norm(np.cross(du, dv), axis=-1)
    assert (naive < 1e-12).sum() >= 8 * 17  # the degenerate corners exist: 0/0 or noise-direction normals
    assert np.isfinite(pot.normals).all()
    np.testing.assert_allclose(np.linalg.norm(pot.normals, axis=1), 1.0, atol=1e-12)
    top = pot.positions[:, 1] >= pot.positions[:, 1].max() - 1e-12
    bottom = pot.positions[:, 1] <= pot.positions[:, 1].min() + 1e-12
    assert top.sum() >= 4 * 17 and bottom.sum() >= 4 * 17
    assert (pot.normals[top] @ [0, 1, 0]).min() > 0.999999  # knob top faces up
    assert (pot.normals[bottom] @ [0, -1, 0]).min() > 0.999999  # bottom centre faces down


def test_normals_outward(pot):
    """Naive du x dv points *into* the pot for every patch of this data; dot(normal, radial) > 0 on the body."""
    per_patch = 17 * 17
    body = np.concatenate([np.arange(p * per_patch, (p + 1) * per_patch) for p in range(4, 12)])
    radial = pot.positions[body] * [1, 0, 1]
    assert (np.einsum("ij,ij->i", pot.normals[body], radial) > 0).all()
    centre = pot.positions.mean(axis=0)
    body_vertices = np.unique(pot.faces[pot.groups["body"]])
    outward = np.einsum("ij,ij->i", pot.normals[body_vertices], pot.positions[body_vertices] - centre) > 0
    assert outward.mean() > 0.85
    # the naive analytic normal is inward on the body: the orientation step had work to do
    control = read_bpt()
    _, du, dv = bezier_patch(control[4:12], np.array([0.5]), np.array([0.5]))
    naive = np.cross(du, dv)[:, 0, 0]
    assert (naive[:, 0] * control[4:12, 5, 0] + naive[:, 1] * control[4:12, 5, 1] < 0).all()


def test_faces_wound_like_normals(pot):
    a, b, c = (pot.positions[pot.faces[:, k]] for k in range(3))
    geometric = np.cross(b - a, c - a)
    mean_normal = pot.normals[pot.faces].sum(axis=1)
    assert (np.einsum("ij,ij->i", geometric, mean_normal) > 0).mean() > 0.999


def test_orientation_fixes_flipped_patches():
    """Flip patches by transposing their control grid (du x dv changes sign): the ray-parity test
    must report the opposite sign for exactly those, so outward normals stay outward."""
    control = read_bpt()
    signs = _outward_signs(control)
    flipped = control.copy()
    chosen = [0, 5, 13, 18, 21, 30]
    flipped[chosen] = flipped[chosen].reshape(-1, 4, 4, 3).transpose(0, 2, 1, 3).reshape(-1, 16, 3)
    signs_flipped = _outward_signs(flipped)
    expected = signs.copy()
    expected[chosen] *= -1
    np.testing.assert_array_equal(signs_flipped, expected)


def test_groups_match_geometry(pot):
    """Groups from the standard patch ranges; check them against where the parts are (Y up)."""
    assert sorted(pot.groups) == ["body", "handle", "lid", "spout"]
    total = np.concatenate(list(pot.groups.values()))
    assert np.array_equal(np.sort(total), np.arange(len(pot.faces)))
    centroid = {k: pot.positions[np.unique(pot.faces[v])].mean(axis=0) for k, v in pot.groups.items()}
    assert centroid["handle"][0] < -0.5 and centroid["spout"][0] > 0.5
    assert centroid["lid"][1] > centroid["body"][1] + 0.3
    control = read_bpt()
    assert control[TEAPOT_GROUPS["handle"], :, 0].max() <= -1.5
    assert control[TEAPOT_GROUPS["spout"], :, 0].min() >= 1.7


def test_normals_match_across_seams_within_a_group(pot):
    """Coincident vertices of neighbouring patches get the same analytic normal (within a group:
    the handle and spout pierce the body, so there a shared point has two legit normals)."""
    for name, faces in pot.groups.items():
        vertices = np.unique(pot.faces[faces])
        key = np.round(pot.positions[vertices] * 1e7).astype(np.int64)
        _, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
        inverse = inverse.reshape(-1)
        first = np.full(counts.size, -1)
        first[inverse[::-1]] = np.arange(len(vertices))[::-1]
        dots = np.einsum("ij,ij->i", pot.normals[vertices], pot.normals[vertices[first[inverse]]])
        shared = counts[inverse] > 1
        assert shared.sum() > 50, name
        assert dots[shared].min() > 0.999, name


@pytest.mark.parametrize(
    "text, problem",
    [
        ("", "not a patch count"),
        ("two\n", "not a patch count"),
        ("1\n3 3\n" + "0 0 0\n" * 15, "data lines"),
        ("1\n4 4\n" + "0 0 0\n" * 16, "bicubic"),
        ("1\n3 3\n" + "0 0 0\n" * 15 + "0 nan 0\n", "three finite numbers"),
        ("1\n3 3\n" + "0 0 0\n" * 15 + "0 0\n", "three finite numbers"),
    ],
)
def test_malformed_bpt(tmp_path, text, problem):
    path = tmp_path / "bad.bpt"
    path.write_text(text)
    with pytest.raises(InputError, match=problem) as info:
        read_bpt(path)
    assert str(path) in str(info.value)


def test_tessellation_validated():
    with pytest.raises(InputError, match="tessellation"):
        teapot(0)
    assert teapot(1).faces.shape == (32 * 2 - 8, 3)
    assert TEAPOT_PATH.is_file()
