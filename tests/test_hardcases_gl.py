"""Issue 6 hard cases on the GL side: llvmpipe output against the float64 reference (renderer.measure.reference).

Two levels of test:

- *probes*: the production chunks ``common.glsl`` + ``lighting_pars.glsl`` compiled into a 1x1 float32
  program, fed exact inputs (L + V = 0, |L| = 0, N·H = 1 ...) and compared with
  :func:`renderer.measure.reference.shading_vectors`; a naive GLSL next to it shows what the unguarded formula gives.
- *renders*: tiny frames (32-96 px) through :class:`renderer.gpu.pipeline.Renderer`; every frame goes through
  :func:`check_frame` (no NaN in the G-buffer, no NaN-coloured = black pixel where the reference is not black).

Tolerances (GL float32 vs reference float64 evaluated on GL's own G-buffer): probes 2e-6 on N·L, N·V and the
tone driver, 1e-5 relative on specTerm; colours ``COLOUR_TOL`` = 2/255; band choices agree wherever the
reference's band margin is above ``BAND_EPS`` = 1e-5.
"""
from __future__ import annotations

from conftest import make_scene

import numpy as np
import pytest
from scipy import ndimage

from hatchgen.atlas import Atlas
from hatchgen.errors import InputError
from hatchgen.mips import box_chain
from renderer.measure import reference as ref
from renderer.meshes.mesh import Mesh
from renderer.meshes.primitives import quad, sphere
from renderer.scene import parse_scene

COLOUR_TOL = 2.0 / 255.0
BAND_EPS = 1e-5
BLACK = 0.5 / 255.0


# -- helpers shared by the hard-case files -------------------------------------------------------------
def material_of(scene):
    m = scene.material
    return ref.Material(m.emissive, m.ambient, m.diffuse, m.specular, m.shininess)


def reference_vectors(scene, g):
    """Reference N, V, L, H ... from GL's G-buffer (positions and the final normal), float64."""
    return ref.shading_vectors(g["position"].astype(np.float64), g["normal"].astype(np.float64), eye=g["eye"],
                               light=g["light"][:3], light_w=g["light"][3])


def reference_basic(scene, g):
    return ref.shade_basic(g["position"].astype(np.float64), g["normal"].astype(np.float64), eye=g["eye"],
                           light=g["light"][:3], light_w=g["light"][3], material=material_of(scene),
                           light_color=scene.light.color, global_ambient=scene.light.ambient)


def check_frame(image, g, *, expected=None, background=255):
    """The suite-wide image check: every frame a hard-case test renders goes through here.

    - the G-buffer (same geometry and lighting code) is finite on covered pixels: a NaN in N, L, H or the
      specular term shows up there as NaN;
    - in the 8-bit frame a NaN becomes 0 (llvmpipe writes NaN as 0 to UNORM targets, measured), so where the
      reference ``expected`` (H, W, 3) is not black, no covered pixel may be black;
    - pixels far from the object are the background.
    """
    mask = g["mask"]
    for key in ("position", "normal", "uv", "lighting", "spec"):
        assert np.isfinite(g[key][mask]).all(), f"NaN/inf in the G-buffer {key}"
    assert image.dtype == np.uint8 and image.shape == mask.shape + (3,)
    if expected is not None:
        black = (image == 0).all(axis=-1) & mask & (np.asarray(expected).max(axis=-1) > 2 * COLOUR_TOL)
        assert not black.any(), f"{int(black.sum())} unexpected black (NaN-coloured) pixels on a lit surface"
    far = ~ndimage.binary_dilation(mask, iterations=2)
    assert (image[far] == background).all(), "pixels off the object are not the background"


def flat_tone_atlas(values, *, size=16):
    """Every tone one constant grey (all levels): the rendered colour tells which tone (or tile) GL chose."""
    tiles = np.stack([np.full((size, size), v, np.uint8) for v in values])
    return Atlas(levels=box_chain(tiles), style="crosshatch", targets=tuple(np.linspace(0, 0.9, len(values))),
                 mips="box", seed=0)


def scene(**changes):
    return make_scene("basic-sphere", **{"style.mapping": "uv", **changes})   # the hard cases are about the mesh's uv


class Checked:
    """A Renderer whose every render is checked with :func:`check_frame` (basic: against the reference)."""

    def __init__(self, renderer):
        self.r = renderer

    def frame(self, s, *, mesh=None, atlas=None, expected=None):
        image = self.r.render(s, mesh=mesh, atlas=atlas)
        g = self.r.gbuffer(s, mesh=mesh)
        if expected is None and s.style.shader == "basic":
            expected = reference_basic(s, g)
        check_frame(image, g, expected=expected, background=round(255 * s.output.background[0]))
        return image, g, expected


@pytest.fixture(scope="module")
def gl(gl_session):
    from renderer.gpu.pipeline import Renderer

    with Renderer(gl_session) as r:
        yield Checked(r)


def assert_basic_matches(image, g, expected, tol=COLOUR_TOL):
    diff = np.abs(image / 255.0 - expected)[g["mask"]]
    assert diff.size == 0 or diff.max() <= tol, diff.max()


# -- probes: the production lighting chunk on exact inputs -------------------------------------------------
NAIVE = """
// what a textbook implementation does: no guards, no facing factor, pow(0, 0) left to the driver
vec4 naive(vec3 P, vec3 n) {
    vec3 N = normalize(n);
    vec3 V = normalize(uEye - P);
    vec3 L = normalize(uLightPosition.xyz - P * uLightPosition.w);
    vec3 H = normalize(L + V);
    return vec4(pow(max(dot(N, H), 0.0), uShininess), dot(N, H), dot(N, L), dot(N, V));
}
"""


class Probe:
    def __init__(self, ctx):
        import moderngl

        from renderer.gpu.shaderlib import SHADER_DIR

        self.ctx, self.moderngl = ctx, moderngl
        chunks = "".join((SHADER_DIR / "chunks" / f"{n}.glsl").read_text() for n in ("common", "lighting_pars"))
        fs = ("#version 330 core\n#define HIGHLIGHTS\n" + chunks + NAIVE +
              "uniform vec3 uP; uniform vec3 uNormal; uniform vec3 uFallback;\n"
              "layout(location = 0) out vec4 o0; layout(location = 1) out vec4 o1; layout(location = 2) out vec4 o2;\n"
              "void main() { Surface s = surface_at(uP, uNormal, uFallback);\n"
              "  o0 = vec4(s.NdotL, s.NdotV, s.specTerm, tone_lighting(max(s.NdotL, 0.0)));\n"
              "  o1 = vec4(s.N, 0.0); o2 = naive(uP, uNormal); }")
        vs = "#version 330 core\nin vec2 p; void main() { gl_Position = vec4(p, 0.0, 1.0); }"
        self.prog = ctx.program(vertex_shader=vs, fragment_shader=fs)
        self.vbo = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], "f4").tobytes())
        self.vao = ctx.vertex_array(self.prog, [(self.vbo, "2f", "p")])
        self.fbo = ctx.framebuffer([ctx.texture((1, 1), 4, dtype="f4") for _ in range(3)])

    def __call__(self, P, normal, *, eye, light, w=1.0, shininess=32.0, fallback=(0.0, 0.0, 1.0)):
        values = {"uP": P, "uNormal": normal, "uFallback": fallback, "uEye": eye,
                  "uLightPosition": tuple(light) + (w,), "uShininess": shininess, "uLightColor": (1.0, 1.0, 1.0)}
        for name, value in values.items():
            if name in self.prog:
                self.prog[name].value = tuple(map(float, value)) if np.ndim(value) else float(value)
        self.fbo.use()
        self.ctx.disable(self.moderngl.DEPTH_TEST)
        self.vao.render(self.moderngl.TRIANGLES)
        o0, o1, o2 = (np.frombuffer(self.fbo.read(components=4, attachment=i, dtype="f4"), "f4") for i in range(3))
        return {"n_dot_l": o0[0], "n_dot_v": o0[1], "spec": o0[2], "lighting": o0[3], "N": o1[:3],
                "naive_spec": o2[0], "naive_n_dot_h": o2[1], "naive_n_dot_l": o2[2]}

    def release(self):
        self.ctx.detect_framebuffer(0).use()
        for obj in (self.vao, self.vbo, self.prog, self.fbo):
            obj.release()


@pytest.fixture(scope="module")
def probe(gl_session):
    p = Probe(gl_session)
    yield p
    p.release()


def assert_probe_matches_reference(got, P, normal, *, eye, light, w=1.0, shininess=32.0, fallback=(0, 0, 1)):
    vec = ref.shading_vectors(np.asarray(P, float), np.asarray(normal, float), eye=eye, light=light, light_w=w,
                              face_normal=np.asarray(fallback, float))
    spec = ref.specular_term(vec["n_dot_l"], vec["n_dot_h"], shininess=shininess)
    pairs = (("n_dot_l", vec["n_dot_l"]), ("n_dot_v", vec["n_dot_v"]), ("lighting", ref.lighting(vec["n_dot_l"])))
    for key, want in pairs:
        assert np.isfinite(got[key]) and abs(float(got[key]) - float(want)) <= 2e-6, (key, got[key], want)
    assert np.isfinite(got["spec"]), got["spec"]
    assert abs(float(got["spec"]) - float(spec)) <= 1e-5 * max(1.0, float(spec)), (got["spec"], spec)
    return vec, spec


CASES = {
    # name: (P, normal, eye, light, w, shininess)
    "L+V=0": ((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, 0.3, 5.0), (0.0, -0.3, -5.0), 1.0, 32.0),
    "L+V=0 directional": ((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, 0.6, 0.8), (0.0, -0.6, -0.8), 0.0, 32.0),
    "light at P": ((0.3, 0.2, 0.1), (0.0, 0.0, 1.0), (0.0, 0.0, 5.0), (0.3, 0.2, 0.1), 1.0, 32.0),
    "eye at P": ((0.3, 0.2, 0.1), (0.0, 0.0, 1.0), (0.3, 0.2, 0.1), (0.0, 0.0, 5.0), 1.0, 32.0),
    "both at P": ((0.3, 0.2, 0.1), (0.0, 0.0, 1.0), (0.3, 0.2, 0.1), (0.3, 0.2, 0.1), 1.0, 0.0),
    "light inside": ((0.0, 0.0, 1.0), (0.0, 0.0, 1.0), (0.0, 0.0, 5.0), (0.0, 0.0, 0.0), 1.0, 32.0),
    "directional": ((9.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, 0.0, 5.0), (0.0, 0.0, 2.0), 0.0, 32.0),
    "shininess 0, N.H = 0": ((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, 0.0, 5.0), (1.0, 0.0, 0.0), 0.0, 0.0),
    "shininess 1e4, N.H = 1": ((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, 0.0, 5.0), (0.0, 0.0, 5.0), 1.0, 1e4),
    "shininess 1e5, N.H = 1": ((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, 0.0, 5.0), (0.0, 0.0, 5.0), 1.0, 1e5),
    "shininess 1e4 off peak": ((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, 0.0, 5.0), (0.5, 0.0, 5.0), 1.0, 1e4),
    "N.H = 0 exactly": ((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, -3.0, 4.0), (0.0, 3.0, -4.0), 1.0, 8.0),
    "zero normal": ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 5.0), (0.0, 3.0, 4.0), 1.0, 32.0),
    "tiny normal": ((0.0, 0.0, 0.0), (0.0, 0.0, 1e-13), (0.0, 0.0, 5.0), (0.0, 3.0, 4.0), 1.0, 32.0),
    "NaN normal": ((0.0, 0.0, 0.0), (float("nan"), 0.0, 0.0), (0.0, 0.0, 5.0), (0.0, 3.0, 4.0), 1.0, 32.0),
    "back face": ((0.0, 0.0, 0.0), (0.0, 0.0, -1.0), (0.0, 0.0, 5.0), (0.0, 3.0, 4.0), 1.0, 32.0),
}


@pytest.mark.parametrize("name", list(CASES))
def test_probe_singular_points_match_reference(probe, gl_ctx, name):
    """Cases 1-3 and 4's normals on the production GLSL with exact inputs; GL agrees with the reference.

    Naive GLSL on llvmpipe (measured): |V| = 0, a zero or NaN normal give dot(N, H) = NaN; pow(0, 0) gives 1
    (GLSL leaves it undefined); L + V = 0 gave 0 (driver luck: normalize(0) is 0/0) and, without the
    facing factor, the light behind the surface (N·L < 0) still adds pow(max(N·H, 0), s) to the colour.
    """
    P, normal, eye, light, w, shininess = CASES[name]
    got = probe(P, normal, eye=eye, light=light, w=w, shininess=shininess)
    vec, spec = assert_probe_matches_reference(got, P, normal, eye=eye, light=light, w=w, shininess=shininess)
    assert np.isfinite(got["N"]).all() and abs(np.linalg.norm(got["N"]) - 1.0) < 1e-6
    if name.startswith("L+V=0") or name in ("light inside", "N.H = 0 exactly"):
        assert got["spec"] == 0.0
    if name in ("eye at P", "zero normal", "NaN normal"):
        assert np.isnan(got["naive_n_dot_h"]), "the naive formula is expected to be NaN here"
    if name == "shininess 0, N.H = 0":
        assert got["spec"] == 0.0 and vec["n_dot_l"] == 0.0  # grazing light: facing = 0, no pow(0, 0)
    if name.startswith("shininess 1e") and "peak" not in name:
        assert got["spec"] == 1.0


def test_probe_shininess_zero_takes_the_branch(probe, gl_ctx):
    """shininess 0 with N·H = 0 and facing: specTerm must be exactly 1 (naive pow(0, 0) is undefined)."""
    # eye and light mirrored so that H is perpendicular to N while N·L > 0 is impossible: use N·H -> 0 limit
    got = probe((0, 0, 0), (0, 0, 1), eye=(0, 0, 5), light=(1.0, 0.0, 0.01), w=0.0, shininess=0.0)
    assert got["spec"] == 1.0 and got["n_dot_l"] > 0
    assert_probe_matches_reference(got, (0, 0, 0), (0, 0, 1), eye=(0, 0, 5), light=(1.0, 0.0, 0.01), w=0.0,
                                   shininess=0.0)


# -- case 1: light sweeping through the antipode of the viewer -----------------------------------------------
def test_light_sweep_through_l_plus_v_zero_is_continuous(gl, gl_ctx):
    """Directional light swept through -V (the eye's antipode): no NaN pixel, specular 0 on every covered
    pixel where N·L <= 0, and the frame changes by at most 2/255 per 1e-3 rad step.

    Naive: normalize(L + V) at L + V = 0 is 0/0 (NaN in numpy float64, asserted below); without the facing
    factor specular from behind would flicker in as H swings.
    """
    s = scene(**{"camera.theta": 1.3, "camera.phi": 0.4, "material.shininess": 8.0})
    from renderer.gpu.pipeline import camera_setup

    eye = camera_setup(s)["eye"]
    axis = eye / np.linalg.norm(eye)
    with np.errstate(invalid="ignore", divide="ignore"):
        naive_h = (-axis + axis) / np.linalg.norm(-axis + axis)
    assert np.isnan(naive_h).all()
    side = np.cross(axis, [0.0, 1.0, 0.0])
    side /= np.linalg.norm(side)
    previous = None
    for angle in np.linspace(-5e-3, 5e-3, 11):
        d = -axis * np.cos(angle) + side * np.sin(angle)
        image, g, want = gl.frame(s.replace(**{"light.directional": d.tolist()}))
        assert_basic_matches(image, g, want)
        vec = reference_vectors(s, g)
        assert (g["spec"][g["mask"] & (vec["n_dot_l"] <= 0)] == 0).all()
        if previous is not None:
            assert np.abs(image.astype(int) - previous).max() <= 2
        previous = image.astype(int)


# -- case 2: light / eye at a surface point, directional, light inside ----------------------------------------
@pytest.mark.parametrize("changes", [
    {"light.position": [0.0, 0.0, 1.0], "camera.theta": 1.5707963267948966, "camera.phi": 1.5707963267948966},
    {"light.directional": [0.3, 1.0, 0.5]},
    {"light.position": [0.0, 0.0, 0.0]},
    {"light.position": [0.2, 0.1, 0.3]},
    {"camera.r": 1.0, "camera.theta": 1.5707963267948966, "camera.phi": 1.5707963267948966},
], ids=["light-on-surface", "directional", "light-at-centre", "light-inside", "eye-on-surface"])
def test_light_and_eye_at_surface_directional_inside(gl, gl_ctx, changes):
    """GL vs reference on the lighting, the specular term and the colour; |L| -> 0 at the light's vertex,
    |V| -> 0 at the eye (naive normalize there: NaN, see the probes)."""
    s = scene(**{"output.size": [64, 64], **changes})
    image, g, want = gl.frame(s)
    mask = g["mask"]
    assert mask.sum() > 100
    vec = reference_vectors(s, g)
    assert np.abs(ref.lighting(vec["n_dot_l"]) - g["lighting"])[mask].max() < 1e-4
    spec = ref.specular_term(vec["n_dot_l"], vec["n_dot_h"], shininess=s.material.shininess)
    assert np.abs(spec - g["spec"])[mask].max() < 1e-3
    assert_basic_matches(image, g, want)
    if changes.get("light.position") == [0.0, 0.0, 0.0] or changes.get("light.position") == [0.2, 0.1, 0.3]:
        # only Ka·ambient = 0.1, except at the silhouette, where the two-sided flip turns the interpolated
        # normal inward (toward the light): the reference does the same (checked above)
        inner = ndimage.binary_erosion(mask, iterations=2)
        assert (g["lighting"][inner] == 0).all() and (image[inner] == 26).all()


# -- case 3: shininess 0 and 1e4 on a whole frame -------------------------------------------------------------
@pytest.mark.parametrize("shininess", [0.0, 1.0, 1e4, 1e5])
def test_shininess_extremes_render_like_reference(gl, gl_ctx, shininess):
    """shininess 0: specTerm = facing (1 on every lit pixel), never pow(0, 0); 1e4/1e5: a pin-point highlight,
    exactly 1 at N·H = 1, 0 off it; frames match the reference within 2/255."""
    s = scene(**{"material.shininess": shininess, "output.size": [64, 64]})
    image, g, want = gl.frame(s)
    assert_basic_matches(image, g, want)
    lit = g["mask"] & (g["lighting"] > 0)
    if shininess == 0.0:
        assert (g["spec"][lit] == 1.0).all() and (image[lit] == 255).all()
    if shininess >= 1e4:
        assert g["spec"][g["mask"]].max() <= 1.0 + 1e-6


# -- case 4: bad normals and degenerate triangles in a file; the teapot's corners; NaN vertices -----------
def write_obj(path, vertices, faces, normals=None):
    lines = ["v " + " ".join(repr(float(c)) for c in v) for v in vertices]
    if normals is not None:
        lines += ["vn " + " ".join(repr(float(c)) for c in n) for n in normals]
        lines += [f"f {a + 1}//{a + 1} {b + 1}//{b + 1} {c + 1}//{c + 1}" for a, b, c in faces]
    else:
        lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces]
    path.write_text("\n".join(lines) + "\n")
    return str(path)


def test_bad_normals_and_degenerate_faces_render_clean(gl, gl_ctx, tmp_path):
    """A sphere file with zero-length, NaN and non-unit (x7) normals, plus zero-area, sliver and duplicated-
    vertex triangles: after load_mesh the GL frame matches the reference, no black pixel on the lit side.
    Naive: normalize(0) / NaN normals make those vertices' pixels NaN -> black (probe: NaN)."""
    m = sphere(16)
    normals = m.normals * 7.0
    normals[::5] = 0.0
    normals[1::7] = np.nan
    positions = np.vstack([m.positions, m.positions[:3]])  # duplicated vertices
    normals = np.vstack([normals, m.normals[:3]])
    n = len(m.positions)
    faces = np.vstack([m.faces, [[0, 0, 1], [n, n + 1, n + 2], [2, 3, 2]]])
    a, b = m.faces[0, 0], m.faces[0, 1]
    positions = np.vstack([positions, 0.5 * (m.positions[a] + m.positions[b]) + 1e-17])  # sliver on an edge
    normals = np.vstack([normals, m.normals[a]])
    faces = np.vstack([faces, [[a, b, len(positions) - 1]]])
    path = write_obj(tmp_path / "bad.obj", positions, faces, normals)
    s = scene(**{"mesh.source": path, "output.size": [64, 64]})
    image, g, want = gl.frame(s)
    notes = " ".join(gl.r.notes)
    assert "degenerate" in notes and "zero-length or NaN normals" in notes and "renormalized" in notes
    assert_basic_matches(image, g, want)
    lit = g["mask"] & (g["lighting"] > 0.01)
    assert lit.sum() > 200 and (image[lit] > 26).all()  # brighter than ambient alone wherever lit


@pytest.mark.parametrize("theta, light_theta", [(0.05, 0.1), (3.09, 3.0)], ids=["knob-top", "bottom"])
def test_teapot_degenerate_corners_render_clean(gl, gl_ctx, theta, light_theta):
    """Looking straight at the knob top / the bottom centre, where the Bezier patches collapse to a point
    (naive du x dv = 0 -> NaN normals, test_teapot): lit, finite, equal to the reference."""
    s = scene(**{"mesh.source": "teapot", "mesh.tessellation": 6, "camera.theta": theta, "light.theta": light_theta,
                 "light.phi": 0.0, "output.size": [64, 64]})
    image, g, want = gl.frame(s)
    assert_basic_matches(image, g, want)
    centre = g["mask"][28:36, 28:36]
    assert centre.all() and (g["lighting"][28:36, 28:36] > 0.3).all(), g["lighting"][28:36, 28:36].min()


def test_nan_and_inf_vertices_rejected_before_drawing(gl, gl_ctx, tmp_path):
    """A NaN or inf coordinate is an InputError at load: nothing is uploaded or drawn (naive: a NaN vertex
    makes its triangles' clip coordinates NaN -> undefined rasterization)."""
    for bad in ("nan", "inf"):
        path = tmp_path / f"{bad}.obj"
        path.write_text(f"v 0 0 0\nv 1 0 0\nv 0 1 {bad}\nv 1 1 0\nf 1 2 3\nf 2 4 1\n")
        s = scene(**{"mesh.source": str(path)})
        before = gl.r.stats()
        with pytest.raises(InputError, match="NaN or inf"):
            gl.r.render(s)
        assert gl.r.stats() == before


# -- case 5: lighting exactly on a band threshold -----------------------------------------------------------
SEED_GREYS = (250, 200, 150, 100, 50)  # tile t of the strip -> grey


def seed_tile_of(image):
    grey = image[..., 0].astype(int)
    return np.argmin(np.abs(grey[..., None] - np.array(SEED_GREYS)), axis=-1)


def seed_scene(**changes):
    # a quad lit by a near point light: lighting falls off in rings through 0.2 / 0.4 / 0.6; uv in [0, 1]
    return scene(**{"style.shader": "penink", "style.mode": "seed", "style.filter": "nearest",
                    "style.silhouettes": False, "material.shininess": 64.0, "output.size": [64, 64],
                    "camera.theta": 1.5707963267948966, "camera.phi": 1.5707963267948966, "camera.r": 2.0,
                    "light.position": [0.0, 0.0, 0.15], **changes})


def test_seed_bands_agree_with_reference_up_to_margin_and_move_by_a_line(gl, gl_ctx):
    """Seed mode: GL's tile == reference tile wherever reference.seed_band_margin > BAND_EPS; a 1e-6 rad
    light move changes only pixels on band boundaries.

    Naive: the reference written with `<=` (np.searchsorted side='left') puts lighting exactly 0.2 in the
    darker band while GLSL `< 0.2` puts it in the lighter one (asserted on exact thresholds below).
    """
    exact = np.array([0.2, 0.4, 0.6])
    naive = 4 - np.searchsorted(np.array(ref.SEED_THRESHOLDS), exact, side="left")
    assert (naive != ref.seed_tile(exact, np.zeros(3))).all()
    atlas = flat_tone_atlas(SEED_GREYS)
    m = quad()
    s = seed_scene()
    image, g, _ = gl.frame(s, mesh=m, atlas=atlas)
    mask = g["mask"] & (g["uv"][..., 0] > 0.02) & (g["uv"][..., 0] < 0.98)
    vec = reference_vectors(s, g)
    light_level = ref.lighting(vec["n_dot_l"])
    spec = ref.specular_term(vec["n_dot_l"], vec["n_dot_h"], shininess=s.material.shininess)
    want = ref.seed_tile(light_level, spec)
    got = seed_tile_of(image)
    sure = mask & (ref.seed_band_margin(light_level, spec) > BAND_EPS)
    assert len(np.unique(want[mask])) == 5, "every band (and the highlight) must be on screen"
    assert (got[sure] == want[sure]).all(), int((got != want)[sure].sum())
    # the light turned by 1e-6 rad about the origin
    moved = s.replace(**{"light.position": [0.15 * np.sin(1e-6), 0.0, 0.15 * np.cos(1e-6)]})
    image2, _, _ = gl.frame(moved, mesh=m, atlas=atlas)
    changed = (image2 != image).any(axis=-1)
    boundary = ndimage.morphological_gradient(got, size=3) > 0
    assert not (changed & ~boundary).any() and changed.sum() <= 3 * 64


@pytest.mark.parametrize("blend", [False, True])
def test_array_tone_boundaries_agree_with_reference(gl, gl_ctx, blend):
    """Array mode on a flat-tone atlas: blend off, GL's nearest tone == reference round(p) wherever
    penink_band_margin > BAND_EPS·(T-1); blend on, the colour matches within 2/255 everywhere (it is
    continuous across integer p). Naive round-half-even (numpy round) disagrees with GLSL floor(p + 0.5)."""
    assert np.round(2.5) == 2.0 and np.floor(2.5 + 0.5) == 3.0  # why the reference uses floor(p + 0.5)
    greys = (255, 190, 125, 60, 0)
    atlas = flat_tone_atlas(greys)
    s = scene(**{"style.shader": "penink", "style.mode": "array", "style.blend": blend, "style.silhouettes": False,
                 "output.size": [64, 64]})
    image, g, _ = gl.frame(s, atlas=atlas)
    vec = reference_vectors(s, g)
    spec = ref.specular_term(vec["n_dot_l"], vec["n_dot_h"], shininess=s.material.shininess)
    p = ref.penink_tone_position(ref.lighting(vec["n_dot_l"]), spec, tones=5)
    want = ref.penink_intensity(p, np.array(greys) / 255.0, blend=blend)
    mask = g["mask"]
    if blend:
        assert np.abs(image[..., 0] / 255.0 - want)[mask].max() <= COLOUR_TOL
    else:
        sure = mask & (ref.penink_band_margin(p, blend=False) > BAND_EPS * 4)
        assert len(np.unique(np.round(want[sure] * 255))) >= 4
        assert (np.abs(image[..., 0] / 255.0 - want)[sure] <= COLOUR_TOL).all()


# -- case 6: camera at the poles, r clamped, the object on one pixel ----------------------------------------
@pytest.mark.parametrize("changes, clamped", [
    ({"camera.theta": 0.0}, "camera.theta"), ({"camera.theta": 3.141592653589793}, "camera.theta"),
    ({"camera.r": 0.0}, "camera.r"), ({"camera.r": -5.0}, "camera.r"), ({"camera.r": 1e-9}, "camera.r"),
    ({"camera.r": 1e6}, None), ({"light.theta": 0.0, "light.r": -1.0}, "light.theta"),
], ids=["north-pole", "south-pole", "r=0", "r<0", "r=1e-9", "r=1e6", "light-pole-r<0"])
def test_camera_and_light_clamps_render_finite(gl, gl_ctx, changes, clamped):
    """θ at the poles (view ∥ up: naive look_at's cross(forward, up) = 0 -> NaN matrix), r <= 0 (naive:
    eye at the target, 0/0), r = 1e6 (the scene maximum): clamped with a note, finite matrices, the frame
    equals the reference."""
    from renderer.gpu.pipeline import camera_setup

    s = scene(**changes)
    setup = camera_setup(s)
    assert np.isfinite(setup["view_projection"]).all() and np.isfinite(setup["light"]).all()
    if clamped:
        assert any(n.startswith(clamped) and "clamped" in n for n in setup["notes"]), setup["notes"]
    image, g, want = gl.frame(s)
    assert_basic_matches(image, g, want)
    if clamped:
        assert any(clamped in n for n in gl.r.notes)
    if changes.get("camera.r", 1.0) >= 1e6:
        assert not g["mask"].any()  # 1e6 away: far below a pixel, nothing rasterized, nothing NaN


def one_pixel_atlas(tones=5, size=32):
    """Level 0: stripes of mean 0.5 for every tone; the 1x1 level of tone t: 240 - 50t. A driver-built
    (box) chain would give ~128 for every tone, so the 1-pixel colour tells whose 1x1 level GL used."""
    x = np.arange(size)
    level0 = np.broadcast_to(np.where(x % 4 < 2, 0, 255).astype(np.uint8), (tones, size, size)).copy()
    chain = list(box_chain(level0))
    chain[-1] = np.array([240 - 50 * t for t in range(tones)], np.uint8).reshape(tones, 1, 1)
    return Atlas(levels=tuple(chain), style="crosshatch", targets=tuple(np.linspace(0.05, 0.8, tones)),
                 mips="strokes", seed=0)


@pytest.mark.parametrize("light_theta", [0.3, 1.3, 2.2])
def test_one_pixel_object_has_the_mean_tone_of_its_lighting(gl, gl_ctx, light_theta):
    """The sphere at r = 60 on a 15x15 frame covers exactly the centre pixel; its colour is the atlas's
    1x1 levels mixed at the tone position its lighting asks for (within 2/255).
    Naive: driver mipmaps (glGenerateMipmap of level 0) give 127 for every tone here."""
    atlas = one_pixel_atlas()
    s = scene(**{"style.shader": "penink", "style.highlights": False, "style.silhouettes": False,
                 "output.size": [15, 15], "camera.r": 60.0, "light.theta": light_theta})
    image, g, _ = gl.frame(s, atlas=atlas)
    assert g["mask"].sum() == 1 and g["mask"][7, 7]
    p = ref.penink_tone_position(g["lighting"][7, 7].astype(np.float64), 0.0, tones=5, highlights=False)
    means = atlas.levels[-1][:, 0, 0] / 255.0
    want = float(ref.penink_intensity(np.array([p]), means)[0])
    naive = float(atlas.levels[-2].mean() / 255.0)  # what a driver-built 1x1 would hold (box of level 0)
    assert abs(want - naive) > 0.05
    assert abs(image[7, 7, 0] / 255.0 - want) <= COLOUR_TOL, (image[7, 7, 0], want * 255)


# -- case 7: magnification, minification, grazing angles ------------------------------------------------------
def bilinear_repeat(tile, uv):
    """GL_LINEAR with REPEAT on a (n, n) uint8 tile (row 0 = t = 0), float64."""
    n = tile.shape[0]
    x, y = uv[..., 0] * n - 0.5, uv[..., 1] * n - 0.5
    x0, y0 = np.floor(x), np.floor(y)
    fx, fy = x - x0, y - y0
    x0, y0 = x0.astype(int) % n, y0.astype(int) % n
    x1, y1 = (x0 + 1) % n, (y0 + 1) % n
    t = tile.astype(np.float64) / 255.0
    return ((t[y0, x0] * (1 - fx) + t[y0, x1] * fx) * (1 - fy) + (t[y1, x0] * (1 - fx) + t[y1, x1] * fx) * fy)


def noise_atlas(size=32, tones=5, seed=3):
    rng = np.random.default_rng(seed)
    level0 = rng.integers(0, 256, (tones, size, size)).astype(np.uint8)
    return Atlas(levels=box_chain(level0), style="crosshatch", targets=tuple(np.linspace(0.05, 0.8, tones)),
                 mips="box", seed=seed)


FACE_ON = {"camera.theta": 1.5707963267948966, "camera.phi": 1.5707963267948966, "light.directional": [0.0, 0.0, 1.0],
           "style.shader": "penink", "style.highlights": False, "style.silhouettes": False}


def test_extreme_magnification_is_bilinear_and_smooth(gl, gl_ctx):
    """One texel over ~380 px (fov 5°, uv_scale 1/4): GL equals GL_LINEAR of the tile evaluated in float64
    on GL's uv within 2/255, and neighbouring pixels differ by <= 2 levels (no staircase, no precision
    blocks). Naive (nearest magnification): one flat texel then a full-contrast jump (asserted)."""
    atlas = noise_atlas()
    s = scene(**{**FACE_ON, "camera.r": 0.5, "camera.fov": 5.0, "style.uv_scale": 0.25, "output.size": [96, 96],
                 "style.filter": "trilinear"})
    image, g, _ = gl.frame(s, mesh=quad(), atlas=atlas)
    mask = g["mask"]
    assert mask.all()
    want = bilinear_repeat(atlas.levels[0][0], g["uv"].astype(np.float64))
    assert np.abs(image[..., 0] / 255.0 - want).max() <= COLOUR_TOL
    steps = max(np.abs(np.diff(image[..., 0].astype(int), axis=a)).max() for a in (0, 1))
    assert steps <= 2, steps
    nearest, _, _ = gl.frame(s.replace(**{"style.filter": "nearest"}), mesh=quad(), atlas=atlas)
    assert max(np.abs(np.diff(nearest[..., 0].astype(int), axis=a)).max() for a in (0, 1)) > 20


def test_minification_keeps_the_mean_tone(gl, gl_ctx):
    """The quad 6 px tall on a 2-texel-period stripe tone: with hatchgen's mips each pixel is near the tone
    mean (0.5); naive minification without mips (bilinear on level 0) samples every 4th... texel in phase
    and gives all-ink or all-paper pixels (mean error measured > 0.2)."""
    size = 32
    x = np.arange(size)
    stripes = np.broadcast_to(np.where(x % 2 == 0, 0, 255).astype(np.uint8), (5, size, size)).copy()
    atlas = Atlas(levels=box_chain(stripes), style="crosshatch", targets=tuple(np.linspace(0.05, 0.8, 5)),
                  mips="box", seed=0)
    errors = {}
    for filt in ("trilinear", "bilinear"):
        s = scene(**{**FACE_ON, "camera.r": 14.0, "output.size": [32, 32], "style.filter": filt})
        image, g, _ = gl.frame(s, mesh=quad(), atlas=atlas)
        rows = np.flatnonzero(g["mask"].any(axis=1))
        assert 2 <= len(rows) <= 8, len(rows)
        errors[filt] = float(np.abs(image[..., 0][g["mask"]] / 255.0 - 0.5).mean())
    assert errors["trilinear"] <= 0.06 and errors["bilinear"] > 0.2, errors


def test_grazing_angle_mean_tone_and_anisotropy(gl, gl_ctx):
    """A plane at 84° from the view: the mean grey of its far half stays within 0.04 of the tone mean with
    trilinear and aniso16; anisotropic filtering keeps more stroke contrast across the view (std).
    Measured on llvmpipe: see the report. Naive (no mips): the far half aliases (std ~ level-0 std)."""
    atlas = noise_atlas(size=64)
    base = {"style.shader": "penink", "style.highlights": False, "style.silhouettes": False,
            "light.directional": [0.0, 1.0, 0.0], "camera.theta": np.radians(84.0), "camera.phi": 1.5707963267948966,
            "camera.r": 1.2, "output.size": [64, 64], "style.uv_scale": 8.0}
    mean_tone = atlas.levels[0][0].mean() / 255.0
    got = {}
    for filt in ("trilinear", "aniso16"):
        s = scene(**{**base, "style.filter": filt})
        image, g, _ = gl.frame(s, mesh=quad(axis="y"), atlas=atlas)
        far = g["mask"] & (g["position"][..., 2] < -0.2)
        assert far.sum() > 100
        got[filt] = (float(image[..., 0][far].mean() / 255.0), float(image[..., 0][far].std() / 255.0))
    for filt, (mean, _) in got.items():
        assert abs(mean - mean_tone) <= 0.04, (filt, mean, mean_tone)
    assert got["aniso16"][1] > got["trilinear"][1], got


# -- case 8: uv far from the origin ---------------------------------------------------------------------------
@pytest.mark.parametrize("offset", [1e4 + 0.3, 1e5 + 0.3, 1e6 + 0.3, -1e6 + 0.3])
def test_uv_far_from_origin_renders_like_uv_near_it(gl, gl_ctx, offset, monkeypatch):
    """A quad with uv + offset renders exactly like uv + 0: Mesh.vertex_array shifts each chart by an
    integer in float64 before the float32 cast (REPEAT makes that invisible). Naive upload of the raw uv:
    float32 spacing at 1e6 is 0.0625 uv = 2 texels of a 32 atlas, the strokes shatter (asserted)."""
    atlas = noise_atlas()
    s = scene(**{**FACE_ON, "camera.r": 2.0, "output.size": [48, 48], "style.filter": "bilinear"})
    near = quad(repeats=2.0)
    near.uv = near.uv + (offset - np.floor(offset))  # the same texture phase, near the origin
    far = quad(repeats=2.0)
    far.uv = far.uv + offset
    base, _, _ = gl.frame(s, mesh=near, atlas=atlas)
    shifted, _, _ = gl.frame(s, mesh=far, atlas=atlas)
    assert np.abs(base.astype(int) - shifted.astype(int)).max() <= 1
    raw = (far.uv.astype(np.float32).astype(np.float64) - far.uv)
    loss_texels = np.abs(raw).max() * atlas.size
    if abs(offset) >= 1e6:
        assert loss_texels > 0.25  # the naive precision loss, in texels (0.40 measured at 1e6 + 0.3)
        monkeypatch.setattr(Mesh, "uv_for_upload", lambda self: self.uv.copy())
        naive = Mesh(far.positions, far.normals, far.uv, far.faces)
        broken, _, _ = gl.frame(s, mesh=naive, atlas=atlas)
        assert np.abs(base.astype(int) - broken.astype(int)).mean() > 10


# -- case 9: scale, one triangle, two million triangles --------------------------------------------------------
@pytest.mark.parametrize("factor", [1e-8, 1e8])
def test_scaled_meshes_render_like_the_unit_mesh(gl, gl_ctx, tmp_path, factor):
    """Sphere files scaled by 1e-8 / 1e8 (and shifted) render identically to the unit file: normalization
    runs in float64 at load and the degenerate-face test is relative to the mesh size (naive: an absolute
    epsilon drops every face at 1e-8, asserted; float32 positions at 3e8 are spaced 32 apart)."""
    m = sphere(12)
    unit = write_obj(tmp_path / "unit.obj", m.positions, m.faces, m.normals)
    scaled = write_obj(tmp_path / "scaled.obj", m.positions * factor + 3 * factor, m.faces, m.normals)
    s = scene(**{"mesh.source": unit})
    a, _, _ = gl.frame(s)
    b, _, _ = gl.frame(s.replace(**{"mesh.source": scaled}))
    assert np.abs(a.astype(int) - b.astype(int)).max() <= 1
    if factor < 1:  # a naive absolute area epsilon (1e-12) would call every face of the 1e-8 mesh degenerate
        p = m.positions * factor
        a, b, c = (p[m.faces[:, k]] for k in range(3))
        twice_area = np.linalg.norm(np.cross(b - a, c - a), axis=1)
        assert (twice_area < 1e-12).all()


def test_one_triangle_matches_reference(gl, gl_ctx, tmp_path):
    """A single triangle file (no normals: computed face normal) renders like the reference, both sides."""
    path = write_obj(tmp_path / "tri.obj", [(0, 0, 0), (1, 0, 0), (0, 1, 0.2)], [(0, 1, 2)])
    for phi in (1.5707963267948966, 4.71238898038469):  # front, then back (two-sided lighting)
        s = scene(**{"mesh.source": path, "camera.theta": 1.5707963267948966, "camera.phi": phi,
                     "light.directional": [0.2, 0.3, np.sin(phi)]})
        image, g, want = gl.frame(s)
        assert g["mask"].sum() > 100
        assert_basic_matches(image, g, want)


@pytest.mark.slow
def test_two_million_triangles_render_once():
    """2M-face sphere: upload and one 64x64 frame, equal to the reference, in a few seconds."""
    import time

    from renderer.gpu.pipeline import Renderer

    mesh = sphere(1002)
    assert mesh.n_faces >= 1_000_000
    big = Mesh(np.vstack([mesh.positions, mesh.positions * 0.5]), np.vstack([mesh.normals, mesh.normals]),
               np.vstack([mesh.uv, mesh.uv]), np.vstack([mesh.faces, mesh.faces + len(mesh.positions)]))
    assert big.n_faces >= 2_000_000
    with Renderer() as r:
        s = scene(**{"output.size": [64, 64]})
        image, g, want = Checked(r).frame(s, mesh=big)
        assert_basic_matches(image, g, want)
