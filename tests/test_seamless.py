"""The seamless mapping (renderer.meshes.seamless, ``[style].mapping = "seamless"``, the default).

What is checked: the coordinates step by whole tiles across every edge but at the singular triangles
(or turn by 180 degrees where the height's gradient flips), one density in tiles per unit on any mesh,
the atlas's handedness, rings along the height and around tubes, both solver paths (sparse LU and
multigrid), determinism and the cache, hard meshes, and that nothing is computed for a scene that
does not sample the atlas.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer.meshes.seamless as seamless
from renderer.meshes import build_mesh, load_mesh, sphere
from renderer.meshes.directions import weld_vertices
from renderer.meshes.mesh import vertex_normals
from renderer.meshes.primitives import box, torus
from renderer.meshes.shapes import blob, icosphere, torus_knot
from renderer.scene import effects, parse_scene


def _welded(mesh):
    p, f, _ = weld_vertices(mesh.positions, mesh.faces)
    return p, f, vertex_normals(p, f)


def _gradients(p, f, uv):
    """Per face the surface gradients of u and v (M, 2, 3): tiles per unit length, in the face's plane."""
    a, b, c = (p[f[:, k]] for k in range(3))
    e1, e2 = b - a, c - a
    g11, g12, g22 = (e1 * e1).sum(1), (e1 * e2).sum(1), (e2 * e2).sum(1)
    det = g11 * g22 - g12 ** 2
    out = np.empty((len(f), 2, 3))
    for k in range(2):
        d1, d2 = uv[:, 1, k] - uv[:, 0, k], uv[:, 2, k] - uv[:, 0, k]
        s = (g22 * d1 - g12 * d2) / det
        t = (g11 * d2 - g12 * d1) / det
        out[:, k] = s[:, None] * e1 + t[:, None] * e2
    return out


def _edge_agreement(f, uv, singular):
    """Share of interior edges (neither face singular) whose two faces agree up to whole tiles, or up to a
    half turn plus whole tiles, at both ends; and the number of such edges."""
    corners = {}
    for face, tri in enumerate(f):
        for k in range(3):
            i, j = tri[k], tri[(k + 1) % 3]
            corners.setdefault((min(i, j), max(i, j)), []).append((face, k, (k + 1) % 3, i < j))
    good = total = 0
    for pair in corners.values():
        if len(pair) != 2 or singular[pair[0][0]] or singular[pair[1][0]]:
            continue
        (fa, ia, ja, oa), (fb, ib, jb, ob) = pair
        ua = uv[fa, [ia, ja]] if oa else uv[fa, [ja, ia]]
        ub = uv[fb, [ib, jb]] if ob else uv[fb, [jb, ib]]
        shift, turn = ua - ub, ua + ub
        same = np.allclose(shift, np.round(shift), atol=1e-6) and np.allclose(shift[0], shift[1], atol=1e-6)
        half = np.allclose(turn, np.round(turn), atol=1e-6) and np.allclose(turn[0], turn[1], atol=1e-6)
        good += same or half
        total += 1
    return good / total, total


MESHES = {"sphere": lambda: sphere(48), "blob": lambda: blob(4), "torus knot": lambda: torus_knot(segments=128, sides=12),
          "teapot": lambda: load_mesh("teapot", tessellation=6)}


@pytest.mark.parametrize("name", MESHES)
def test_coordinates_step_by_whole_tiles_across_every_edge(name):
    p, f, n = _welded(MESHES[name]())
    uv, singular = seamless.compute_seamless_uv(p, f, n, density=2.0)
    share, edges = _edge_agreement(f, uv, singular)
    assert edges > 500 and share == 1.0, (share, edges)
    area = np.linalg.norm(np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]]), axis=1)
    # singular: at the poles of the height (the sphere's, the blob's tops), the teapot's knob and lid
    # (measured: sphere 0.57 %, blob 0.84 %, knot 0, teapot at tessellation 6 2.98 % of the area)
    assert area[singular].sum() / area.sum() < (0.04 if name == "teapot" else 0.015) and np.isfinite(uv).all()


def test_the_multigrid_path_keeps_the_coordinates_continuous(monkeypatch):
    """Above DIRECT_MAX unknowns the solves are multigrid conjugate gradients and LOBPCG, not one LU: the
    same guarantees (here forced on a small blob)."""
    monkeypatch.setattr(seamless, "DIRECT_MAX", 200)
    p, f, n = _welded(blob(4))
    uv, singular = seamless.compute_seamless_uv(p, f, n, density=2.0)
    assert seamless.compute_seamless_uv(p, f, n, density=2.0)[0].tobytes() == uv.tobytes()    # deterministic
    share, edges = _edge_agreement(f, uv, singular)
    assert share == 1.0 and singular.mean() < 0.02
    grad = np.linalg.norm(_gradients(p, f, uv)[~singular], axis=2)
    assert np.allclose(np.median(grad, axis=0), 2.0, rtol=(0.3, 0.15)), np.median(grad, axis=0)


@pytest.mark.parametrize("name, density", [("sphere", 2.0), ("blob", 2.0), ("torus knot", 2.0), ("sphere", 5.0)])
def test_one_density_in_tiles_per_unit(name, density):
    """|grad u| and |grad v| (tiles per unit length of the unit-sphere-normalized mesh) stay at the density."""
    p, f, n = _welded(MESHES[name]())
    uv, singular = seamless.compute_seamless_uv(p, f, n, density=density)
    grad = np.linalg.norm(_gradients(p, f, uv)[~singular], axis=2)
    median = np.median(grad, axis=0)
    # v (across the rings) keeps the density; u (along them) may drift (ANISOTROPY: a ring keeps its tile
    # count instead of forking; measured: u 1.20x on the sphere)
    assert abs(median[1] / density - 1.0) < 0.15 and abs(median[0] / density - 1.0) < 0.3, median
    # no tile stretched: level 0 is never magnified more than 2x by the mapping (a squeezed tile is only minified)
    assert np.percentile(grad, 1, axis=0).min() > 0.5 * density, np.percentile(grad, 1, axis=0)


@pytest.mark.parametrize("name", ["sphere", "blob", "torus knot"])
def test_the_atlas_keeps_its_handedness(name):
    """u to the right of v seen from outside: (grad u x grad v) . N > 0, so a drawn atlas is never mirrored."""
    p, f, n = _welded(MESHES[name]())
    uv, singular = seamless.compute_seamless_uv(p, f, n, density=2.0)
    g = _gradients(p, f, uv)
    face_n = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])
    sign = np.einsum("ij,ij->i", np.cross(g[:, 0], g[:, 1]), face_n)[~singular]
    assert (sign > 0).mean() > 0.99


def test_rings_follow_the_height_on_a_sphere_and_go_around_a_tube():
    """On a sphere's sides v climbs straight up (grad v along the up axis projected); on a torus lying flat (a
    tube: the tube guide) v climbs around the tube and u runs along it, around the vertical axis."""
    p, f, n = _welded(sphere(48))
    uv, singular = seamless.compute_seamless_uv(p, f, n, density=2.0)
    g = _gradients(p, f, uv)
    centre = p[f].mean(1)
    up = np.array([0.0, 1.0, 0.0]) - centre * centre[:, 1:2] / (centre ** 2).sum(1, keepdims=True)
    side = (np.abs(centre[:, 1]) < 0.6) & ~singular
    cos = np.abs(np.einsum("ij,ij->i", g[side, 1], up[side])) / (np.linalg.norm(g[side, 1], axis=1)
                                                                  * np.linalg.norm(up[side], axis=1))
    assert np.median(cos) > 0.95, np.median(cos)

    p, f, n = _welded(torus(segments=64))
    uv, singular = seamless.compute_seamless_uv(p, f, n, density=2.0)
    g = _gradients(p, f, uv)
    centre = p[f].mean(1)
    around_axis = np.cross([0.0, 1.0, 0.0], centre)
    around_axis /= np.linalg.norm(around_axis, axis=1, keepdims=True)
    unit = g / np.linalg.norm(g, axis=2, keepdims=True)
    along_u = np.abs(np.einsum("ij,ij->i", unit[~singular, 0], around_axis[~singular]))
    along_v = np.abs(np.einsum("ij,ij->i", unit[~singular, 1], around_axis[~singular]))
    assert np.median(along_u) > 0.9 and np.median(along_v) < 0.2, (np.median(along_u), np.median(along_v))


def test_same_mesh_same_bytes_and_the_cache(tmp_path):
    m = blob(3)
    first, s1 = seamless.seamless_uv(m, density=2.0, cache_dir=tmp_path / "a")
    again, s2 = seamless.seamless_uv(m, density=2.0, cache_dir=tmp_path / "b")      # computed anew
    assert first.tobytes() == again.tobytes() and np.array_equal(s1, s2)
    files = list((tmp_path / "a" / "seamless").glob("*.npz"))
    assert len(files) == 1
    cached, _ = seamless.seamless_uv(m, density=2.0, cache_dir=tmp_path / "a")
    assert cached.tobytes() == first.tobytes()
    key = seamless.param_key(m.positions, m.faces, density=2.0)
    moved = m.positions.copy()
    moved[0, 0] += 1e-6
    assert key != seamless.param_key(moved, m.faces, density=2.0) != seamless.param_key(m.positions, m.faces,
                                                                                         density=3.0)
    files[0].write_bytes(b"not an npz")                      # a broken cache file is computed again
    assert seamless.seamless_uv(m, density=2.0, cache_dir=tmp_path / "a")[0].tobytes() == first.tobytes()


def _two_spheres():
    p, f = icosphere(3)
    return build_mesh(np.vstack([p * 0.5 - [0.6, 0, 0], p * 0.3 + [0.7, 0, 0]]), np.vstack([f, f + len(p)]))


HARD = {
    "flat box (normals straight up on top)": lambda: box(),
    "one triangle": lambda: build_mesh(np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]), np.array([[0, 1, 2]])),
    "triangle soup": lambda: build_mesh(np.random.default_rng(1).normal(size=(300, 3)), np.arange(300).reshape(-1, 3)),
    "two spheres of different size": _two_spheres,
    "non-manifold fan (four faces on one edge)": lambda: build_mesh(
        np.array([[0.0, 0, 0], [0, 1, 0], [1, 0, 0], [-1, 0, 0], [0, 0, 1], [0, 0, -1]]),
        np.array([[0, 1, 2], [0, 1, 3], [0, 1, 4], [0, 1, 5]])),
    "sliver-heavy strip": lambda: build_mesh(
        np.stack([np.repeat(np.linspace(0, 1, 200), 2), np.tile([0.0, 1e-4], 200), np.zeros(400)], 1),
        np.array([[2 * i, 2 * i + 2, 2 * i + 1] for i in range(199)] + [[2 * i + 1, 2 * i + 2, 2 * i + 3] for i in range(199)])),
}


@pytest.mark.parametrize("name", HARD)
def test_hard_meshes_get_finite_coordinates(name, tmp_path):
    m = HARD[name]()
    out = seamless.seamless_mesh(m, density=2.0, cache_dir=tmp_path)
    assert np.isfinite(out.uv).all() and out.n_faces == m.n_faces
    assert np.array_equal(out.positions[out.faces], m.positions[m.faces])      # same faces, same order
    assert np.array_equal(out.normals[out.faces], m.normals[m.faces])


def test_every_part_gets_the_density_not_only_the_largest():
    """Parts are normalized one by one (an eigenvector of the whole mesh would live on one part only)."""
    m = _two_spheres()
    p, f, n = _welded(m)
    uv, singular = seamless.compute_seamless_uv(p, f, n, density=2.0)
    grad = np.linalg.norm(_gradients(p, f, uv), axis=2)
    right = p[f].mean(1)[:, 0] > 0
    for part in (right, ~right):
        assert np.allclose(np.median(grad[part & ~singular], axis=0), 2.0, rtol=0.2)


def test_only_a_scene_that_samples_the_atlas_computes_it(renderer, gl_ctx, monkeypatch):
    calls = []
    real = seamless.compute_seamless_uv
    monkeypatch.setattr(seamless, "compute_seamless_uv", lambda *a, **k: calls.append(1) or real(*a, **k))
    mesh = blob(3)
    for style in ({"shader": "toon"}, {"shader": "basic"}, {"shader": "gooch"}, {"mode": "seed"},
                  {"mapping": "object"}, {"direction": "surface"}, {"direction": "screen"}):
        scene = parse_scene({"output": {"size": [64, 64]}, "style": style})
        assert "MAPPING_SEAMLESS" not in effects(scene)
        renderer.render(scene, mesh=mesh)
    assert calls == []
    default = parse_scene({"output": {"size": [64, 64]}})
    assert {"MAPPING_SEAMLESS", "MAPPING_LEVEL"} <= effects(default) and "MAPPING_OBJECT" not in effects(default)
    renderer.render(default, mesh=mesh)
    renderer.render(default.replace(**{"output.size": [96, 96]}), mesh=mesh)     # once per mesh and density
    assert calls == [1]
    renderer.render(default.replace(**{"style.stroke_density": 3.0}), mesh=mesh)
    assert calls == [1, 1]


def test_the_seamless_program_has_no_projection_code(renderer):
    fragment = renderer.sources(parse_scene({}))[1]
    code = "\n".join(line.split("//")[0] for line in fragment.splitlines())
    assert "mapping_uv()" in code and "return vUv;" in code
    assert "set_mapping(" not in code.split("void main()")[1] and "texture(uAtlasFine, c)" in code


@pytest.mark.parametrize("name", ["torus knot", "blob"])
def test_seamless_is_steadier_than_the_object_projections_under_a_turntable(renderer, gl_ctx, name):
    """Motion-compensated flicker (renderer.measure.crawl) of a short turntable at the project's 2-degree step,
    view-dependent shading off: the seamless default flickers at most 0.7x the object mapping's (measured at
    256², 4 frames: knot 0.0037 against 0.0075, blob 0.0035 against 0.0064)."""
    from renderer.measure.crawl import compensated_flicker, turntable_geometry

    mesh = torus_knot() if name == "torus knot" else blob(5)
    figures = {}
    for mapping in ("object", "seamless"):
        scene = parse_scene({"output": {"size": [256, 256]}, "style": {"mapping": mapping, "highlights": False}})
        frames, positions, masks, vps = zip(*turntable_geometry(renderer, scene, frames=4, degrees=8.0, mesh=mesh))
        figures[mapping] = compensated_flicker(frames, positions, masks, vps)
    assert figures["seamless"] < 0.7 * figures["object"], figures


def test_seamless_has_no_projection_seams_on_the_knot(renderer, gl_ctx):
    """Stroke-orientation jumps away from silhouettes and creases (renderer.measure.stroke_metrics.seam_share)
    at the bench's 768²: the seamless default against the box projection (measured 0.29 % against 17.05 %)."""
    from hatchgen.pixels import brightness
    from renderer.measure import stroke_metrics as sm

    mesh = torus_knot()
    share = {}
    for mapping in ("seamless", "uv"):
        scene = parse_scene({"output": {"size": [768, 768]}, "style": {"mapping": mapping}})
        image, g = brightness(renderer.render(scene, mesh=mesh)), renderer.gbuffer(scene, mesh=mesh)
        share[mapping] = sm.seam_share(image, g["mask"], lighting=g["lighting"], normal=g["normal"],
                                       position=g["position"], eye=g["eye"])["seam_share"]
    assert share["seamless"] < 0.1 * share["uv"] and share["seamless"] < 0.01, share


@pytest.mark.parametrize("suffix", [".glb", ".obj", ".ply"])
def test_the_uv_command_writes_the_seamless_coordinates_for_an_engine(tmp_path, suffix):
    import trimesh

    from renderer.cli import main

    out = tmp_path / f"teapot{suffix}"
    assert main(["uv", "teapot", "--out", str(out)]) == 0
    model = trimesh.load(out, force="mesh", process=False)
    expected = seamless.seamless_mesh(load_mesh("teapot"), density=2.0)
    assert len(model.faces) == expected.n_faces
    np.testing.assert_allclose(model.visual.uv[model.faces], expected.uv[expected.faces], atol=1e-5)
    np.testing.assert_allclose(model.vertices[model.faces], expected.positions[expected.faces], atol=1e-5)


@pytest.mark.parametrize("args, message", [
    (["teapot", "--out", "{d}/a.stl"], "--out: 'a.stl' is not a .glb/.obj/.ply file name (allowed: *.glb, *.obj, *.ply)"),
    (["teapot", "--density", "0", "--out", "{d}/a.obj"], "--density: 0.0 is out of range"),
    (["teapot", "--density", "nan", "--out", "{d}/a.obj"], "--density: nan is out of range"),
    (["{d}/missing.obj", "--out", "{d}/a.obj"], "MESH: "),
    (["teapot", "--out", "{d}/no/such/a.obj"], "--out: directory"),
])
def test_the_uv_command_rejects_bad_input(tmp_path, capsys, args, message):
    from renderer.cli import main

    code = main(["uv"] + [a.replace("{d}", str(tmp_path)) for a in args])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and message in err[0] and "Traceback" not in err[0], err
    assert not list(tmp_path.rglob("a.*"))


def test_a_level_top_gets_straight_strokes_and_a_crease_is_a_cut():
    """A finely meshed slab (a CAD-like part): its top has no height gradient. The crease to the sides is a
    cut (weld_smooth keeps crease splits), so the top is a part of its own whose field is its frame's fixed
    direction and whose stripes run straight (welded across the crease, the top took rings parallel to its
    edges with four singular points: the crease vertices' averaged normals pulled the field outward)."""
    import trimesh

    slab = trimesh.creation.box(extents=[2.0, 0.6, 2.0])
    for _ in range(4):
        slab = slab.subdivide()
    mesh = build_mesh(slab.vertices, slab.faces)
    wp, wf = seamless.weld_smooth(mesh.positions, mesh.faces, mesh.normals)
    top = mesh.normals[mesh.faces].mean(1)[:, 1] > 0.99
    assert not np.intersect1d(wf[top].ravel(), wf[~top].ravel()).size      # the top is its own part
    uv, singular = seamless.seamless_uv(mesh, density=2.0)
    g = _gradients(mesh.positions, mesh.faces, uv)[top & ~singular, 1]
    g /= np.linalg.norm(g, axis=1, keepdims=True)
    spread = np.degrees(np.arccos(np.clip(np.abs(g @ np.median(g, axis=0) / np.linalg.norm(np.median(g, axis=0))), 0, 1)))
    assert singular[top].mean() < 0.01 and np.percentile(spread, 95) < 10.0, (singular[top].mean(), np.percentile(spread, 95))
