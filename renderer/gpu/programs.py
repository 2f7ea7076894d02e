"""Programs and vertex arrays: compose stage files with a scene's features, compile once, cache by key."""
from __future__ import annotations

import numpy as np

from renderer.gpu.shaderlib import SHADER_FEATURES, compose
from renderer.scene.shaders import REGISTRY, SHADER

__all__ = ["scene_program_features", "program_sources", "build_program", "mesh_buffers", "build_vao", "set_uniform"]

#: shader name -> fragment stage file (from the registry, renderer.scene.shaders)
STAGES = {name: shader.stage for name, shader in REGISTRY.items()}


def scene_program_features(scene, fragment: str, *, tones) -> tuple:
    """(features, valued defines) of the program that draws ``scene`` with the ``fragment`` stage.

    ``tones`` is a callable giving the atlas's tone count; it is called only when the program
    needs it (array mode), so a scene that samples no atlas generates none.

    Examples
    --------
    >>> from renderer.scene import parse_scene
    >>> features, values = scene_program_features(parse_scene({}), "penink", tones=lambda: 5)
    >>> "MODE_ARRAY" in features, values
    (True, {'TONE_COUNT': '5.0', 'TONE_LAYERS': '2.0'})
    """
    from renderer.gpu.textures import packed_layer_count
    from renderer.scene.effects import effects

    features = set(effects(scene))
    values = {}
    if fragment == SHADER.gbuffer:
        features = ({f for f in features if f.startswith("SHADER_") or f in ("MAPPING_OBJECT", "MAPPING_AXES", "MAPPING_DRAWN",
                                                                            "MAPPING_SEAMLESS")}
                    | {"SHADER_GBUFFER", "FRAGMENT_LIGHTING", "HIGHLIGHTS"})
    elif "MODE_ARRAY" in features:
        count = tones()
        values = {"TONE_COUNT": f"{float(count):.1f}", "TONE_LAYERS": f"{float(packed_layer_count(count)):.1f}"}
    return features, values


def program_sources(fragment: str, features, values: dict | None = None) -> tuple:
    """(vertex source, fragment source) for a fragment stage name and a feature set.

    ``features`` may include state-only features (MSAA, MIPMAP): they are not defines.
    ``values`` adds valued defines (``TONE_COUNT``...).
    """
    defines = {name: True for name in sorted(features) if name in SHADER_FEATURES}
    defines.update(values or {})
    return compose("mesh.vert", defines=defines), compose(STAGES[fragment], defines=defines)


def build_program(ctx, vertex_source: str, fragment_source: str, geometry_source: str | None = None):
    """Compile and link; a compiler message keeps the ``// files:`` map of the composed sources."""
    import moderngl

    stages = {"vertex_shader": vertex_source, "fragment_shader": fragment_source}
    if geometry_source is not None:
        stages["geometry_shader"] = geometry_source
    try:
        return ctx.program(**stages)
    except moderngl.Error as exc:
        files = fragment_source.splitlines()[1] + " | vertex " + vertex_source.splitlines()[1]
        if geometry_source is not None:
            files += " | geometry " + geometry_source.splitlines()[1]
        raise RuntimeError(f"shader compile/link failed: {exc}\n{files}") from None


def mesh_buffers(ctx, mesh) -> tuple:
    """Interleaved float32 vertex buffer (position, normal, uv) and uint32 index buffer.

    Uses :meth:`Mesh.vertex_array`, which shifts each uv chart by an integer in
    float64 first, so uv far from the origin keeps float32 precision.
    """
    vertices = np.ascontiguousarray(mesh.vertex_array(), dtype=np.float32)
    indices = np.ascontiguousarray(mesh.index_array(), dtype=np.uint32)
    return ctx.buffer(vertices.tobytes()), ctx.buffer(indices.tobytes()), int(indices.size)


def uses_field(program) -> bool:
    """Whether ``program`` reads the mesh's direction field (``in_field_*`` attributes, DIRECTION_SURFACE)."""
    return program.get("in_field_diagonal", None) is not None or program.get("in_field_off_diagonal", None) is not None


def field_buffer(ctx, field_tensor):
    """A float32 vertex buffer of the direction field's ``T T^T`` (N, 6): xx, yy, zz, xy, yz, xz."""
    return ctx.buffer(np.ascontiguousarray(field_tensor, dtype=np.float32).tobytes())


def build_vao(ctx, program, vbo, ibo, field_vbo=None):
    """A VAO over the interleaved buffer (+ the field buffer); attributes the compiler stripped become padding."""
    parts, names = [], []
    for name, fmt, pad in (("in_position", "3f", "12x"), ("in_normal", "3f", "12x"), ("in_texcoord_0", "2f", "8x")):
        if program.get(name, None) is not None:
            parts.append(fmt)
            names.append(name)
        else:
            parts.append(pad)
    content = [(vbo, " ".join(parts), *names)]
    if field_vbo is not None:
        fparts, fnames = [], []
        for name in ("in_field_diagonal", "in_field_off_diagonal"):
            if program.get(name, None) is not None:
                fparts.append("3f")
                fnames.append(name)
            else:
                fparts.append("12x")
        content.append((field_vbo, " ".join(fparts), *fnames))
    return ctx.vertex_array(program, content, index_buffer=ibo, index_element_size=4)


def set_uniform(program, name: str, value):
    """Set a uniform if the program kept it (unused uniforms are optimized away)."""
    member = program.get(name, None)
    if member is None:
        return False
    if isinstance(value, np.ndarray) and value.shape == (4, 4):
        member.write(np.ascontiguousarray(value.T, dtype=np.float32).tobytes())  # column-major
    else:
        member.value = tuple(float(v) for v in value) if isinstance(value, (tuple, list, np.ndarray)) else value
    return True
