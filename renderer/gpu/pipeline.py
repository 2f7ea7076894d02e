"""The GL pipeline: GPU resources for scenes, created lazily and cached, and the passes that draw them.

A :class:`Renderer` owns every GPU object it makes: programs (keyed by stage
files and defines), mesh buffers and VAOs, atlas and ramp textures,
framebuffers. It builds only what a scene's :func:`renderer.scene.effects`
call for: a scene without highlights compiles no specular code and loads no
specular ramp; an atlas or ramp is generated (hatchgen.presets, disk-cached)
only when the scene samples it.

This module holds the caches and the order of a frame; the GPU work it
orders lives in :mod:`renderer.gpu`: ``programs`` (compose, compile, VAOs),
``scene_textures`` (atlas, ramps, paper grain), ``bindings`` (uniforms and
texture units of a draw), ``frame`` (render targets, readback, release),
``edges`` (outline and paper passes).

Examples
--------
>>> from renderer.scene import parse_scene
>>> with Renderer() as r:
...     image = r.render(parse_scene({"output": {"size": [32, 24], "samples": 0}, "style": {"shader": "basic"}}))
...     sorted(r.stats())
['buffers', 'framebuffers', 'programs', 'textures', 'vertex_arrays']
>>> image.shape, image.dtype.name
((24, 32, 3), 'uint8')
"""
from __future__ import annotations

import numpy as np

from renderer.gpu import frame
from renderer.gpu import programs as gp
from renderer.gpu import textures as gt
from renderer.gpu.bindings import bind_scene
from renderer.gpu.cache import PerObject
from renderer.gpu.context import make_current
from renderer.gpu.scene_textures import SceneTextures, TextureCache
from renderer.scene import Scene, effects
from renderer.scene.effects import aa_method, edge_band
from renderer.scene.shaders import REGISTRY, SHADER

__all__ = ["Renderer", "render", "camera_setup", "renderer_or_new"]


def _current(method):
    """Run a GL method with the renderer's context current."""
    import functools

    @functools.wraps(method)
    def wrapper(self, *args, **kwargs):
        make_current(self.ctx)
        return method(self, *args, **kwargs)

    return wrapper


def camera_setup(scene: Scene) -> dict:
    """Eye, light (vec4: w=0 directional), view-projection matrix and notes, in float64.

    Examples
    --------
    >>> from renderer.scene import parse_scene
    >>> setup = camera_setup(parse_scene({"camera": {"theta": 1.5707963, "phi": 0.0, "r": 5}}))
    >>> setup["eye"].round(3).tolist(), setup["view_projection"].shape
    ([5.0, 0.0, 0.0], (4, 4))
    """
    from renderer.scene import camera as cam

    theta, phi, r, notes = cam.clamp_orbit(scene.camera.theta, scene.camera.phi, scene.camera.r)
    eye = np.asarray(cam.orbit_position(theta, phi, r), np.float64)
    view = cam.look_at(eye, np.zeros(3), np.array([0.0, 1.0, 0.0]))
    w, h = scene.output.size
    dist = float(np.linalg.norm(eye))
    near, far = cam.clip_planes(dist)
    proj = cam.perspective(scene.camera.fov, w / h, near, far)
    li = scene.light
    if li.directional is not None:
        d = np.asarray(li.directional, np.float64)
        light = np.append(d / np.linalg.norm(d), 0.0)
    elif li.position is not None:
        light = np.append(np.asarray(li.position, np.float64), 1.0)
    else:
        lt, lp, lr, lnotes = cam.clamp_orbit(li.theta, li.phi, li.r, name="light")
        notes = list(notes) + list(lnotes)
        light = np.append(np.asarray(cam.orbit_position(lt, lp, lr), np.float64), 1.0)
    return {"eye": eye, "light": light, "view": view, "projection": proj,
            "view_projection": np.asarray(proj, np.float64) @ np.asarray(view, np.float64), "notes": list(notes)}


class Renderer:
    """Draws scenes; keeps GPU objects between frames. Use it as a context manager::

        with Renderer() as r:
            image = r.render(scene)

    Leaving the ``with`` block releases every GPU object (and the context if this renderer made it).

    Parameters
    ----------
    ctx : moderngl.Context, optional
        Shared context (tests, the viewer); default: a new headless EGL context, owned and released here.
    """

    def __init__(self, ctx=None):
        if ctx is None:
            from renderer.gpu.context import create_context

            ctx = create_context()
            self._owns_ctx = True
        else:
            self._owns_ctx = False
        self.ctx = ctx
        self._released = False
        self._sources: dict = {}        # (fragment, features, values) -> (vertex, fragment) GLSL
        self._programs: dict = {}       # (vertex, fragment) GLSL -> program
        self._meshes: dict = {}         # (source, tessellation) -> Mesh
        self._mesh_buffers = PerObject()  # Mesh -> {"faces" | "parts": (vbo, ibo, count, PerObject program -> VAO)}
        self._views = PerObject()         # Mesh -> {(theta, phi): default view or None} ([camera].auto)
        self._seamless = PerObject()      # Mesh -> {stroke density: the mesh with its seamless uv}
        self._textures = TextureCache()
        self._framebuffers: dict = {}   # see renderer.gpu.frame
        self._passes = None             # renderer.gpu.edges.ExtraPasses, made when a scene asks for a pass
        self._edge_resolve = None       # renderer.gpu.aa_edge.EdgeResolve, made when a scene asks for aa = "edge"
        self.notes: list = []

    def __enter__(self) -> "Renderer":
        return self

    def __exit__(self, *exc) -> None:
        self.release()

    def stats(self) -> dict:
        """GL objects this renderer holds, by kind: programs, buffers, vertex_arrays, textures, framebuffers.

        Constant from frame to frame once every scene drawn has been drawn once (the long-run check).
        """
        entries = [e for buffers in self._mesh_buffers.values() for e in buffers.values()]
        fbos = {id(f) for v in self._framebuffers.values() for f in (v if isinstance(v, tuple) else (v,))}
        out = {"programs": len(self._programs), "buffers": sum(1 + (ibo is not None) for _, ibo, *_ in entries),
               "vertex_arrays": sum(len(vaos) for *_, vaos in entries),
               "textures": self._textures.texture_count(), "framebuffers": len(fbos)}
        for extra in (self._passes, self._edge_resolve):
            if extra is not None:
                for kind, n in extra.stats().items():
                    out[kind] += n
        return out

    def forget(self, mesh) -> None:
        """Release the GPU objects made for ``mesh`` (buffers, VAOs, crease lines); the next draw remakes them."""
        make_current(self.ctx)
        for vbo, ibo, _, vaos in (self._mesh_buffers.pop(mesh) or {}).values():
            for vao in vaos.values():
                vao.release()
            vbo.release()
            if ibo is not None:   # the direction field has a vertex buffer only
                ibo.release()
        for extra in (self._passes, self._edge_resolve):
            if extra is not None:
                extra.forget(mesh)
        self._views.pop(mesh)
        for mapped in (self._seamless.pop(mesh) or {}).values():
            self.forget(mapped)
        self._meshes = {k: m for k, m in self._meshes.items() if m is not mesh}

    # -- resources -------------------------------------------------------
    def mesh(self, scene: Scene):
        """The scene's :class:`renderer.meshes.Mesh` (cached by source and tessellation)."""
        from renderer.meshes import load_mesh

        key = (scene.mesh.source, scene.mesh.tessellation, scene.mesh.crease_angle, scene.mesh.normals)
        if key not in self._meshes:
            self._meshes[key] = load_mesh(scene.mesh.source, base_dir=scene.base_dir,
                                          tessellation=scene.mesh.tessellation, crease_angle=scene.mesh.crease_angle,
                                          normals=scene.mesh.normals)
        return self._meshes[key]

    def framed(self, scene: Scene, mesh) -> tuple:
        """``(scene, notes)``: with ``[camera].auto``, the camera turned toward a model it would see edge-on
        (:func:`renderer.meshes.framing.default_view`, cached per mesh and view); else ``scene`` as it is."""
        if not scene.camera.auto:
            return scene, []
        import dataclasses

        from renderer.meshes.framing import default_view

        key = (scene.camera.theta, scene.camera.phi)
        views = self._views.get(mesh, dict)
        if key not in views:
            views[key] = default_view(mesh.positions, mesh.faces, theta=scene.camera.theta, phi=scene.camera.phi)
        view = views[key]
        if view is None:
            return scene, []
        camera = dataclasses.replace(scene.camera, theta=view["theta"], phi=view["phi"], auto=False)
        return dataclasses.replace(scene, camera=camera), [view["note"]]

    def sources(self, scene: Scene, *, fragment: str | None = None, atlas=None) -> tuple:
        """(vertex, fragment) GLSL the scene's program is built from (composed, not compiled).

        ``atlas`` (a :class:`hatchgen.atlas.Atlas`) replaces the scene's own, as in :meth:`draw`.
        """
        fragment = fragment or scene.style.shader
        features, values = gp.scene_program_features(
            scene, fragment, tones=lambda: self._scene_textures(scene, atlas).atlas().tones)
        key = (fragment, frozenset(features), tuple(sorted(values.items())))
        if key not in self._sources:  # composing reads the shader files: once per feature set, not per frame
            self._sources[key] = gp.program_sources(fragment, features, values)
        return self._sources[key]

    def _program(self, scene: Scene, fragment: str | None = None, *, atlas=None):
        vs, fs = self.sources(scene, fragment=fragment, atlas=atlas)
        key = (vs, fs)
        if key not in self._programs:
            self._programs[key] = gp.build_program(self.ctx, vs, fs)
        return self._programs[key]

    def _vao(self, program, mesh, order=None):
        """VAO of ``mesh`` for ``program``; ``order`` (faces grouped by part) gives a reordered index buffer."""
        buffers = self._mesh_buffers.get(mesh, dict)
        layout = "faces" if order is None else "parts"
        if layout not in buffers:
            vbo, ibo, count = gp.mesh_buffers(self.ctx, mesh)
            if order is not None:
                ibo.write(np.ascontiguousarray(mesh.faces[order].reshape(-1), np.uint32).tobytes())
            buffers[layout] = (vbo, ibo, count, PerObject())
        vbo, ibo, count, vaos = buffers[layout]
        field = self._field_buffer(mesh) if gp.uses_field(program) else None
        return vaos.get(program, lambda: gp.build_vao(self.ctx, program, vbo, ibo, field)), count

    def mapped_mesh(self, scene: Scene, mesh):
        """The mesh a draw of ``scene`` uploads: ``mesh`` itself, or with ``MAPPING_SEAMLESS`` the mesh with its
        seamless uv at the scene's stroke density (:func:`renderer.meshes.seamless.seamless_mesh`, computed once
        per mesh and density, disk-cached; same faces in the same order, so parts and face groups hold)."""
        if "MAPPING_SEAMLESS" not in effects(scene):
            return mesh
        density = float(scene.style.stroke_density)
        meshes = self._seamless.get(mesh, dict)
        if density not in meshes:
            from renderer.meshes.seamless import seamless_mesh

            meshes[density] = seamless_mesh(mesh, density=density)
        return meshes[density]

    def _field_buffer(self, mesh):
        """The mesh's direction field (``T T^T`` per vertex) as a vertex buffer, computed once per mesh (disk-cached)."""
        buffers = self._mesh_buffers.get(mesh, dict)
        if "field" not in buffers:
            from renderer.meshes.directions import direction_field, field_tensor

            buffers["field"] = (gp.field_buffer(self.ctx, field_tensor(direction_field(mesh))), None, 0, PerObject())
        return buffers["field"][0]

    def _scene_textures(self, scene: Scene, atlas=None) -> SceneTextures:
        """The textures ``scene`` samples, made on first use (``atlas``, when given, replaces its own)."""
        return SceneTextures(self.ctx, self._textures, scene, atlas=atlas)

    # -- passes ----------------------------------------------------------
    @_current
    def draw(self, scene: Scene, *, mesh=None, atlas=None):
        """Draw the scene into the cached framebuffer (resolved when MSAA) and return that framebuffer.

        ``mesh`` / ``atlas`` (a :class:`hatchgen.atlas.Atlas`) replace the scene's own when given
        (``atlas`` for every mesh part). No readback: benchmarks time this, bounded by ``ctx.finish()``.
        """
        return self._draw(scene, mesh, atlas)

    def _draw(self, scene: Scene, mesh, atlas):
        import moderngl

        ctx = self.ctx
        mesh = mesh if mesh is not None else self.mesh(scene)
        scene, view_notes = self.framed(scene, mesh)
        setup = camera_setup(scene)
        self.notes = list(getattr(mesh, "notes", [])) + view_notes + setup["notes"]
        order, items = self._draw_items(scene, mesh)  # one draw call per mesh part (one in all without parts)
        size = tuple(scene.output.size)
        aa = aa_method(scene)
        samples = frame.check_samples(ctx, scene.output.samples)  # a count this GL cannot do is bad input either way
        if aa == "edge":
            from renderer.gpu.aa_edge import edge_targets

            draw, resolve, nearest = edge_targets(ctx, self._framebuffers, size)
        else:
            draw, resolve = frame.color_targets(ctx, self._framebuffers, size, samples if aa == "msaa" else 0)
            nearest = None
        frame.begin(ctx, draw, size, (*scene.output.background, 1.0))
        for part_scene, first, count in items:
            fragment = part_scene.style.shader
            program = self._program(part_scene, atlas=atlas)
            bind_scene(program, part_scene, fragment, setup, self._scene_textures(part_scene, atlas))
            vao, total = self._vao(program, self.mapped_mesh(part_scene, mesh), order)
            ctx.wireframe = REGISTRY[fragment].lines
            try:
                vao.render(moderngl.TRIANGLES, vertices=total if count is None else count, first=first)
            finally:
                ctx.wireframe = False
        self._frame_passes(scene, mesh, setup, draw, resolve, nearest)
        return resolve

    def _draw_items(self, scene: Scene, mesh) -> tuple:
        """``(face order or None, [(scene, first index, count or None)])``: the base scene, or one per part."""
        if not scene.parts:
            return None, [(scene, 0, None)]
        from pathlib import Path

        from renderer.gpu.parts import part_ranges

        names = [p.name for p in scene.parts]
        order, ranges = part_ranges(mesh.groups, mesh.n_faces, names, mesh_name=Path(scene.mesh.source).name)
        scenes = {name: scene.part(name) for name in names}
        base = scene.part("")
        return order, [(scenes.get(group, base), first, count) for group, first, count in ranges]

    def _frame_passes(self, scene: Scene, mesh, setup: dict, draw, resolve, nearest=None):
        """Whole-frame passes the scene asks for: hull outline (before the MSAA or edge resolve), screen edges, paper.

        ``nearest``: the edge-AA target with its own depth buffer (:func:`renderer.gpu.aa_edge.edge_targets`), for
        a scene with edge AA.
        """
        feats = effects(scene)
        st = scene.style
        passes = None
        if feats & {"OUTLINE_HULL", "OUTLINE_SCREEN", "PAPER_GRAIN"}:
            from renderer.gpu.edges import ExtraPasses

            if self._passes is None:
                self._passes = ExtraPasses(self.ctx)
            passes = self._passes
        if "OUTLINE_HULL" in feats:
            passes.hull(self._vao, mesh, setup=setup, width_px=st.outline_width, fov=scene.camera.fov,
                        height=scene.output.size[1], ink=st.ink, crease_angle=st.crease_angle)
        if "AA_EDGE" in feats:
            from renderer.gpu.aa_edge import EdgeResolve

            if self._edge_resolve is None:
                self._edge_resolve = EdgeResolve(self.ctx)
            self._edge_resolve.resolve(draw, resolve, mesh, setup=setup, crease_angle=st.crease_angle, nearest=nearest,
                                       band=edge_band(scene))
        elif draw is not resolve:
            self.ctx.copy_framebuffer(resolve, draw)
        if "OUTLINE_SCREEN" in feats:
            passes.screen_edges(resolve, self._vao, mesh, setup=setup, width_px=st.outline_width,
                                crease_angle=st.crease_angle, ink=st.ink)
        if "PAPER_GRAIN" in feats:
            grain = self._scene_textures(scene).paper_grain()
            passes.paper(resolve, grain, strength=st.paper_strength, scale=st.paper_scale)

    @_current
    def render(self, scene: Scene, *, mesh=None, atlas=None) -> np.ndarray:
        """The frame as an (H, W, 3) uint8 array, row 0 at the top."""
        return frame.read_color(self.draw(scene, mesh=mesh, atlas=atlas), tuple(scene.output.size))

    @_current
    def gbuffer(self, scene: Scene, *, mesh=None) -> dict:
        """Float G-buffer rendered by GL (no MSAA), row 0 at the top.

        Returns ``position`` (H,W,3) world, ``normal`` (H,W,3) the final unit N (flipped toward the
        viewer), ``uv`` (H,W,2) = mesh uv x ``[style].uv_scale``, ``lighting`` and ``spec`` (H,W)
        float32 (per fragment, with highlights), ``mask`` (H,W) bool, plus ``eye``, ``light`` (vec4) and
        ``view_projection`` (4x4, clip = M [X, 1]: the framed camera the frame was drawn with).
        """
        import moderngl

        ctx = self.ctx
        mesh = mesh if mesh is not None else self.mesh(scene)
        scene = self.framed(scene, mesh)[0]
        setup = camera_setup(scene)
        program = self._program(scene, SHADER.gbuffer)
        bind_scene(program, scene, SHADER.gbuffer, setup, self._scene_textures(scene))
        vao, count = self._vao(program, self.mapped_mesh(scene, mesh))
        size = tuple(scene.output.size)
        fbo = frame.gbuffer_target(ctx, self._framebuffers, size)
        frame.begin(ctx, fbo, size, (0.0, 0.0, 0.0, 0.0))
        vao.render(moderngl.TRIANGLES, vertices=count)
        planes = frame.read_planes(fbo, size, 3)
        return {"position": planes[0][..., :3].copy(), "mask": planes[0][..., 3] > 0.5,
                "normal": planes[1][..., :3].copy(), "uv": planes[2][..., :2].copy(),
                "lighting": planes[2][..., 2].copy(), "spec": planes[2][..., 3].copy(),
                "eye": setup["eye"], "light": setup["light"], "view_projection": setup["view_projection"]}

    def make_current(self) -> None:
        """Make this renderer's context current (another context, e.g. a second renderer's, may have been)."""
        make_current(self.ctx)

    def release(self):
        """Release every GPU object (and the context if this renderer created it); a second call does nothing."""
        if self._released:
            return
        make_current(self.ctx)
        self._release_objects()
        if self._owns_ctx:
            self.ctx.release()
        self._released = True

    def release_framebuffers(self):
        """Release the cached framebuffers only (the next draw re-creates them at its size; the viewer's resize)."""
        make_current(self.ctx)
        frame.release_framebuffers(self.ctx, self._framebuffers, rebind_default=not self._owns_ctx)
        self._framebuffers = {}

    def _release_objects(self):
        for mesh_buffers in self._mesh_buffers.values():
            for vbo, ibo, _, vaos in mesh_buffers.values():
                for vao in vaos.values():
                    vao.release()
                vbo.release()
                if ibo is not None:
                    ibo.release()
        for prog in self._programs.values():
            prog.release()
        self._textures.release()
        for extra in (self._passes, self._edge_resolve):
            if extra is not None:
                extra.release()
        frame.release_framebuffers(self.ctx, self._framebuffers, rebind_default=not self._owns_ctx)
        self._programs, self._meshes, self._sources, self._framebuffers = {}, {}, {}, {}
        self._mesh_buffers, self._views, self._passes, self._edge_resolve = PerObject(), PerObject(), None, None
        self._seamless = PerObject()


def render(scene: Scene, *, mesh=None, atlas=None) -> np.ndarray:
    """Render one scene with a temporary :class:`Renderer` (convenience; reuse a Renderer for many frames)."""
    with Renderer() as r:
        return r.render(scene, mesh=mesh, atlas=atlas)


def renderer_or_new(renderer=None):
    """``with renderer_or_new(renderer) as r``: ``renderer`` itself (left open), or a new :class:`Renderer`
    released at the end of the block (functions that take an optional renderer)."""
    import contextlib

    return contextlib.nullcontext(renderer) if renderer is not None else Renderer()
