"""Models as users bring them: crease-aware normals where a file brings none, and a default view
that never shows a model edge-on. Every mesh is made here (tests/models_shapes.py)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy import ndimage

import models_shapes as shapes
from hatchgen.errors import InputError
from renderer.gpu.edges import crease_edges
from renderer.meshes import build_mesh, load_mesh
from renderer.meshes.framing import VISIBLE_FRACTION, default_view, projected_fraction
from renderer.meshes.normals import CREASE_ANGLE, crease_normals
from renderer.scene import parse_scene

BIN = Path(sys.executable).parent
FLAT_SHAPES = ("cube", "extrusion", "cylinder")


def diffuse_scene(size=256, **changes):
    """Diffuse-only basic shading under a directional light (a flat face has one colour), no MSAA."""
    data = {"style": {"shader": "basic", "silhouettes": False, "highlights": False},
            "material": {"ambient": [0, 0, 0], "specular": [0, 0, 0], "diffuse": [1, 1, 1]},
            "light": {"directional": [0.6, 0.7, 0.4]}, "camera": {"theta": 1.0, "phi": 0.7, "r": 3.5},
            "output": {"size": [size, size], "samples": 0}}
    return parse_scene(data).replace(**changes) if changes else parse_scene(data)


def gray(image):
    return image.astype(np.float64).mean(axis=2)


def gradient_magnitude(g):
    gy, gx = np.gradient(g)
    return np.hypot(gx, gy)


def face_interiors(reference):
    """Pixels inside faces: covered, 4 px from the background, and the faceted render constant over 7x7."""
    window = ndimage.maximum_filter(reference, 7) - ndimage.minimum_filter(reference, 7)
    return (window < 0.5) & ndimage.binary_erosion(reference < 254, iterations=4)


def strong_edge_share(g, *, threshold=6.0):
    """Share of covered pixels (2 px inside) whose Sobel gradient exceeds ``threshold`` gray levels per pixel."""
    magnitude = np.hypot(ndimage.sobel(g, 1), ndimage.sobel(g, 0)) / 8.0
    inner = ndimage.binary_erosion(g < 254, iterations=2)
    return float((magnitude[inner] > threshold).mean())


def render_gray(renderer, scene, v, f, angle):
    return gray(renderer.render(scene, mesh=build_mesh(v, f, crease_angle=angle)))


# ---- flat faces shade flat ----------------------------------------------------------------------------------

@pytest.mark.parametrize("name", FLAT_SHAPES)
def test_flat_faces_shade_flat(renderer, gl_ctx, name):
    """Shared vertices, no normals: mean |gradient| <= 2 gray levels inside faces (smooth normals: far more)."""
    v, f = getattr(shapes, name)()
    scene = diffuse_scene()
    fp, ff, fn = shapes.faceted(v, f)
    inside = face_interiors(gray(renderer.render(scene, mesh=build_mesh(fp, ff, normals=fn))))
    assert inside.sum() > 2000
    creased = gradient_magnitude(render_gray(renderer, scene, v, f, CREASE_ANGLE))[inside].mean()
    smooth = gradient_magnitude(render_gray(renderer, scene, v, f, 180.0))[inside].mean()
    assert creased <= 2.0, f"{name}: mean |gradient| {creased:.2f} inside faces"
    assert smooth > 3.0, f"{name}: the smooth-normal render ({smooth:.2f}) should show the blob this test catches"


def test_cube_normals_are_its_face_normals():
    v, f = shapes.cube()
    mesh = build_mesh(v, f)
    assert len(mesh.positions) == 24                      # 8 corners x 3 faces
    face_n = np.cross(*(mesh.positions[mesh.faces[:, k]] - mesh.positions[mesh.faces[:, 0]] for k in (1, 2)))
    face_n /= np.linalg.norm(face_n, axis=1, keepdims=True)
    for k in range(3):
        np.testing.assert_allclose(mesh.normals[mesh.faces[:, k]], face_n, atol=1e-12)
    assert "creases above 60 degrees" in mesh.notes[-2] and "12 crease edges" in mesh.notes[-2]


# ---- smooth stays smooth ------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["icosphere", "blob"])
def test_smooth_stays_smooth(renderer, gl_ctx, name):
    """No more strong-edge pixels than with smooth normals (within 10 %); flat normals would show far more."""
    v, f = shapes.icosphere(2) if name == "icosphere" else shapes.blob()
    scene = diffuse_scene()
    creased = strong_edge_share(render_gray(renderer, scene, v, f, CREASE_ANGLE))
    smooth = strong_edge_share(render_gray(renderer, scene, v, f, 180.0))
    flat = strong_edge_share(render_gray(renderer, scene, v, f, 0.0))
    assert creased <= 1.10 * smooth, f"{name}: {creased:.4f} strong-edge pixels vs {smooth:.4f} smooth"
    assert flat > 1.5 * smooth, f"{name}: faceted {flat:.4f} vs smooth {smooth:.4f}: the measure must see facets"


def test_isolated_sharp_edges_split_nothing():
    """The blob has hundreds of edges sharper than the crease angle; only vertices whose fan they cut split."""
    v, f = shapes.blob()
    source, _, _, creases = crease_normals(v / 1.5, f, crease_angle=CREASE_ANGLE)
    assert creases > 100
    assert len(source) - len(v) < creases / 2


def test_one_sharp_edge_in_a_closed_fan_does_not_split_its_vertex():
    """A fan of 12 faces around a vertex, heights z = 4 t (1 - t) around the ring (t = k/12): the face normals
    turn gradually (under 12 degrees) except across one spoke (42 degrees). That lone sharp edge does not cut
    the closed fan into groups, so the centre vertex keeps one normal; more sharp spokes split it."""
    n = 12
    t = np.arange(n) / n
    ring = np.c_[np.cos(2 * np.pi * t), np.sin(2 * np.pi * t), 4.0 * t * (1 - t)]
    v = np.vstack([[0.0, 0.0, 0.6], ring])
    f = np.c_[np.zeros(n, int), 1 + np.arange(n), 1 + (np.arange(n) + 1) % n]
    source, _, _, creases = crease_normals(v, f, crease_angle=30.0)
    assert creases == 1 and np.count_nonzero(source == 0) == 1
    v[1 + n // 2, 2] += 1.5                                 # a spike on the far side: two more sharp spokes
    source, _, _, creases = crease_normals(v, f, crease_angle=30.0)
    assert creases >= 3 and np.count_nonzero(source == 0) >= 2


# ---- creases in every shader --------------------------------------------------------------------------------

def _tone_scene(**changes):
    base = {"style.outline": "hull", "style.outline_width": 2.0, "output.size": [192, 192], "output.samples": 0,
            "camera.theta": 1.0, "camera.phi": 0.7, "light.directional": [0.6, 0.7, 0.4]}
    return parse_scene({}).replace(**base, **changes)


@pytest.mark.parametrize("name", ["cube", "extrusion"])
def test_penink_tone_steps_at_the_crease(renderer, gl_ctx, name):
    """The pen-and-ink tone driver changes across each 90° crease within 2 px, with no band: every pixel whose
    lighting differs from the faceted model's by more than 0.01 is within 2 px of a crease."""
    v, f = getattr(shapes, name)()
    scene = _tone_scene()
    fp, ff, fn = shapes.faceted(v, f)
    reference = renderer.gbuffer(scene, mesh=build_mesh(fp, ff, normals=fn))
    normal = reference["normal"]
    jump = np.zeros(reference["mask"].shape, bool)
    for axis in (0, 1):
        step = np.abs(np.diff(normal, axis=axis)).max(axis=2) > 0.1
        jump |= np.pad(step, [(0, 1), (0, 0)] if axis == 0 else [(0, 0), (0, 1)])
        jump |= np.pad(step, [(1, 0), (0, 0)] if axis == 0 else [(0, 0), (1, 0)])
    near_crease = ndimage.binary_dilation(jump | ~reference["mask"], iterations=2)
    for angle, expect_band in ((CREASE_ANGLE, False), (180.0, True)):
        g = renderer.gbuffer(scene.replace(**{"mesh.crease_angle": angle}), mesh=build_mesh(v, f, crease_angle=angle))
        off = np.abs(g["lighting"] - reference["lighting"]) > 0.01
        far = off & ~near_crease & reference["mask"]
        if expect_band:
            assert far.sum() > 500, "smooth normals should show the gradient band this test catches"
        else:
            assert not far.any(), f"{name}: {int(far.sum())} pixels off the faceted tone away from creases"


@pytest.mark.parametrize("name", ["cube", "extrusion"])
def test_penink_hull_and_crease_lines_match_a_model_with_split_normals(renderer, gl_ctx, name):
    """Pen-and-ink with the hull outline and crease lines: the shared-vertex model draws the same frame as the
    same model with its face normals written in the file."""
    v, f = getattr(shapes, name)()
    fp, ff, fn = shapes.faceted(v, f)
    for mapping in ("object", "seamless"):
        scene = _tone_scene(**{"style.mapping": mapping})
        creased = renderer.render(scene, mesh=build_mesh(v, f)).astype(int)
        split = renderer.render(scene, mesh=build_mesh(fp, ff, normals=fn)).astype(int)
        smooth = renderer.render(scene, mesh=build_mesh(v, f, crease_angle=180.0)).astype(int)
        if mapping == "object":
            np.testing.assert_array_equal(creased, split)      # the same frame, outline and crease lines included
        else:
            # the same seamless uv per face, shifted by other whole tiles per chart for the upload
            # (Mesh.uv_for_upload: the charts differ where the vertices are split): float32 rounding only
            diff = np.abs(creased - split).max(axis=2)
            assert diff.max() <= 1 and (diff > 0).mean() < 1e-3, (diff.max(), (diff > 0).sum())
        assert np.abs(smooth - split).max(axis=2).mean() > 5.0  # smooth normals draw another (measured 18.9, 12.5)


@pytest.mark.parametrize("name", FLAT_SHAPES)
def test_crease_lines_are_the_same_edges_before_and_after_the_split(name):
    v, f = getattr(shapes, name)()
    mesh = build_mesh(v, f)
    shared = build_mesh(v, f, crease_angle=180.0)
    def segments(m):
        s = np.round(crease_edges(m.positions, m.faces, crease_angle=60.0), 6)
        return sorted(map(tuple, np.sort(s.reshape(-1, 2, 3), axis=1).reshape(-1, 6).tolist()))
    assert segments(mesh) == segments(shared) and len(segments(mesh)) > 0


# ---- what the file brings is kept; seams and parts stay -----------------------------------------------------

def test_file_normals_are_used_as_they_are(tmp_path):
    from test_meshes import CUBE_F, CUBE_V, write_obj

    corner = (np.array(CUBE_V, float) - 0.5) / np.linalg.norm(np.array(CUBE_V, float) - 0.5, axis=1, keepdims=True)
    path = write_obj(tmp_path / "smooth_cube.obj", CUBE_V, CUBE_F, normals=corner.tolist())
    mesh = load_mesh(path)
    assert not any("crease" in n for n in mesh.notes)
    # box uv splits the vertices by side, but every copy keeps the file's (diagonal) normal
    assert len(np.unique(np.round(mesh.normals, 9), axis=0)) == 8
    assert np.abs(np.abs(mesh.normals) - 1 / np.sqrt(3)).max() < 1e-9


def test_normals_computed_ignores_smooth_file_normals(tmp_path, renderer, gl_ctx):
    """[mesh].normals = "computed": a file whose normals smooth its creases away (one vn per shared vertex,
    as fandisk.obj of trimesh's test models) is creased like a file without normals."""
    from test_meshes import CUBE_F, CUBE_V, write_obj

    corner = (np.array(CUBE_V, float) - 0.5) / np.linalg.norm(np.array(CUBE_V, float) - 0.5, axis=1, keepdims=True)
    path = write_obj(tmp_path / "smooth_cube.obj", CUBE_V, CUBE_F, normals=corner.tolist())
    mesh = load_mesh(path, normals="computed")
    assert "ignored the file's normals" in mesh.notes[0]
    assert np.abs(np.abs(mesh.normals).max(axis=1) - 1.0).max() < 1e-12       # axis-aligned face normals
    scene = diffuse_scene(**{"mesh.source": str(path), "mesh.normals": "computed"})
    computed = gray(renderer.render(scene))
    kept = gray(renderer.render(scene.replace(**{"mesh.normals": "file"})))
    v, f = shapes.cube()
    fp, ff, fn = shapes.faceted(v, f)
    inside = face_interiors(gray(renderer.render(scene, mesh=build_mesh(fp, ff, normals=fn))))
    assert gradient_magnitude(computed)[inside].mean() <= 2.0 < gradient_magnitude(kept)[inside].mean()
    with pytest.raises(InputError, match=r"^\[mesh\]\.normals: 'auto' is not a valid choice \(allowed: file, computed\)$"):
        parse_scene({"mesh": {"normals": "auto"}})


def test_uv_seams_and_parts_are_not_merged_and_stay_smooth():
    """A sphere cut in two parts along a meridian seam, each part with its own vertices and uv: no vertex is
    merged (parts and uv intact) and the normals on both sides of the seam agree (smooth across it)."""
    v, f = shapes.icosphere(3)
    right = v[f].mean(axis=1)[:, 0] >= 0
    parts = [f[right], f[~right]]
    positions, faces, uvs, groups, start = [], [], [], {}, 0
    for k, part in enumerate(parts):
        used, local = np.unique(part, return_inverse=True)
        positions.append(v[used])
        uvs.append(np.c_[np.full(len(used), float(k)), v[used][:, 1]])
        faces.append(local.reshape(-1, 3) + sum(len(p) for p in positions[:-1]))
        groups[f"half{k}"] = np.arange(start, start + len(part))
        start += len(part)
    positions, uv = np.vstack(positions), np.vstack(uvs)
    mesh = build_mesh(positions, np.vstack(faces), uv=uv, groups=groups)
    assert len(mesh.positions) == len(positions)            # nothing split, nothing merged
    np.testing.assert_array_equal(mesh.uv, uv)
    assert set(mesh.groups) == {"half0", "half1"}
    key = np.round(mesh.positions, 9)
    _, ids, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    seam = counts[ids.reshape(-1)] == 2
    assert seam.sum() > 20
    order = np.lexsort(key[seam].T)
    pairs = mesh.normals[seam][order].reshape(-1, 2, 3)
    np.testing.assert_allclose(pairs[:, 0], pairs[:, 1], atol=1e-12)
    np.testing.assert_allclose(np.einsum("ij,ij->i", mesh.normals, mesh.positions), 1.0, atol=0.02)


def test_triangle_soup_is_smoothed_and_creased():
    """STL-style soup (no shared vertices): a sphere comes out smooth, a cube flat."""
    v, f = shapes.icosphere(3)
    soup = build_mesh(v[f].reshape(-1, 3), np.arange(3 * len(f)).reshape(-1, 3))
    np.testing.assert_allclose(np.einsum("ij,ij->i", soup.normals, soup.positions), 1.0, atol=0.01)
    v, f = shapes.cube()
    cube = build_mesh(v[f].reshape(-1, 3), np.arange(3 * len(f)).reshape(-1, 3))
    assert np.abs(np.abs(cube.normals).max(axis=1) - 1.0).max() < 1e-12


def test_inconsistent_winding_and_non_manifold_edges():
    """Faces wound against their neighbours still give smooth normals, each in its own face's winding; an edge
    shared by three faces and a bowtie vertex give unit normals."""
    v, f = shapes.icosphere(3)
    flipped = f.copy()
    flipped[::3] = flipped[::3][:, [0, 2, 1]]
    mesh = build_mesh(v, flipped)
    face_n = np.cross(*(mesh.positions[mesh.faces[:, k]] - mesh.positions[mesh.faces[:, 0]] for k in (1, 2)))
    for k in range(3):
        n = mesh.normals[mesh.faces[:, k]]
        assert (np.einsum("ij,ij->i", n, face_n) > 0).all()
        np.testing.assert_allclose(np.abs(np.einsum("ij,ij->i", n, mesh.positions[mesh.faces[:, k]])), 1.0, atol=0.02)
    fin = np.array([[0, 0, 0], [1, 0, 0], [0.5, 1, 0], [0.5, -0.5, 0.8], [0.5, -0.5, -0.8], [2, 0, 0], [2, 1, 1]], float)
    mesh = build_mesh(fin, np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4], [1, 5, 6]]))
    np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0)


@pytest.mark.parametrize("value", [-1, 180.5, "sixty", True, float("nan")])
def test_bad_crease_angle_is_one_line(value):
    with pytest.raises(InputError) as info:
        parse_scene({"mesh": {"crease_angle": value}})
    message = str(info.value)
    assert message.startswith("[mesh].crease_angle: ") and "0.0, 180.0" in message and "\n" not in message


def test_bad_crease_angle_on_the_command_line(tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text("[mesh]\ncrease_angle = 400\n")
    res = subprocess.run([str(BIN / "hatchrender"), "render", str(scene), "--out", str(tmp_path / "o.png")],
                         capture_output=True, text=True)
    assert res.returncode == 2 and not (tmp_path / "o.png").exists()
    assert res.stderr.strip().count("\n") == 0 and "[mesh].crease_angle" in res.stderr and "180" in res.stderr


# ---- planar models are seen ---------------------------------------------------------------------------------

PLANAR = ["xy", "yz", "xz", "star"]


def _planar(name):
    return shapes.flat_figure() if name == "star" else shapes.quad(name)


def _coverage(image):
    return float((np.abs(image.astype(int) - 255).max(axis=2) > 8).mean())


@pytest.mark.parametrize("name", PLANAR)
def test_planar_models_are_seen_at_the_default_camera(renderer, gl_ctx, name):
    """Coverage >= 10 % at the default camera; the note says so whenever the camera was turned."""
    v, f = _planar(name)
    mesh = build_mesh(v, f)
    scene = parse_scene({"output": {"size": [128, 128]}, "style": {"shader": "basic"}})
    image = renderer.render(scene, mesh=mesh)
    turned = [n for n in renderer.notes if n.startswith("camera: the default view")]
    seen = float(projected_fraction(mesh.positions, mesh.faces, np.array([np.sin(1.2), np.cos(1.2), 0.0]))[0])
    assert _coverage(image) >= 0.10, f"{name}: coverage {_coverage(image):.3f}"
    assert len(turned) == (1 if seen < VISIBLE_FRACTION else 0), (name, seen, renderer.notes)
    if name in ("xy", "xz", "star"):
        assert turned and "turned to look from" in turned[0] and turned[0].count("\n") == 0


@pytest.mark.parametrize("name", PLANAR)
def test_a_given_camera_is_obeyed(renderer, gl_ctx, name):
    """The same camera written in the scene (or set by a flag) is never turned."""
    v, f = _planar(name)
    mesh = build_mesh(v, f)
    given = parse_scene({"output": {"size": [128, 128]}, "style": {"shader": "basic"},
                         "camera": {"theta": 1.2, "phi": 0.0}})
    assert not given.camera.auto
    image = renderer.render(given, mesh=mesh)
    assert not any(n.startswith("camera:") for n in renderer.notes)
    flag = parse_scene({"output": {"size": [128, 128]}, "style": {"shader": "basic"}}).replace(**{"camera.r": 3.5})
    assert not flag.camera.auto
    np.testing.assert_array_equal(renderer.render(flag, mesh=mesh), image)
    if name == "xy":
        assert _coverage(image) < 0.02              # edge-on, as asked


def test_cli_prints_the_note_and_obeys_theta(tmp_path):
    from test_meshes import write_obj

    v, f = shapes.quad("xy")
    obj = write_obj(tmp_path / "plane.obj", v.tolist(), f.tolist())
    out = tmp_path / "o.png"
    base = [str(BIN / "hatchrender"), "render", "--mesh", str(obj), "--shader", "basic", "--size", "96x96",
            "--samples", "0", "--out", str(out)]
    res = subprocess.run(base, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    notes = [ln for ln in res.stderr.splitlines() if "camera: the default view" in ln]
    assert len(notes) == 1 and "from +z" in notes[0]
    res = subprocess.run(base + ["--theta", "1.2"], capture_output=True, text=True)
    assert res.returncode == 0 and "camera: the default view" not in res.stderr


def test_built_in_models_are_not_turned():
    for name in ("teapot", "sphere", "torus"):
        mesh = load_mesh(name, tessellation=6)
        assert default_view(mesh.positions, mesh.faces, theta=1.2, phi=0.0) is None
        assert not any("crease" in n for n in mesh.notes)


def test_closed_models_are_never_turned():
    """A cube is at 0.85 of its bounding circle or more from every direction (a closed surface counts twice)."""
    v, f = shapes.cube()
    mesh = build_mesh(v, f)
    rng = np.random.default_rng(1)
    d = rng.standard_normal((200, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    assert projected_fraction(mesh.positions, mesh.faces, d).min() >= 0.849
    slab = build_mesh(v * [1.0, 0.02, 1.0], f)            # a thin closed slab lying in y = 0 is turned to +-y
    view = default_view(slab.positions, slab.faces, theta=1.5707963, phi=0.0)
    assert view is not None and view["axis"] in ("+y", "-y")


def test_normal_split_benchmark_rows():
    from renderer.bench.costs import normal_split_scaling

    rows = normal_split_scaling(segments=(8, 16), repeats=1)
    assert [(r["config"], r["x"]) for r in rows] == [("shared", 48), ("soup", 48), ("shared", 224), ("soup", 224)]
    assert all(r[k] > 0 for r in rows for k in ("ms", "cpu_ms", "build_ms", "with_normals_ms", "view_ms"))
