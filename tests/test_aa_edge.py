"""Edge anti-aliasing ([output].aa = "edge"): coverage, what a scene compiles and binds, feature edges."""
from __future__ import annotations

import math

import moderngl
import numpy as np
import pytest

from hatchgen.errors import InputError
from renderer.gpu import aa_edge
from renderer.meshes.mesh import Mesh
from renderer.gpu.pipeline import camera_setup
from renderer.scene import parse_scene
from renderer.scene.effects import aa_method


def _scene(aa, **style):
    return parse_scene({"style": {"shader": "flat", **style}, "output": {"size": [48, 32], "aa": aa, "samples": 4},
                        "camera": {"theta": math.pi / 2, "phi": math.pi / 2, "r": 3.0}})


def _true_area(a, b, inside, size, sub=64):
    """Area of each pixel square on ``inside``'s side of the line a-b (pixel units, y up), by sub x sub samples."""
    w, h = size
    t = (np.arange(sub) + 0.5) / sub
    ys = (np.arange(h)[:, None] + t[None, :]).reshape(h, sub, 1, 1)
    xs = (np.arange(w)[:, None] + t[None, :]).reshape(1, 1, w, sub)
    d = np.asarray(b) - np.asarray(a)
    side = lambda x, y: d[0] * (y - a[1]) - d[1] * (x - a[0])  # noqa: E731 - cross product sign
    s_in = np.sign(side(*inside))
    return (np.sign(side(xs, ys)) == s_in).mean(axis=(1, 3))


def _half_plane(renderer, aa):
    """A triangle whose one edge (slope 0.13, sub-pixel offset) crosses a 48x32 frame; the others lie far outside."""
    positions = np.array([[-5.0, -0.137, 0.0], [5.0, 1.163, 0.0], [0.0, -40.0, 0.0]])
    mesh = Mesh(positions, np.tile([0.0, 0.0, 1.0], (3, 1)), np.zeros((3, 2)), np.array([[0, 1, 2]]))
    scene = _scene(aa)
    image = renderer.render(scene, mesh=mesh)[::-1, :, 0] / 255.0       # row 0 at the bottom, as GL
    vp = camera_setup(scene)["view_projection"]
    clip = np.c_[mesh.positions, np.ones(3)] @ vp.T
    px = (clip[:, :2] / clip[:, 3:] * 0.5 + 0.5) * np.array([48, 32])
    assert px[0, 0] < -40 and px[1, 0] > 88 and px[2, 1] < -500               # only edge 0-1 is in the frame
    truth = _true_area(px[0], px[1], px[2], (48, 32))
    return 1.0 - image, truth


@pytest.mark.parametrize("aa, bound_holds", [("edge", True), ("none", False)])
def test_half_plane_coverage_within_an_eighth(renderer, aa, bound_holds):
    coverage, truth = _half_plane(renderer, aa)
    crossed = (truth > 0.0) & (truth < 1.0)
    assert crossed.sum() >= 48                        # the edge crosses the whole frame
    err = np.abs(coverage - truth)
    assert (err[~crossed] < 1e-6).all()               # pixels the edge misses keep their colour
    assert (err[crossed].max() <= 1.0 / 8.0) == bound_holds, err[crossed].max()


def test_box_coverage_is_the_area_of_the_square():
    rng = np.random.default_rng(3)
    angles = rng.uniform(0, 2 * np.pi, 200)
    n = np.c_[np.cos(angles), np.sin(angles)]
    d = rng.uniform(-0.9, 0.9, 200)
    t = (np.arange(400) + 0.5) / 400 - 0.5
    x, y = np.meshgrid(t, t)
    numeric = [((n[k, 0] * x + n[k, 1] * y) <= d[k]).mean() for k in range(200)]
    assert np.abs(aa_edge.box_coverage(n, d) - numeric).max() < 5e-3


def _record_compose(monkeypatch):
    seen = []
    real = aa_edge.compose

    def recording(stage, **kw):
        seen.append(stage)
        return real(stage, **kw)

    monkeypatch.setattr(aa_edge, "compose", recording)
    return seen


def test_edge_pass_composed_only_when_asked(gl_ctx, monkeypatch):
    from renderer.gpu.pipeline import Renderer

    seen = _record_compose(monkeypatch)
    with Renderer(gl_ctx) as r:
        for aa in ("none", "msaa"):
            r.render(_scene(aa, shader="penink"))
        assert not seen
        plain = r.sources(_scene("none", shader="penink"))
        r.render(_scene("edge", shader="penink"))
        assert seen == ["aa_edge.vert", "aa_edge.geom", "aa_edge.frag"]
        # the shading program is the same: edge AA adds a pass, not code in every fragment
        assert r.sources(_scene("edge", shader="penink")) == plain
        assert "box_coverage" not in plain[1] and "lines_adjacency" not in plain[0]


def _bound_framebuffers(monkeypatch):
    bound = []
    real = moderngl.Framebuffer.use

    def use(self):
        bound.append(self.glo)
        return real(self)

    monkeypatch.setattr(moderngl.Framebuffer, "use", use)
    return bound


def test_aa_none_binds_no_extra_framebuffer(renderer, monkeypatch):
    bound = _bound_framebuffers(monkeypatch)
    renderer.render(_scene("none", shader="penink"))
    none = set(bound)
    bound.clear()
    renderer.render(_scene("edge", shader="penink"))
    assert len(none) == 1 and len(set(bound)) == 2


def test_aa_key_and_auto_default():
    assert aa_method(parse_scene({})) == "edge"                                 # pen-and-ink
    assert aa_method(parse_scene({"style": {"shader": "toon"}})) == "edge"
    assert aa_method(parse_scene({"style": {"shader": "basic"}})) == "msaa"
    assert aa_method(parse_scene({"output": {"aa": "msaa", "samples": 1}})) == "none"
    assert aa_method(parse_scene({"output": {"samples": 0}})) == "none"                 # no samples: no AA
    assert aa_method(parse_scene({"output": {"aa": "edge", "samples": 0}})) == "edge"
    with pytest.raises(InputError, match=r"\[output\]\.aa.*fxaa.*auto, msaa, edge, none"):
        parse_scene({"output": {"aa": "fxaa"}})


def test_feature_edges_mark_creases_and_leave_smooth_edges_to_the_silhouette_test():
    # two faces folded by 90 degrees along edge 0-1: a crease above 60, smooth below 120
    p = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    n = np.tile([0.0, 0.0, 1.0], (4, 1))
    f = np.array([[0, 1, 2], [0, 3, 1]])
    shared = lambda e: next(r for r in e.tolist() if sorted(r[1:3]) == [0, 1])  # noqa: E731
    crease = shared(aa_edge.feature_edges(p, n, f, crease_angle=60))
    assert crease[0] == crease[3]                                              # static feature
    n_smooth = np.array([[0.0, 0.7, 0.7]] * 4)
    smooth = shared(aa_edge.feature_edges(p, n_smooth, f, crease_angle=120))
    assert sorted([smooth[0], smooth[3]]) == [2, 3]                            # the two opposite apexes


def test_edge_aa_changes_only_pixels_at_geometric_edges(renderer):
    from renderer.bench import sweep as rb
    from renderer.bench.edges import geometric_edges

    scenes = {aa: rb.base_scene(size=96, samples=0, aa=aa, **{"style.shader": "basic"}) for aa in ("none", "edge")}
    images = {aa: renderer.render(s).astype(int) for aa, s in scenes.items()}
    changed = np.abs(images["edge"] - images["none"]).sum(axis=-1) > 0
    near_edge = geometric_edges(renderer, scenes["none"], radius=2)
    assert changed.sum() > 100 and (changed & ~near_edge).sum() == 0


def _primitives(renderer, mesh, scene):
    query = renderer.ctx.query(primitives=True)
    with query:
        renderer.render(scene, mesh=mesh)
    return query.primitives


def test_an_edge_hidden_all_along_emits_no_quad(renderer):
    # a sheet at z = 1 fills the frame (its own edges lie outside it); a triangle at z = 0 behind it, or at z = 2
    # in front: only the one in front gets quads for its three boundary edges (two triangles each)
    sheet = np.array([[-5.0, -5, 1], [5, -5, 1], [-5, 5, 1], [5, 5, 1]])
    scene = _scene("edge")

    def mesh(z=None):
        p = sheet if z is None else np.r_[sheet, [[-0.3, -0.2, z], [0.3, -0.2, z], [0.0, 0.3, z]]]
        f = [[0, 1, 2], [2, 1, 3]] + ([] if z is None else [[4, 5, 6]])
        return Mesh(p, np.tile([0.0, 0.0, 1.0], (len(p), 1)), np.zeros((len(p), 2)), np.array(f))

    alone = _primitives(renderer, mesh(), scene)
    assert _primitives(renderer, mesh(0.0), scene) - alone == 1          # its shading triangle only
    assert _primitives(renderer, mesh(2.0), scene) - alone == 1 + 3 * 2   # and a quad per edge
