#version 330 core
// Edge anti-aliasing (aa = "edge"), geometry stage: one mesh edge per GL_LINES_ADJACENCY primitive
// (apex of face 1, a, b, apex of face 2). It is a feature edge when both faces lie on the same side of it
// on screen -- a silhouette, where the surface folds away from the viewer -- or when both apexes are the
// same vertex: the static features (boundaries, creases, normal seams, part boundaries) marked so by
// renderer.gpu.aa_edge.feature_edges. A feature edge that is not hidden all along (visible) becomes a
// screen-aligned quad covering every pixel whose square the edge line crosses, and uBand px more, each side
// (0.5 px past the ends); other edges emit nothing.
#include <aa_coverage_pars>
layout(lines_adjacency) in;
layout(triangle_strip, max_vertices = 4) out;
uniform vec2 uViewport;
uniform sampler2D uDepth;   // the shading pass's depth: an edge hidden all along emits nothing
uniform float uBand;      // the fragment stage also fades pixels up to uBand px beyond those the edge crosses
uniform float uSideFade;  // the fragment stage's side fade (px), folded into aaFade
uniform float uNear;
uniform float uFar;
uniform float uDepthTolerance;
// per-edge constants of the fragment stage, computed once here instead of in every fragment
flat out vec4 aaSegment;   // the edge's ends in pixels (a.xy, b.xy)
flat out vec3 aaLine;      // (n, c): signed distance in pixels = dot(n, gl_FragCoord.xy) + c, > 0 on the faces' side
flat out vec3 aaFade;      // aaLine / uSideFade: the side fade of a pixel centre, one dot product
flat out vec4 aaBox;       // box_coverage's constants of n (box_constants; .w + uBand: the fragment stage's reach)
flat out vec3 aaAlong;     // b - a in pixels and 1 / |b - a|^2
flat out ivec2 aaAcross;   // from a pixel on the faces' side, the step to the neighbour across the edge
noperspective out float aaHidden;   // window depth nearer than which the edge is hidden (affine on screen)

vec2 to_pixels(vec4 clip) {
    return (clip.xy / clip.w * 0.5 + 0.5) * uViewport;
}

// the window depth of eye depth w (the projection of renderer.scene.camera.perspective, depth range 0..1)
float window_depth(float w) {
    return 0.5 * ((uFar + uNear) / (uFar - uNear) - 2.0 * uFar * uNear / ((uFar - uNear) * w)) + 0.5;
}

// Whether any pixel the fragment stage would test for the edge a-b (unit direction d, faces' normal n, length len,
// fragment reach `reach`) shows something no nearer than the edge: the fragment stage's test, window depth >=
// aaHidden, whose least value on the quad is `hidden`. Those pixels (a fragment's own on the open side, the
// neighbour across on the faces' side) lie less than 1 px from the line on the faces' side, less than `reach` on
// the open side and up to 1.2 px beyond the ends: rows of samples 1 px apart across and at most 1 px apart along.
// A sampled test, not a bound: an occluder's gap narrower than the spacing could hide a visible pixel.
bool visible(vec2 a, vec2 d, vec2 n, float len, float reach, float hidden) {
    ivec2 hi = ivec2(uViewport) - 1;
    int count = clamp(int(len) + 4, 2, 64);
    int rows = int(ceil(reach + 0.5));
    vec2 start = a - d + n * 0.5, step = d * ((len + 2.0) / float(count - 1));
    for (int j = 0; j < rows; j++) {
        for (int k = 0; k < count; k++) {
            if (texelFetch(uDepth, clamp(ivec2(start + step * float(k) - n * float(j)), ivec2(0), hi), 0).r >= hidden) {
                return true;
            }
        }
    }
    return false;
}

// outputs are undefined after EmitVertex: every corner sets them all
void corner(vec2 pixel, vec4 clip, float hidden, vec3 line, vec4 segment, vec4 box, ivec2 across) {
    gl_Position = vec4((pixel / uViewport * 2.0 - 1.0) * clip.w, clip.z, clip.w);
    aaHidden = hidden;
    aaLine = line;
    aaFade = line / uSideFade;
    aaSegment = segment;
    aaBox = box;
    aaAlong = vec3(segment.zw - segment.xy, 1.0 / max(dot(segment.zw - segment.xy, segment.zw - segment.xy), 1e-12));
    aaAcross = across;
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
    vec4 box = box_constants(n);
    float reach = box.w + uBand;
    float hidden_a = window_depth(ca.w * (1.0 - uDepthTolerance)), hidden_b = window_depth(cb.w * (1.0 - uDepthTolerance));
    if (!visible(a, d, n, len, reach, min(hidden_a, hidden_b))) return;   // hidden all along: nothing to smooth
    vec3 line = vec3(n, -dot(n, a));
    vec4 segment = vec4(a, b);
    ivec2 across = abs(n.x) >= abs(n.y) ? ivec2(n.x > 0.0 ? -1 : 1, 0) : ivec2(0, n.y > 0.0 ? -1 : 1);
    vec2 along = d * 0.5, side = n * (reach + 0.01);   // the fragment stage's reach
    corner(a - along + side, ca, hidden_a, line, segment, box, across);
    corner(a - along - side, ca, hidden_a, line, segment, box, across);
    corner(b + along + side, cb, hidden_b, line, segment, box, across);
    corner(b + along - side, cb, hidden_b, line, segment, box, across);
    EndPrimitive();
}
