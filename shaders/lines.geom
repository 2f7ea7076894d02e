#version 330 core
// A line segment -> a screen-aligned quad of uOutlineWidth pixels (with square caps), pulled
// towards the viewer by uDepthBias (NDC) so lines on the surface win the depth test.
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
uniform vec2 uViewport;
uniform float uOutlineWidth;
uniform float uDepthBias;

void main() {
    vec4 a = gl_in[0].gl_Position;
    vec4 b = gl_in[1].gl_Position;
    if (a.w <= 1e-6 || b.w <= 1e-6) return;   // behind the eye: skip (the camera frames the mesh)
    vec2 sa = a.xy / a.w * 0.5 * uViewport;
    vec2 sb = b.xy / b.w * 0.5 * uViewport;
    vec2 d = sb - sa;
    d = dot(d, d) > 1e-12 ? normalize(d) : vec2(1.0, 0.0);
    vec2 side = vec2(-d.y, d.x) * 0.5 * uOutlineWidth;
    vec2 along = d * 0.5 * uOutlineWidth;
    vec2 toClip = 2.0 / uViewport;
    gl_Position = vec4((sa - along + side) * toClip * a.w, a.z - uDepthBias * a.w, a.w); EmitVertex();
    gl_Position = vec4((sa - along - side) * toClip * a.w, a.z - uDepthBias * a.w, a.w); EmitVertex();
    gl_Position = vec4((sb + along + side) * toClip * b.w, b.z - uDepthBias * b.w, b.w); EmitVertex();
    gl_Position = vec4((sb + along - side) * toClip * b.w, b.z - uDepthBias * b.w, b.w); EmitVertex();
    EndPrimitive();
}
