"""Meshes: the Mesh type, cleanup of bad input files, fallback uv, normalization, primitives, limits."""
from __future__ import annotations


import numpy as np
import pytest

from hatchgen.errors import InputError
from renderer.meshes import Mesh, build_mesh, load_mesh, quad, sphere, torus
from renderer.meshes.mesh import chart_labels, reduce_uv, vertex_normals
from renderer.meshes.uv import box_uv

CUBE_V = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
CUBE_F = [(1, 3, 2), (1, 2, 0), (5, 6, 7), (5, 4, 6), (1, 4, 5), (1, 0, 4), (3, 7, 6), (3, 6, 2), (1, 5, 7),
          (1, 7, 3), (0, 2, 6), (0, 6, 4)]  # 0-based, outward


def write_obj(path, vertices, faces, normals=None, uvs=None):
    lines = [f"v {x!r} {y!r} {z!r}" for x, y, z in vertices]
    lines += [f"vn {x!r} {y!r} {z!r}" for x, y, z in (normals or [])]
    lines += [f"vt {u!r} {v!r}" for u, v in (uvs or [])]
    for face in faces:
        if normals and uvs:
            lines.append("f " + " ".join(f"{i + 1}/{i + 1}/{i + 1}" for i in face))
        elif normals:
            lines.append("f " + " ".join(f"{i + 1}//{i + 1}" for i in face))
        elif uvs:
            lines.append("f " + " ".join(f"{i + 1}/{i + 1}" for i in face))
        else:
            lines.append("f " + " ".join(str(i + 1) for i in face))
    path.write_text("\n".join(lines) + "\n")
    return path


def assert_clean(mesh):
    assert np.isfinite(mesh.positions).all() and np.isfinite(mesh.normals).all() and np.isfinite(mesh.uv).all()
    np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-12)
    assert np.linalg.norm(mesh.positions, axis=1).max() == pytest.approx(1.0, abs=1e-12)
    assert mesh.faces.min() >= 0 and mesh.faces.max() < len(mesh.positions)


# ---- the Mesh type and upload arrays ------------------------------------------------------------------------

def test_vertex_and_index_arrays():
    mesh = quad(half_size=1.0, repeats=3.0)
    data = mesh.vertex_array()
    assert data.shape == (4, 8) and data.dtype == np.float32
    np.testing.assert_array_equal(data[:, :3], mesh.positions.astype(np.float32))
    np.testing.assert_array_equal(data[:, 3:6], mesh.normals.astype(np.float32))
    np.testing.assert_array_equal(data[:, 6:], mesh.uv.astype(np.float32))
    indices = mesh.index_array()
    assert indices.dtype == np.uint32 and indices.shape == (6,)
    assert indices.reshape(-1, 3).tolist() == mesh.faces.tolist()


def test_mesh_rejects_bad_shapes():
    with pytest.raises(ValueError, match="shapes"):
        Mesh(np.zeros((3, 3)), np.zeros((2, 3)), np.zeros((3, 2)), np.array([[0, 1, 2]]))
    with pytest.raises(ValueError, match="indices"):
        Mesh(np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 2)), np.array([[0, 1, 3]]))


@pytest.mark.parametrize("offset", [1e4, 1e5, 1e6])
def test_uv_far_from_origin_reduced_per_chart(offset):
    """uv near 1e6 cast straight to float32 is quantized to 1/16 (1e6 needs 20 of float32's 24 bits): a stroke
    texture of 256 texels per repeat loses all detail (error up to 0.031 of a repeat = 8 texels). Shifting each chart by an integer
    in float64 keeps the error at float32 rounding of numbers in [0, 2) (~1e-7), and REPEAT makes it identical."""
    base = quad(half_size=1.0, repeats=1.0)
    second = quad(half_size=1.0, repeats=1.0)
    positions = np.vstack([base.positions, second.positions + [3.0, 0, 0]])
    uv = np.vstack([base.uv + offset + 0.123456789, second.uv - offset - 0.5])
    faces = np.vstack([base.faces, second.faces + 4])
    mesh = Mesh(positions, np.vstack([base.normals, second.normals]), uv, faces)
    dense = offset + np.linspace(0.0, 1.0, 4097)  # uv values inside one repeat near the offset
    naive_error = np.abs(dense.astype(np.float32).astype(np.float64) - dense).max()
    half_ulp = 2.0 ** (np.floor(np.log2(offset)) - 24)  # 2.4e-4 at 1e4, 3.1e-2 at 1e6
    reduced = mesh.vertex_array()[:, 6:].astype(np.float64)
    error = np.abs(((reduced - uv) + 0.5) % 1.0 - 0.5).max()  # equal modulo integers
    assert reduced.min() >= 0.0 and reduced.max() <= 2.0
    assert error < 1.2e-7
    assert naive_error > 0.9 * half_ulp  # measured: the float32 cast alone loses this much
    # the shift is an integer per chart
    shift = uv - mesh.uv_for_upload()
    assert np.array_equal(shift, np.round(shift))
    assert len(np.unique(chart_labels(mesh.faces, len(positions)))) == 2


def test_reduce_uv_handles_negative_offsets():
    out = reduce_uv(np.array([[-1e6 - 0.75, 3.25], [-1e6 - 0.25, 3.5]]), np.array([0, 0]))
    assert out.tolist() == [[0.25, 0.25], [0.75, 0.5]]


# ---- build_mesh cleanup -------------------------------------------------------------------------------------

def test_zero_nan_and_nonunit_normals_in_a_file(tmp_path):
    """Naive use of file normals: the zero normal normalizes to NaN (a black/NaN pixel), the non-unit one
    over-brightens diffuse by its length (x3 here)."""
    normals = [(0, 0, 0), (float("nan"), 0, 1), (0, 0, 3), (0, 0, 1)]
    path = write_obj(tmp_path / "n.obj", [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)], [(0, 1, 2), (1, 3, 2)],
                     normals=normals)
    with np.errstate(invalid="ignore"):
        naive = np.array(normals) / np.linalg.norm(normals, axis=1, keepdims=True)
    assert np.isnan(naive[:2]).all(axis=1).any()
    mesh = load_mesh(path)
    assert_clean(mesh)
    assert np.allclose(mesh.normals, [0, 0, 1])
    assert any("replaced 2 zero-length or NaN normals" in n for n in mesh.notes)
    assert any("renormalized 1 non-unit" in n for n in mesh.notes)


def test_zero_area_sliver_and_duplicated_vertices(tmp_path):
    """Zero-area faces (repeated index, collinear points) are dropped and counted; a sliver (aspect 1e-6) is
    kept with a finite normal; duplicated vertices stay (no welding). Naive area-weighted normals of a
    vertex used only by a zero-area face are 0 -> NaN after normalizing."""
    vertices = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (2, 0, 0), (3, 0, 0), (1, 0, 0), (0, 1, 0), (0.5, 1e-6, 0)]
    faces = [(0, 1, 2), (0, 0, 1), (0, 3, 4), (5, 3, 6), (0, 1, 7)]
    path = write_obj(tmp_path / "d.obj", vertices, faces)
    v = np.array(vertices, dtype=float)
    naive = np.cross(v[3] - v[0], v[4] - v[0])  # the collinear face's normal: its vertices 3, 4 get 0/0
    assert np.linalg.norm(naive) == 0.0
    mesh = load_mesh(path)
    assert_clean(mesh)
    assert mesh.n_faces == 3  # (0,0,1) and the collinear (0,3,4) dropped; sliver (0,1,7) kept
    assert any("dropped 2 degenerate" in n for n in mesh.notes)
    assert len(mesh.positions) >= 7  # the duplicated (1,0,0) and (0,1,0) are kept apart


def test_nan_and_inf_vertices_rejected(tmp_path):
    for bad in ("nan", "inf", "-inf"):
        path = tmp_path / f"bad_{bad}.obj"
        path.write_text(f"v 0 0 0\nv 1 0 {bad}\nv 0 1 0\nf 1 2 3\n")
        with pytest.raises(InputError, match="NaN or inf coordinates") as info:
            load_mesh(path)
        assert path.name in str(info.value) and "#1" in str(info.value)


@pytest.mark.parametrize(
    "name, content, problem",
    [
        ("empty.obj", b"", "is empty"),
        ("garbage.obj", b"\x00\x01 not a mesh at all\n", "no triangle faces"),
        ("points.obj", b"v 0 0 0\nv 1 0 0\n", "no triangle faces"),
        ("past.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "cannot be parsed|indexes vertex|outside"),
        ("trunc.stl", b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0", "cannot be parsed|no triangle faces"),
        ("garbage.glb", b"glTF\x02\x00\x00\x00garbage", "cannot be parsed|no triangle faces"),
        ("garbage.ply", b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nend_header\n\x00", "cannot be parsed|no triangle faces"),
    ],
)
def test_bad_files_are_input_errors(tmp_path, name, content, problem):
    path = tmp_path / name
    path.write_bytes(content)
    with pytest.raises(InputError, match=problem) as info:
        load_mesh(path)
    assert name in str(info.value)


def test_missing_and_unknown(tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        load_mesh(tmp_path / "nope.obj")
    with pytest.raises(InputError, match="unknown extension"):
        load_mesh(tmp_path / "mesh.fbx")
    (tmp_path / "folder.obj").mkdir()
    with pytest.raises(InputError, match="not a file"):
        load_mesh(tmp_path / "folder.obj")


def test_relative_path_uses_base_dir(tmp_path):
    write_obj(tmp_path / "tri.obj", [(0, 0, 0), (1, 0, 0), (0, 1, 0)], [(0, 1, 2)])
    mesh = load_mesh("tri.obj", base_dir=tmp_path)
    assert mesh.n_faces == 1  # one triangle is a valid mesh
    assert_clean(mesh)


def test_size_limits(tmp_path, monkeypatch):
    from renderer.meshes import load

    path = write_obj(tmp_path / "c.obj", CUBE_V, CUBE_F)
    monkeypatch.setattr(load, "MAX_FILE_BYTES", 10)
    with pytest.raises(InputError, match="MiB"):
        load_mesh(path)
    monkeypatch.setattr(load, "MAX_FILE_BYTES", 2**30)
    monkeypatch.setattr(load, "MAX_FACES", 5)
    with pytest.raises(InputError, match="up to 5"):
        load_mesh(path)


def test_file_uv_and_normals_kept(tmp_path):
    verts = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]
    path = write_obj(tmp_path / "t.obj", verts, [(0, 1, 2)], normals=[(0, 0.6, 0.8)] * 3,
                     uvs=[(5.0, 6.0), (5.5, 6.0), (5.0, 6.5)])
    mesh = load_mesh(path)
    assert np.allclose(mesh.normals, [0, 0.6, 0.8])  # the file's (valid) normals win over computed ones
    assert mesh.uv.tolist() == [[5.0, 6.0], [5.5, 6.0], [5.0, 6.5]]
    assert not any("box projection" in n for n in mesh.notes)


@pytest.mark.parametrize("ext", ["obj", "ply", "stl", "glb", "off"])
def test_formats_roundtrip_through_trimesh(tmp_path, ext):
    import trimesh

    source = trimesh.creation.icosphere(subdivisions=2, radius=7.0).apply_translation([10, 0, 0])
    path = tmp_path / f"s.{ext}"
    source.export(path)
    mesh = load_mesh(path)
    assert_clean(mesh)
    assert mesh.n_faces == len(source.faces)
    assert any("unit bounding sphere" in n for n in mesh.notes)


def test_scene_of_several_geometries_keeps_groups(tmp_path):
    import trimesh

    scene = trimesh.Scene()
    scene.add_geometry(trimesh.creation.box(), geom_name="crate")
    scene.add_geometry(trimesh.creation.icosphere(subdivisions=1), geom_name="ball",
                       transform=trimesh.transformations.translation_matrix([3, 0, 0]))
    path = tmp_path / "scene.glb"
    scene.export(path)
    mesh = load_mesh(path)
    assert sorted(mesh.groups) == ["ball", "crate"]
    assert len(mesh.groups["crate"]) == 12 and len(mesh.groups["ball"]) == 80
    ball = np.unique(mesh.faces[mesh.groups["ball"]])
    assert mesh.positions[ball, 0].mean() > 0.3  # the transform was applied


@pytest.mark.parametrize("factor", [1e-8, 1e8])
def test_scaled_meshes_normalize_the_same(tmp_path, factor):
    """Normalizing in float32 (naive) leaves ~1e-7 relative error and at 1e-8 the zero-area threshold of an
    absolute epsilon would drop every face; float64 and a relative test give the same mesh."""
    rng = np.random.default_rng(1)
    vertices = rng.uniform(-1, 1, (40, 3)) + [5, 0, 0]
    faces = rng.integers(0, 40, (60, 3))
    faces = faces[(faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2])]
    reference = build_mesh(vertices, faces)
    scaled = build_mesh(vertices * factor, faces)
    assert scaled.n_faces == reference.n_faces
    np.testing.assert_allclose(scaled.positions, reference.positions, rtol=0, atol=1e-12)
    np.testing.assert_allclose(scaled.normals, reference.normals, rtol=0, atol=1e-9)
    np.testing.assert_allclose(scaled.uv, reference.uv, rtol=0, atol=1e-12)
    if factor < 1:
        a, b, c = (vertices[faces[:, k]] * factor for k in range(3))
        assert (np.linalg.norm(np.cross(b - a, c - a), axis=1) < 1e-12).all()  # an absolute area test drops all
    naive = (vertices * factor).astype(np.float32)
    naive = (naive - naive.mean(0)) / np.float32(factor)
    assert np.abs(naive - (vertices - vertices.mean(0))).max() > 1e-8


def test_vertex_normals_never_zero():
    """Two faces with opposite winding share vertices: the naive area-weighted sum is exactly 0 -> NaN."""
    positions = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    faces = np.array([[0, 1, 2], [0, 2, 1]])
    normals = vertex_normals(positions, faces)
    assert np.isfinite(normals).all() and np.allclose(np.abs(normals[:, 2]), 1.0)


def test_box_uv_splits_vertices_and_keeps_face_order():
    mesh = build_mesh(np.array(CUBE_V, dtype=float), np.array(CUBE_F))
    assert len(mesh.positions) == 24  # 8 corners x 3 sides each
    assert mesh.n_faces == 12
    # within a face the projection is one axis: uv varies only across the two in-plane axes
    span = np.ptp(mesh.uv[mesh.faces], axis=1)
    assert (span > 0).all()
    positions, normals, uv, faces = box_uv(mesh.positions, mesh.normals, mesh.faces, repeats_per_unit=1.0)
    assert faces.shape == mesh.faces.shape and np.isfinite(uv).all()


def test_primitives_exact():
    s = sphere(32)
    assert_clean(s)
    np.testing.assert_allclose(s.normals, s.positions, atol=1e-12)
    a, b, c = (s.positions[s.faces[:, k]] for k in range(3))
    area = np.linalg.norm(np.cross(b - a, c - a), axis=1)
    assert area.min() > 0  # no zero-area pole triangles
    assert (np.einsum("ij,ij->i", np.cross(b - a, c - a), a + b + c) > 0).all()  # counter-clockwise outside
    t = torus(segments=32)
    assert_clean(t)
    assert quad().normals.tolist() == [[0.0, 0.0, 1.0]] * 4
    with pytest.raises(InputError, match="segments"):
        sphere(2)


def test_builtin_names():
    for name in ("teapot", "sphere", "torus"):
        mesh = load_mesh(name, tessellation=4)
        assert_clean(mesh)


@pytest.mark.slow
def test_two_million_triangles_vectorized():
    """2M faces through build_mesh (with the crease-aware normals: the file brings none) + upload arrays, finite
    and of the right shape (the cost against triangle count is measured in bench/bench_normals.py)."""
    s = 1000
    u, v = np.meshgrid(np.linspace(0, 1, s + 1), np.linspace(0, 1, s + 1), indexing="ij")
    positions = np.stack([u.ravel(), v.ravel(), 0.1 * np.sin(6 * u.ravel())], 1)
    from renderer.meshes.primitives import grid_faces

    faces = grid_faces(s, s)
    assert len(faces) == 2_000_000
    mesh = build_mesh(positions, faces, uv=np.stack([u.ravel(), v.ravel()], 1))
    data, indices = mesh.vertex_array(), mesh.index_array()
    assert data.shape == (len(positions), 8) and indices.shape == (6_000_000,)
    assert np.isfinite(data).all()


def test_obj_faces_referencing_missing_texture_coordinates_are_rejected(tmp_path):
    """trimesh silently drops uv indices past the vt list (found by an external review): now bad input."""
    import pytest

    from hatchgen.errors import InputError
    from renderer.meshes import load_mesh

    verts = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\n"
    (tmp_path / "missing.obj").write_text(verts + "f 1/2/1 2/3/1 3/4/1\n")
    (tmp_path / "past.obj").write_text(verts + "vt 0 0\nvt 1 0\nf 1/1/1 2/2/1 3/3/1\n")
    (tmp_path / "ok.obj").write_text(verts + "vt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\nf -3/-3 -2/-2 -1/-1\nf 1//1 2//1 3//1\n")
    with pytest.raises(InputError, match="texture coordinate 2 of 0"):
        load_mesh(str(tmp_path / "missing.obj"))
    with pytest.raises(InputError, match="texture coordinate 3 of 2"):
        load_mesh(str(tmp_path / "past.obj"))
    assert load_mesh(str(tmp_path / "ok.obj")).faces.shape[1] == 3
