"""Edge anti-aliasing (``[output].aa = "edge"``): shade every pixel once, then smooth the geometric edges.

The scene's own programs are untouched: the frame is shaded once per pixel
into a colour texture with a depth texture. Then :class:`EdgeResolve` copies
it to the output and draws the mesh's edges once more (GL_LINES_ADJACENCY,
:func:`feature_edges`): the geometry stage ``shaders/aa_edge.geom`` keeps the
*feature* edges (silhouettes, found per frame; boundaries, creases, normal
seams and part boundaries, marked in the index buffer; and the curves where
parts pierce each other, :func:`renderer.meshes.intersections.part_crossings`,
computed once per mesh and appended by :func:`with_crossings`) as thin
screen-space quads. Each frame first drops on the CPU the edges that cannot be
silhouettes from this eye (:mod:`renderer.gpu.aa_prefilter`, a conservative
superset of what the geometry stage keeps: the image is the same), so the vertex
and geometry stages run over a few hundred edges instead of every mesh edge; the
geometry stage also drops an edge that the shading pass's depth hides all along
(sampled along the edge every pixel or less, in rows 1 px apart across the
pixels the fragment stage would test), so hidden contours cost no fragments.
``shaders/aa_edge.frag`` gives each pixel the edge crosses the mix of the
edge's two sides by the exact area the edge cuts from the pixel square
(:func:`box_coverage`); each side's colour is a Gaussian-weighted mean of the
3 x 3 pixels on that side, faded in from the edge, so it changes continuously
as the edge moves (less flicker than taking one neighbour), and pixels up to
``band`` px further fade back to their own colour. Each pixel takes the nearest
edge (a depth buffer holds the distance). Only the pixels along visible feature
edges run it; every per-edge constant of the fragment stage is computed once in
the geometry stage (llvmpipe runs each fragment instruction for every pixel of
the 4 x 4 blocks a quad touches, discarded or not).

Examples
--------
>>> import numpy as np
>>> box_coverage(np.array([[1.0, 0.0]]), np.array([0.25])).round(3).tolist()   # vertical edge 1/4 px right of centre
[0.75]
"""
from __future__ import annotations

import math

import numpy as np

from renderer.gpu.aa_prefilter import edge_planes, silhouette_rows
from renderer.gpu.cache import PerObject
from renderer.gpu.shaderlib import compose
from renderer.meshes.intersections import part_crossings

__all__ = ["box_coverage", "feature_edges", "with_crossings", "edge_targets", "EdgeResolve", "GRAZING_MARGIN"]

#: the prefilter keeps an edge whose apex may lie within this fraction of the image size of the edge line on
#: screen: about ten times the float32 error of the geometry stage's screen-space test (a few 1e-6 of the size)
GRAZING_MARGIN = 5e-5


def box_coverage(normal, distance) -> np.ndarray:
    """Area of the unit pixel square on the inner side of a straight edge (numpy twin of ``aa_coverage_pars``).

    Parameters
    ----------
    normal : (..., 2) array
        Unit normal of the edge, pointing inside.
    distance : (...) array
        Signed distance from the pixel centre to the edge, positive when the centre is inside.

    Returns
    -------
    (...) float64 array in [0, 1].

    Examples
    --------
    >>> n = np.array([[1.0, 1.0]]) / np.sqrt(2)
    >>> box_coverage(n, np.array([0.0])).tolist(), box_coverage(n, np.array([0.8])).tolist()
    ([0.5], [1.0])
    """
    n = np.abs(np.asarray(normal, np.float64))
    d = np.asarray(distance, np.float64)
    a, b = n.max(axis=-1), n.min(axis=-1)
    t = np.abs(d)
    inner = 0.5 * (a - b)
    u = t - inner
    ramp = inner / a + u / a - u * u / (2.0 * a * np.maximum(b, 1e-12))
    g = np.where(t <= inner, t / np.maximum(a, 1e-6), np.where(t < 0.5 * (a + b), ramp, 0.5))
    return np.clip(0.5 + np.sign(d) * g, 0.0, 1.0)


def feature_edges(positions, normals, faces, *, crease_angle: float, face_group=None,
                  weld: float = 1e-5) -> np.ndarray:
    """``(E, 4)`` uint32 GL_LINES_ADJACENCY indices, one row per mesh edge: ``apex1, a, b, apex2``.

    The apexes are the opposite vertices of the edge's two faces (vertices closer than
    ``weld`` are one), so the geometry stage can tell silhouettes per frame. A *static*
    feature edge gets ``apex2 = apex1``, which the geometry stage always takes as a feature:
    boundary and non-manifold edges, creases (faces meeting at more than ``crease_angle``
    degrees), normal seams (the faces' vertex normals differing by more than
    ``crease_angle``) and, with ``face_group`` (a label per face), part boundaries.

    Examples
    --------
    >>> p = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])
    >>> n = np.tile([0.0, 0, 1], (4, 1))
    >>> f = np.array([[0, 1, 2], [2, 1, 3]])            # a flat quad: one shared edge, four boundary edges
    >>> feature_edges(p, n, f, crease_angle=60).tolist()
    [[1, 2, 0, 1], [2, 0, 1, 2], [0, 1, 2, 3], [1, 3, 2, 1], [2, 1, 3, 2]]
    >>> feature_edges(p, n, f, crease_angle=60, face_group=[0, 1])[2].tolist()   # a part boundary: static
    [0, 1, 2, 0]
    """
    positions = np.asarray(positions, np.float64)
    faces = np.asarray(faces, np.int64).reshape(-1, 3)
    normals = np.asarray(normals, np.float64)
    _, ids = np.unique(np.round(positions / weld).astype(np.int64), axis=0, return_inverse=True)
    ids = ids.reshape(-1)
    fn = np.cross(positions[faces[:, 1]] - positions[faces[:, 0]], positions[faces[:, 2]] - positions[faces[:, 0]])
    fn /= np.maximum(np.linalg.norm(fn, axis=1, keepdims=True), 1e-300)
    a = faces.reshape(-1)                                # half-edge 3f+k: edge k of face f, a -> b, apex o
    b = faces[:, [1, 2, 0]].reshape(-1)
    o = faces[:, [2, 0, 1]].reshape(-1)
    face = np.repeat(np.arange(len(faces)), 3)
    ka, kb = ids[a], ids[b]
    keep = ka != kb
    swap = ka > kb
    lo, hi = np.where(swap, b, a), np.where(swap, a, b)  # original vertices in welded order
    key = np.minimum(ka, kb) * (int(ids.max()) + 1) + np.maximum(ka, kb)
    order = np.argsort(np.where(keep, key, -1), kind="stable")
    order = order[keep[order]]
    sk = key[order]
    starts = np.flatnonzero(np.r_[True, sk[1:] != sk[:-1]]) if len(sk) else np.zeros(0, np.int64)
    counts = np.diff(np.r_[starts, len(sk)])
    h1 = order[starts]
    h2 = order[np.minimum(starts + 1, len(order) - 1)]
    cos_limit = math.cos(math.radians(crease_angle))
    smooth = counts == 2
    smooth &= np.einsum("ij,ij->i", fn[face[h1]], fn[face[h2]]) >= cos_limit
    smooth &= np.einsum("ij,ij->i", normals[lo[h1]], normals[lo[h2]]) >= cos_limit
    smooth &= np.einsum("ij,ij->i", normals[hi[h1]], normals[hi[h2]]) >= cos_limit
    if face_group is not None:
        g = np.asarray(face_group)
        smooth &= g[face[h1]] == g[face[h2]]
    apex2 = np.where(smooth, o[h2], o[h1])
    return np.ascontiguousarray(np.stack([o[h1], a[h1], b[h1], apex2], axis=1), np.uint32)


def with_crossings(positions, index, segments) -> tuple:
    """``(positions, index)`` with each crossing segment appended as a static feature edge ``a, a, b, a``.

    ``segments`` (:func:`renderer.meshes.intersections.part_crossings`) lie inside faces, on no mesh
    edge; their ends become new vertices after the mesh's own.

    Examples
    --------
    >>> p, i = with_crossings(np.zeros((3, 3)), np.zeros((0, 4), np.uint32), np.ones((1, 2, 3)))
    >>> p.shape, i.tolist()
    ((5, 3), [[3, 3, 4, 3]])
    """
    positions = np.asarray(positions, np.float64)
    segments = np.asarray(segments, np.float64).reshape(-1, 2, 3)
    a = len(positions) + 2 * np.arange(len(segments), dtype=np.int64)
    rows = np.stack([a, a, a + 1, a], axis=1).astype(np.uint32)
    return (np.concatenate([positions, segments.reshape(-1, 3)]),
            np.ascontiguousarray(np.concatenate([np.asarray(index, np.uint32).reshape(-1, 4), rows]), np.uint32))


def edge_targets(ctx, cache: dict, size: tuple) -> tuple:
    """``(draw, resolve, nearest)`` framebuffers of ``size`` (made once, kept in ``cache``).

    draw: RGBA8 colour texture + depth texture (the shading pass); resolve: RGBA8 (what is read
    back); nearest: resolve's colour with a depth buffer of its own, for the edge pass (each
    pixel takes the edge nearest to its centre).
    """
    key = ("edge", size)
    if key not in cache:
        draw = ctx.framebuffer([ctx.texture(size, 4)], ctx.depth_texture(size))
        colour = ctx.renderbuffer(size, 4)
        cache[key] = (draw, ctx.framebuffer([colour]), ctx.framebuffer([colour], ctx.depth_renderbuffer(size)))
    return cache[key]


class EdgeResolve:
    """The edge pass of one context: its program and, per mesh, position and feature-edge buffers.

    With ``prefilter`` (the default) each frame draws only the rows
    :func:`renderer.gpu.aa_prefilter.silhouette_rows` keeps (static features and possible
    silhouettes, written to a dynamic index buffer); without, every edge of the mesh (the same
    image: the geometry stage decides either way).
    """

    def __init__(self, ctx, *, prefilter: bool = True):
        self.ctx = ctx
        self.prefilter = prefilter
        self._program_object = None
        self._edges_of = PerObject()   # mesh -> {crease angle: (vbo, ibo, vao, rows, planes or None)}
        self._crossings_of = PerObject()   # mesh -> (S, 2, 3) segments where its parts pierce each other

    def _program(self):
        if self._program_object is None:
            from renderer.gpu.programs import build_program

            vertex, geometry, fragment = compose("aa_edge.vert"), compose("aa_edge.geom"), compose("aa_edge.frag")
            self._program_object = build_program(self.ctx, vertex, fragment, geometry)
        return self._program_object

    def _edges(self, mesh, crease_angle: float):
        """``(vbo, ibo, vao, rows, planes)`` of the mesh's edges (built once per mesh and crease angle).

        ``rows``: the ``(E, 4)`` index rows; ``planes``: their :func:`edge_planes` (with the prefilter).
        """
        per_angle = self._edges_of.get(mesh, dict)
        key = float(crease_angle)
        if key not in per_angle:
            group = np.zeros(mesh.n_faces, np.int64)
            for k, members in enumerate(mesh.groups.values()):
                group[np.asarray(members, np.int64)] = k
            index = feature_edges(mesh.positions, mesh.normals, mesh.faces, crease_angle=crease_angle,
                                  face_group=group)
            positions, index = with_crossings(mesh.positions, index, self._crossings_of.get(
                mesh, lambda: part_crossings(mesh.positions, mesh.faces, group)))
            vbo = self.ctx.buffer(np.ascontiguousarray(positions, np.float32).tobytes())
            ibo = (self.ctx.buffer(index.tobytes(), dynamic=self.prefilter) if index.size
                   else self.ctx.buffer(reserve=16))   # a mesh without edges: GL buffers cannot be empty
            vao = self.ctx.vertex_array(self._program(), [(vbo, "3f", "in_position")], index_buffer=ibo,
                                        index_element_size=4)
            planes = edge_planes(positions, index) if self.prefilter else None
            per_angle[key] = (vbo, ibo, vao, index, planes)
        return per_angle[key]

    def _rows_to_draw(self, edges, setup: dict, size: tuple) -> int:
        """Index count to draw this frame; with the prefilter, the kept rows written into the index buffer."""
        _, ibo, _, rows, planes = edges
        if planes is None:
            return int(rows.size)
        projection = np.asarray(setup["projection"], np.float64)
        scale = min(abs(projection[0, 0]) * size[0], abs(projection[1, 1]) * size[1]) / 2.0
        keep = silhouette_rows(planes, setup["eye"], pixels_per_unit=scale, margin_px=GRAZING_MARGIN * max(size))
        kept = rows.take(np.flatnonzero(keep), axis=0)
        if kept.size:
            ibo.orphan(rows.nbytes)   # a fresh store: no wait on a frame still reading the last rows
            ibo.write(kept.tobytes())
        return int(kept.size)

    def resolve(self, draw, target, mesh, *, setup: dict, crease_angle: float, nearest, depth_tolerance: float = 0.02,
                side_fade: float = 0.5, sigma: float = 1.3, band: float = 1.0) -> None:
        """Copy ``draw``'s colour to ``target``, then redraw the pixels along visible feature edges.

        ``nearest`` shares ``target``'s colour and has a depth buffer (:func:`edge_targets`). Each
        side's colour is the mean of the 3 x 3 pixels on that side, Gaussian-weighted (``sigma`` px)
        by distance from the edge's nearest point and faded in over ``side_fade`` px from the edge;
        pixels up to ``band`` px beyond those the edge crosses fade back to their own colour.
        """
        import moderngl

        from renderer.scene.camera import clip_planes
        from renderer.gpu.programs import set_uniform

        ctx = self.ctx
        ctx.copy_framebuffer(target, draw)
        prog = self._program()
        edges = self._edges(mesh, crease_angle)
        vao, count = edges[2], self._rows_to_draw(edges, setup, tuple(target.size))
        near, far = clip_planes(float(np.linalg.norm(setup["eye"])))
        draw.color_attachments[0].use(0)
        draw.depth_attachment.use(1)
        for name, value in (("uColor", 0), ("uDepth", 1), ("uViewProjection", setup["view_projection"]),
                            ("uViewport", tuple(float(v) for v in target.size)), ("uNear", near), ("uFar", far),
                            ("uDepthTolerance", depth_tolerance), ("uSideFade", side_fade),
                            ("uFalloff", -math.log2(math.e) / sigma ** 2), ("uBand", band)):
            set_uniform(prog, name, value)
        nearest.color_mask = (False, False, False, False)   # clear only the depth: the distance to the nearest edge
        nearest.clear(depth=1.0)
        nearest.color_mask = (True, True, True, True)
        nearest.use()
        ctx.viewport = (0, 0) + tuple(target.size)
        if count:
            vao.render(moderngl.LINES_ADJACENCY, vertices=count)

    def forget(self, mesh) -> None:
        """Release the edge buffers made for ``mesh``."""
        self._crossings_of.pop(mesh)
        for vbo, ibo, vao, *_ in (self._edges_of.pop(mesh) or {}).values():
            for part in (vao, vbo, ibo):
                part.release()

    def stats(self) -> dict:
        """GL objects held, by kind."""
        edges = [e for per_angle in self._edges_of.values() for e in per_angle.values()]
        return {"programs": int(self._program_object is not None), "buffers": 2 * len(edges),
                "vertex_arrays": len(edges), "textures": 0, "framebuffers": 0}

    def release(self):
        for per_angle in self._edges_of.values():
            for vbo, ibo, vao, *_ in per_angle.values():
                for part in (vao, vbo, ibo):
                    part.release()
        if self._program_object is not None:
            self._program_object.release()
        self.__init__(self.ctx, prefilter=self.prefilter)
