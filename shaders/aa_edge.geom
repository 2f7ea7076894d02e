#version 330 core
// Edge anti-aliasing (aa = "edge"), geometry stage: one mesh edge per GL_LINES_ADJACENCY primitive
// (apex of face 1, a, b, apex of face 2). It is a feature edge when both faces lie on the same side of it
// on screen -- a silhouette, where the surface folds away from the viewer -- or when both apexes are the
// same vertex: the static features (boundaries, creases, normal seams, part boundaries) marked so by
// renderer.gpu.aa_edge.feature_edges. A feature edge becomes a screen-aligned quad covering every pixel
// whose square the edge line crosses, and uBand px more, each side (0.5 px past the ends); other edges emit
// nothing.
layout(lines_adjacency) in;
layout(triangle_strip, max_vertices = 4) out;
uniform vec2 uViewport;
uniform float uBand;      // the fragment stage also fades pixels up to uBand px beyond those the edge crosses
flat out vec4 aaSegment;   // the edge's ends in pixels (a.xy, b.xy)
flat out vec3 aaLine;      // (n, c): signed distance in pixels = dot(n, gl_FragCoord.xy) + c, > 0 on the faces' side
out float aaEyeDepth;      // eye-space depth along the edge (clip w)

vec2 to_pixels(vec4 clip) {
    return (clip.xy / clip.w * 0.5 + 0.5) * uViewport;
}

// outputs are undefined after EmitVertex: every corner sets them all
void corner(vec2 pixel, vec4 clip, vec3 line, vec4 segment) {
    gl_Position = vec4((pixel / uViewport * 2.0 - 1.0) * clip.w, clip.z, clip.w);
    aaEyeDepth = clip.w;
    aaLine = line;
    aaSegment = segment;
    EmitVertex();
}

void main() {
    vec4 ca = gl_in[1].gl_Position, cb = gl_in[2].gl_Position;
    if (ca.w <= 1e-6 || cb.w <= 1e-6 || gl_in[0].gl_Position.w <= 1e-6 || gl_in[3].gl_Position.w <= 1e-6) return;
    vec2 a = to_pixels(ca), b = to_pixels(cb);
    vec2 o1 = to_pixels(gl_in[0].gl_Position), o2 = to_pixels(gl_in[3].gl_Position);
    vec2 d = b - a;
    float len = length(d);
    if (len < 1e-4) return;                       // seen end-on: covers no pixel area
    d /= len;
    vec2 n = vec2(-d.y, d.x);
    float s1 = dot(n, o1 - a), s2 = dot(n, o2 - a);
    bool marked = gl_in[0].gl_Position == gl_in[3].gl_Position;
    if (!marked && s1 * s2 <= 0.0) return;        // the faces lie on both sides: not a silhouette
    if (s1 < 0.0) n = -n;
    vec3 line = vec3(n, -dot(n, a));
    vec4 segment = vec4(a, b);
    vec2 along = d * 0.5, side = n * (0.5 * (abs(n.x) + abs(n.y)) + uBand + 0.01);   // the fragment stage reach
    corner(a - along + side, ca, line, segment);
    corner(a - along - side, ca, line, segment);
    corner(b + along + side, cb, line, segment);
    corner(b + along - side, cb, line, segment);
    EndPrimitive();
}
