"""Issue 16: one stroke scale on every mesh whatever its uv, no seams without uv, strokes along a surface field.

The test meshes are made here (renderer.meshes.shapes): the reference sphere, the sphere with its uv
scaled by 0.05 and by 20, with a stretched uv, with a colour-texture-style atlas uv (one chart per
part in one tile), a displaced scan-like blob without uv and a torus knot without uv.
"""
from __future__ import annotations

import numpy as np
import pytest

from hatchgen.errors import InputError
from renderer.measure import stroke_metrics as sm
from hatchgen.pixels import brightness
from renderer.measure import tonecurve as tc
from renderer.meshes import load_mesh, sphere
from renderer.meshes.shapes import blob, sphere_with_uv, torus_knot
from renderer.scene import effects, parse_scene

SIZE = 768


@pytest.fixture(scope="module")
def meshes():
    return {"sphere uv x0.05": sphere_with_uv("small"), "sphere uv x20": sphere_with_uv("large"),
            "sphere stretched uv": sphere_with_uv("stretched"), "sphere atlas uv": sphere_with_uv("atlas"),
            "blob": blob(6), "torus knot": torus_knot()}


@pytest.fixture(scope="module")
def reference():
    return sphere(96)


def frame(renderer, mesh, **style):
    s = parse_scene({"output": {"size": [SIZE, SIZE]}, "style": style})
    return brightness(renderer.render(s, mesh=mesh)), renderer.gbuffer(s, mesh=mesh)


def scale_of(renderer, mesh, **style):
    image, g = frame(renderer, mesh, **style)
    return sm.stroke_scale(image, g["mask"], g["lighting"])


def seams_of(renderer, mesh, **style):
    image, g = frame(renderer, mesh, **style)
    return sm.seam_share(image, g["mask"], lighting=g["lighting"], normal=g["normal"], position=g["position"],
                         eye=g["eye"])["seam_share"]


@pytest.mark.parametrize("name", ["sphere uv x0.05", "sphere uv x20", "sphere stretched uv", "sphere atlas uv",
                                  "blob", "torus knot"])
def test_default_stroke_scale_matches_the_reference_sphere(renderer, gl_ctx, meshes, reference, name):
    ref = scale_of(renderer, reference)
    got = scale_of(renderer, meshes[name])
    assert ref["tiles"] >= 40 and got["tiles"] >= 20
    assert abs(got["width"] / ref["width"] - 1) <= 0.25, (got, ref)
    assert abs(got["period"] / ref["period"] - 1) <= 0.25, (got, ref)


def test_authored_uv_scale_is_what_the_measure_catches(renderer, gl_ctx, meshes, reference):
    """The same measure fails the old default (mapping = "uv") on the scaled and atlas uv: it can fail."""
    ref = scale_of(renderer, reference)
    for name in ("sphere uv x0.05", "sphere atlas uv"):
        got = scale_of(renderer, meshes[name], mapping="uv")
        assert got["period"] / ref["period"] > 1.5, (name, got, ref)


def test_seams_without_uv_fall_far_below_the_box_projection(renderer, gl_ctx, meshes):
    for name in ("blob", "torus knot"):
        default = seams_of(renderer, meshes[name])
        box = seams_of(renderer, meshes[name], mapping="uv")   # no uv in the mesh: the box projection
        assert default < 0.5 * box, (name, default, box)
        assert default < 0.05, (name, default)


def test_default_seams_at_most_the_uv_mapped_teapots(renderer, gl_ctx, meshes, reference):
    """Issue 16's bound: the default's seam share on every test mesh <= the uv-mapped teapot's."""
    teapot = seams_of(renderer, load_mesh("teapot", tessellation=12), mapping="uv")
    for name, mesh in {**meshes, "reference sphere": reference}.items():
        assert seams_of(renderer, mesh) <= teapot, (name, teapot)


def test_seam_metric_sees_a_box_projection_seam(gl_ctx):
    """Two stripe orientations meeting on a line inside the object: the seam pixels sit on that line."""
    img = np.ones((128, 128))
    img[:, 0:64:6] = 0.0                        # vertical strokes on the left
    img[::6, 64:] = 0.0                         # horizontal strokes on the right
    s = sm.seam_share(img, np.ones((128, 128), bool))
    cols = np.flatnonzero(s["seam"].any(axis=0))
    assert s["seam_share"] > 0.05 and cols.min() >= 52 and cols.max() <= 76


@pytest.mark.parametrize("name", ["sphere uv x0.05", "sphere uv x20", "sphere stretched uv", "sphere atlas uv",
                                  "blob", "torus knot"])
def test_tone_curves_stay_monotone_on_every_mesh(renderer, gl_ctx, meshes, name):
    from renderer.measure.compare import tone_scene

    from hatchgen.presets import load_atlas

    scene = tone_scene()
    st = scene.style
    atlas = load_atlas(st.atlas, size=st.atlas_size, tones=st.tones, mips=st.mips, seed=st.atlas_seed)
    g = renderer.gbuffer(scene, mesh=meshes[name])
    image = renderer.render(scene, mesh=meshes[name])
    window = tc.stroke_window(atlas.levels[0], atlas.darkness()[:, 0], g["uv"], g["mask"])
    stats = tc.tone_curve(g["lighting"], brightness(image), g["mask"], window=window)
    assert stats["spearman"] >= 0.99 and stats["reversal"] <= 0.03, stats


def test_level0_is_never_magnified_twice_at_the_default_camera(renderer, gl_ctx):
    """Default scene (1024², camera r = 3.5): at least half a level-0 texel per pixel (<= 2x magnification)."""
    s = parse_scene({"output": {"samples": 0}})
    for mesh in ("teapot", "sphere"):
        g = renderer.gbuffer(s.replace(**{"mesh.source": mesh}))
        assert tc.texels_per_pixel(g["uv"], g["mask"], size=s.style.atlas_size) >= 0.5
    close = parse_scene({"output": {"samples": 0}, "style": {"stroke_density": 0.1}})
    g = renderer.gbuffer(close)
    assert tc.texels_per_pixel(g["uv"], g["mask"], size=close.style.atlas_size) < 0.5   # the check can fail


def test_surface_direction_differs_from_uv(renderer, gl_ctx):
    """direction = "surface" orients strokes by the mesh's field: clearly not the uv's (or the box's) axes."""
    for mesh in (load_mesh("teapot", tessellation=12), load_mesh("torus", tessellation=12), blob(5)):
        a, g = frame(renderer, mesh, mapping="uv")
        b, _ = frame(renderer, mesh, direction="surface")
        assert sm.orientation_difference(a, b, g["mask"]) > 20.0


def test_object_mapping_fetches_and_only_when_asked(renderer):
    """The object mapping reads the draw's two atlas levels (no mipmapped fetch, no explicit level: llvmpipe's
    slow path); mapping_level = "screen" one trilinear fetch; mapping = "uv" none of the object mapping."""
    default = parse_scene({"style": {"mapping": "object"}})
    screen = parse_scene({"style": {"mapping": "object", "mapping_level": "screen"}})
    uv = parse_scene({"style": {"mapping": "uv"}})
    assert "MAPPING_OBJECT" in effects(default) and "MAPPING_OBJECT" not in effects(uv)
    assert "MAPPING_LEVEL" in effects(default) and "MAPPING_LEVEL" not in effects(screen)

    def code(scene):
        return "\n".join(line.split("//")[0] for line in renderer.sources(scene)[1].splitlines())

    fragment = code(default)
    assert "texture(uAtlas," not in fragment and "texture(uAtlasFine, c)" in fragment and "uStrokeDensity" in fragment
    assert "textureLod" not in fragment and "textureGrad" not in fragment
    assert code(screen).count("texture(") == 1 and "uAtlasFine" not in code(screen)
    assert "uStrokeDensity" not in renderer.sources(uv)[1]
    surface = renderer.sources(parse_scene({"style": {"direction": "surface"}}))
    assert "in_field_diagonal" in surface[0] and "in_field_diagonal" not in renderer.sources(default)[0]


def test_mapping_levels_follow_the_camera_distance_and_stay_in_the_atlas():
    from renderer.gpu.bindings import mapping_levels
    from renderer.gpu.pipeline import camera_setup

    def pair(levels=10, **parts):
        s = parse_scene({"output": {"size": [512, 512]}, **parts})
        return mapping_levels(s, camera_setup(s), size=512, levels=levels)

    near, far = pair(camera={"r": 1.6}), pair(camera={"r": 12.0})
    assert near[0] < pair()[0] < far[0] and all(b == a + 1 for a, b in (near, far))
    assert pair(camera={"r": 12.0}, style={"stroke_density": 64.0}) == (8, 9)     # clamped to the last two
    assert pair(levels=1) == (0, 0)


def test_stroke_density_sets_the_world_scale(renderer, gl_ctx, reference):
    coarse = scale_of(renderer, reference, stroke_density=0.5)
    fine = scale_of(renderer, reference)
    assert coarse["period"] > 1.5 * fine["period"]   # 4x fewer tiles per unit: the mips keep lines >= 1 texel


@pytest.mark.parametrize("style, message", [
    ({"mapping": "planar"}, r"\[style\].mapping: 'planar'"),
    ({"stroke_density": 0.0}, r"\[style\].stroke_density"),
    ({"stroke_density": "dense"}, r"\[style\].stroke_density"),
    ({"stroke_orientation": "rings"}, r"\[style\].stroke_orientation: 'rings'"),
])
def test_bad_mapping_keys_are_named(style, message):
    with pytest.raises(InputError, match=message):
        parse_scene({"style": style})


def test_direction_field_is_cached_by_mesh_content(tmp_path, monkeypatch):
    from renderer.meshes import directions

    mesh = load_mesh("torus", tessellation=4)
    first = directions.direction_field(mesh, cache_dir=tmp_path)
    assert len(list((tmp_path / "directions").glob("field-*.npz"))) == 1

    def fail(*args, **kwargs):
        raise AssertionError("recomputed although cached")

    monkeypatch.setattr(directions, "compute_direction_field", fail)
    again = directions.direction_field(mesh, cache_dir=tmp_path)
    assert np.array_equal(first, again)
    moved = load_mesh("torus", tessellation=4)
    moved.positions[0] += 1e-3
    with pytest.raises(AssertionError, match="recomputed"):
        directions.direction_field(moved, cache_dir=tmp_path)


def test_direction_field_is_tangent_unit_and_ignores_uv_seams():
    from renderer.meshes.directions import compute_direction_field

    m = blob(3)                        # box-projected: vertices split along the projection seams
    T = compute_direction_field(m.positions, m.faces)
    assert np.allclose(np.linalg.norm(T, axis=1), 1.0)
    assert np.abs(np.einsum("ij,ij->i", T, m.normals)).max() < 0.2
    key = np.round(m.positions / 1e-9).astype(np.int64)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    same = np.abs(np.einsum("ij,ij->i", T, T[first][inverse.reshape(-1)]))
    assert same.min() > 0.999             # split copies of a vertex get the same line


def _doubled_angle_of_strokes(renderer, scene, mesh, band=(0.35, 0.9)):
    """(structure-tensor doubled-angle unit vectors (N, 2), their pixel coordinates (N, 2)) on coherent mid tones."""
    image, g = brightness(renderer.render(scene, mesh=mesh)), renderer.gbuffer(scene, mesh=mesh)
    unit, coherence = sm.orientation_field(image)
    region = sm.region_mask(g["mask"], g["lighting"], margin=12, band=band) & (coherence > 0.3)
    return unit[region], np.argwhere(region)


SIDE_VIEW = {"output": {"size": [512, 512]}, "camera": {"theta": 1.5708, "phi": 0.6, "r": 2.6},
             "light": {"theta": 1.2, "phi": 0.6}}


def test_side_strokes_run_along_the_height_level_sets(renderer, gl_ctx, reference):
    """Seen from the side, the object mapping's cross-hatching runs horizontally (the level sets of y: X|Z
    borders continue)."""
    level = parse_scene({**SIDE_VIEW, "style": {"mapping": "object"}})
    hatch, _ = _doubled_angle_of_strokes(renderer, level, reference)
    assert np.median(hatch[:, 0]) > 0.6                 # (1, 0): horizontal; vertical strokes give -1
    axes = parse_scene({**SIDE_VIEW, "style": {"mapping": "object", "stroke_orientation": "axes"}})  # the earlier default
    assert np.median(_doubled_angle_of_strokes(renderer, axes, reference)[0][:, 0]) < -0.6


def test_bricks_keep_their_drawn_orientation(renderer, gl_ctx, reference):
    """No 45-degree turn for bricks: on the side of an upright sphere the mortar rows run horizontally
    as drawn (turned, they run diagonally and the projections meet in chevrons)."""
    side = SIDE_VIEW
    bricks, _ = _doubled_angle_of_strokes(renderer, parse_scene({**side, "style": {"atlas": "bricks"}}), reference)
    assert np.median(bricks[:, 0]) > 0.4                 # horizontal (the old turned mapping: -0.51)


def test_top_strokes_run_in_rings_around_the_vertical(renderer, gl_ctx, reference):
    """Seen from above, the strokes of the Y projection turn to follow N x Y: rings around the pole."""
    top = parse_scene({"output": {"size": [512, 512]}, "camera": {"theta": 0.01, "r": 2.6},
                       "light": {"theta": 0.6, "phi": 0.3}, "style": {"mapping": "object", "highlights": False}})
    unit, where = _doubled_angle_of_strokes(renderer, top, reference, band=(0.3, 0.95))
    r = where[:, ::-1] - 255.5                           # (x, y) from the pole's image (the frame centre)
    keep = np.hypot(r[:, 0], r[:, 1]) > 40
    ring = np.stack([r[:, 1] ** 2 - r[:, 0] ** 2, -2 * r[:, 0] * r[:, 1]], -1)[keep]   # direction (-y, x), doubled
    ring /= np.linalg.norm(ring, axis=1, keepdims=True)
    angle = np.degrees(0.5 * np.arccos(np.clip(np.einsum("ij,ij->i", unit[keep], ring), -1, 1)))
    assert keep.sum() > 2000 and np.median(angle) < 20.0, (keep.sum(), np.median(angle))
