"""Outline and post passes: inverted hull + crease lines, screen-space edges, paper grain.

Each pass exists only when a scene's effects ask for it (``OUTLINE_HULL``,
``OUTLINE_SCREEN``, ``PAPER_GRAIN``); :class:`ExtraPasses` builds its programs,
buffers and targets lazily and caches them. :func:`crease_edges` is plain
numpy: the mesh's crease and boundary edges for the hull method's lines.
"""
from __future__ import annotations

import math

import numpy as np

from renderer.gpu import programs as gp
from renderer.gpu.cache import PerObject
from renderer.gpu.shaderlib import compose

__all__ = ["crease_edges", "ExtraPasses", "LINE_LIFT"]

#: crease lines are lifted towards the eye by this many line half-widths (world units at their depth):
#: enough for faces up to atan(3) = 72 degrees from the view plane (shaders/lines.vert)
LINE_LIFT = 3.0


def crease_edges(positions, faces, *, crease_angle: float, weld: float = 1e-5) -> np.ndarray:
    """Edges whose faces meet at more than ``crease_angle`` degrees, plus boundary edges: ``(E, 2, 3)``.

    Vertices closer than ``weld`` (the mesh fits a unit sphere) count as one, so
    seams between patches or uv charts are neither creases nor boundaries.

    Examples
    --------
    >>> p = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    >>> f = np.array([[0, 1, 2], [0, 3, 1]])           # two faces folded by 90 degrees along edge 0-1
    >>> len(crease_edges(p, f, crease_angle=60)), len(crease_edges(p, f, crease_angle=120))
    (5, 4)
    """
    positions = np.asarray(positions, np.float64)
    faces = np.asarray(faces, np.int64)
    key = np.round(positions / weld).astype(np.int64)
    _, ids = np.unique(key, axis=0, return_inverse=True)
    ids = ids.reshape(-1)
    f = ids[faces]
    normals = np.cross(positions[faces[:, 1]] - positions[faces[:, 0]], positions[faces[:, 2]] - positions[faces[:, 0]])
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    normals = np.where(length > 1e-30, normals / np.maximum(length, 1e-300), 0.0)
    edges = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    corner = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])  # original vertex indices
    face_of = np.tile(np.arange(len(faces)), 3)
    sorted_edges = np.sort(edges, axis=1)
    keep = sorted_edges[:, 0] != sorted_edges[:, 1]
    sorted_edges, corner, face_of = sorted_edges[keep], corner[keep], face_of[keep]
    uniq, inverse, counts = np.unique(sorted_edges, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    order = np.argsort(inverse, kind="stable")
    first = np.r_[0, np.cumsum(counts)[:-1]]
    cos_limit = math.cos(math.radians(crease_angle))
    selected = counts != 2                                      # boundaries and non-manifold edges
    two = np.flatnonzero(counts == 2)
    fa, fb = face_of[order[first[two]]], face_of[order[first[two] + 1]]
    selected[two] = np.einsum("ij,ij->i", normals[fa], normals[fb]) < cos_limit
    rep = order[first[np.flatnonzero(selected)]]               # one occurrence of each selected edge
    return positions[corner[rep]].reshape(-1, 2, 3)


class ExtraPasses:
    """GPU side of the outline and post passes for one context (lazy, cached, released together)."""

    def __init__(self, ctx):
        self.ctx = ctx
        self._programs: dict = {}          # (vertex, fragment, geometry) stage files -> program
        self._fullscreen_vaos: dict = {}   # the same key -> VAO of the full-screen triangle
        self._fullscreen_vbo = None
        self._creases = PerObject()        # mesh -> {crease angle: (line vbo or None, vertex count, VAO or None)}
        self._targets: dict = {}           # ("geometry", size) -> framebuffer
        self._grains: dict = {}            # (shape, hash of the bytes) -> texture

    # -- cached objects --------------------------------------------------
    def _program(self, vertex: str, fragment: str, geometry: str | None = None):
        key = (vertex, fragment, geometry)
        if key not in self._programs:
            self._programs[key] = gp.build_program(self.ctx, compose(vertex), compose(fragment),
                                                   compose(geometry) if geometry else None)
        return self._programs[key]

    def _fullscreen(self, vertex: str, fragment: str):
        key = (vertex, fragment, None)
        if self._fullscreen_vbo is None:
            self._fullscreen_vbo = self.ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], "f4").tobytes())
        if key not in self._fullscreen_vaos:
            self._fullscreen_vaos[key] = self.ctx.vertex_array(self._program(vertex, fragment),
                                                               [(self._fullscreen_vbo, "2f", "in_corner")])
        return self._fullscreen_vaos[key]

    def _set(self, program, **values):
        for name, value in values.items():
            gp.set_uniform(program, name, value)

    # -- passes ----------------------------------------------------------
    def hull(self, vao_for, mesh, *, setup: dict, width_px: float, fov: float, height: int, ink, crease_angle: float):
        """Inverted hull (front faces culled) and, below 180 degrees, crease/boundary lines of the same width."""
        import moderngl

        ctx = self.ctx
        prog = self._program("hull.vert", "ink.frag")
        per_pixel = 2.0 * math.tan(math.radians(fov) / 2.0) / height
        self._set(prog, uViewProjection=setup["view_projection"], uOutlineWorld=width_px * per_pixel, uInk=ink)
        vao, count = vao_for(prog, mesh)
        ctx.enable(moderngl.CULL_FACE | moderngl.DEPTH_TEST)
        ctx.cull_face = "front"
        try:
            vao.render(moderngl.TRIANGLES, vertices=count)
        finally:
            ctx.cull_face = "back"
            ctx.disable(moderngl.CULL_FACE)
        if crease_angle >= 180.0:
            return
        per_angle = self._creases.get(mesh, dict)
        if float(crease_angle) not in per_angle:
            segments = crease_edges(mesh.positions, mesh.faces, crease_angle=crease_angle)
            vbo = vao = None
            if len(segments):
                vbo = ctx.buffer(np.ascontiguousarray(segments, np.float32).tobytes())
                vao = ctx.vertex_array(self._program("lines.vert", "ink.frag", "lines.geom"), [(vbo, "3f", "in_position")])
            per_angle[float(crease_angle)] = (vbo, 2 * len(segments), vao)
        _, n, vao = per_angle[float(crease_angle)]
        if not n:
            return
        lines = self._program("lines.vert", "ink.frag", "lines.geom")
        w, h = ctx.viewport[2:]
        # lift towards the eye: LINE_LIFT half-widths of the line in world units at the vertex's depth
        lift = LINE_LIFT * 0.5 * max(width_px, 1.0) * per_pixel
        self._set(lines, uViewProjection=setup["view_projection"], uViewport=(w, h), uOutlineWidth=width_px,
                  uEye=setup["eye"], uLineLift=lift, uDepthBias=2e-4, uInk=ink)
        vao.render(moderngl.LINES, vertices=n)

    def screen_edges(self, target, vao_for, mesh, *, setup: dict, width_px: float, crease_angle: float, ink):
        """G-buffer-lite pass (normal, eye distance) then a full-frame edge pass blended onto ``target``."""
        import moderngl

        ctx = self.ctx
        size = target.size
        key = ("geometry", size)
        if key not in self._targets:
            self._targets[key] = ctx.framebuffer([ctx.texture(size, 4, dtype="f4")], ctx.depth_renderbuffer(size))
        fbo = self._targets[key]
        prog = self._program("mesh.vert", "edges_gbuffer.frag")
        self._set(prog, uViewProjection=setup["view_projection"], uEye=setup["eye"], uUvScale=(1.0, 1.0))
        vao, count = vao_for(prog, mesh)
        fbo.use()
        fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        ctx.enable(moderngl.DEPTH_TEST)
        vao.render(moderngl.TRIANGLES, vertices=count)
        edges = self._program("fullscreen.vert", "edges_screen.frag")
        fbo.color_attachments[0].use(0)
        self._set(edges, uGeometry=0, uRadius=max(0.5 * width_px, 0.5), uInk=ink,
                  uCreaseCos=math.cos(math.radians(crease_angle)), uDepthTolerance=0.02)
        self._blend_onto(target, ("fullscreen.vert", "edges_screen.frag"), (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA))

    def paper(self, target, grain: np.ndarray, *, strength: float, scale: float):
        """Multiply the frame by the paper grain (``grain`` uint8, 255 = paper top)."""
        import moderngl

        key = (grain.shape, hash(grain.tobytes()))
        if key not in self._grains:
            tex = self.ctx.texture(grain.shape[::-1], 1, np.ascontiguousarray(grain, np.uint8).tobytes())
            tex.repeat_x = tex.repeat_y = True
            tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
            self._grains[key] = tex
        prog = self._program("fullscreen.vert", "paper.frag")
        self._grains[key].use(0)
        self._set(prog, uGrain=0, uStrength=strength, uScale=scale)
        self._blend_onto(target, ("fullscreen.vert", "paper.frag"), (moderngl.DST_COLOR, moderngl.ZERO))

    def _blend_onto(self, target, stages: tuple, blend_func):
        import moderngl

        ctx = self.ctx
        target.use()
        ctx.viewport = (0, 0) + tuple(target.size)
        ctx.disable(moderngl.DEPTH_TEST)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = blend_func
        try:
            self._fullscreen(*stages).render(moderngl.TRIANGLES, vertices=3)
        finally:
            ctx.disable(moderngl.BLEND)
            ctx.blend_func = (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA)
            ctx.enable(moderngl.DEPTH_TEST)

    def forget(self, mesh) -> None:
        """Release the crease lines made for ``mesh``."""
        for vbo, _, vao in (self._creases.pop(mesh) or {}).values():
            for obj in (vao, vbo):
                if obj is not None:
                    obj.release()

    def stats(self) -> dict:
        """GL objects held, by kind."""
        lines = [entry for per_angle in self._creases.values() for entry in per_angle.values()]
        return {"programs": len(self._programs),
                "buffers": sum(vbo is not None for vbo, _, _ in lines) + (self._fullscreen_vbo is not None),
                "vertex_arrays": len(self._fullscreen_vaos) + sum(vao is not None for _, _, vao in lines),
                "textures": len(self._grains), "framebuffers": len(self._targets)}

    def release(self):
        for mesh_lines in self._creases.values():
            for vbo, _, vao in mesh_lines.values():
                for obj in (vao, vbo):
                    if obj is not None:
                        obj.release()
        for vao in self._fullscreen_vaos.values():
            vao.release()
        if self._fullscreen_vbo is not None:
            self._fullscreen_vbo.release()
        for fbo in self._targets.values():
            for att in list(fbo.color_attachments) + [fbo.depth_attachment]:
                att.release()
            fbo.release()
        for obj in list(self._grains.values()) + list(self._programs.values()):
            obj.release()
        self.__init__(self.ctx)
