#version 330 core
// Edge anti-aliasing (aa = "edge"), fragment stage: every pixel was shaded once (uColor). Where a feature edge
// crosses this pixel's square, the pixel becomes the mix of the colours of the edge's two sides by the exact
// area of the square on each side (box_coverage), not a count of samples. Each side's colour is estimated
// from the 3 x 3 pixels around this one whose centres lie on that side, weighted by a Gaussian of their
// distance from the edge's nearest point (uFalloff) and faded in over uSideFade px from the edge, so the
// estimate changes continuously as the edge moves across pixel centres (no popping from frame to frame); it
// fades into this pixel's own colour as the centre moves away from the edge, up to uBand px beyond the pixels
// the edge crosses. Each pixel takes the edge nearest to it (depth = distance to the segment). The edge is
// skipped where it is hidden: the pixel on its open side (away from its faces) shows something nearer than it.
#include <aa_coverage_pars>
flat in vec4 aaSegment;
flat in vec3 aaLine;
in float aaEyeDepth;
uniform sampler2D uColor;
uniform sampler2D uDepth;
uniform float uNear;
uniform float uFar;
uniform float uDepthTolerance;   // relative: nearer than (1 - tolerance) x the edge's depth hides it
uniform float uSideFade;
uniform float uFalloff;   // the Gaussian's -log2(e) / sigma^2
uniform float uBand;
out vec4 fragColor;

float eye_depth(float window) {
    float ndc = 2.0 * window - 1.0;
    return 2.0 * uNear * uFar / (uFar + uNear - ndc * (uFar - uNear));
}

// one tap of side_colours: colour c whose centre lies `beyond` px on the faces' side, Gaussian weight g
void tap(vec4 c, float beyond, float g, inout vec4 sum_faces, inout float total_faces, inout vec4 sum_away,
         inout float total_away) {
    float s = beyond / uSideFade;
    float wf = clamp(s, 0.0, 1.0) * g, wa = clamp(-s, 0.0, 1.0) * g;
    sum_faces += wf * c;
    total_faces += wf;
    sum_away += wa * c;
    total_away += wa;
}

// the colours of the two sides of the edge near its point `foot` (fetching each of the 3 x 3 pixels once, this
// pixel's own colour `own` being the centre one): (faces' side, open side), each `own` where no pixel centre lies
// on it. The Gaussian is separable: its weight at a tap is the product of one per column and one per row (six
// exp2 for nine taps); the side fade is one division per tap, shared by both sides.
void side_colours(ivec2 p, vec2 foot, vec4 own, out vec4 faces, out vec4 away) {
    vec4 sum_faces = vec4(0.0), sum_away = vec4(0.0);
    float total_faces = 0.0, total_away = 0.0;
    ivec2 hi = textureSize(uColor, 0) - 1;
    ivec2 lo_t = max(p - 1, ivec2(0)), hi_t = min(p + 1, hi);
    ivec3 tx = ivec3(lo_t.x, p.x, hi_t.x), ty = ivec3(lo_t.y, p.y, hi_t.y);
    vec3 cx = vec3(tx) + 0.5, cy = vec3(ty) + 0.5;
    vec3 rx = cx - foot.x, ry = cy - foot.y;
    vec3 gx = exp2(rx * rx * uFalloff), gy = exp2(ry * ry * uFalloff);
    vec3 bx = aaLine.x * cx, by = aaLine.y * cy + aaLine.z;
    // unrolled by hand (llvmpipe runs a loop with per-lane masks)
    tap(texelFetch(uColor, ivec2(tx.x, ty.x), 0), bx.x + by.x, gx.x * gy.x, sum_faces, total_faces, sum_away, total_away);
    tap(texelFetch(uColor, ivec2(tx.y, ty.x), 0), bx.y + by.x, gx.y * gy.x, sum_faces, total_faces, sum_away, total_away);
    tap(texelFetch(uColor, ivec2(tx.z, ty.x), 0), bx.z + by.x, gx.z * gy.x, sum_faces, total_faces, sum_away, total_away);
    tap(texelFetch(uColor, ivec2(tx.x, ty.y), 0), bx.x + by.y, gx.x * gy.y, sum_faces, total_faces, sum_away, total_away);
    tap(own, bx.y + by.y, gx.y * gy.y, sum_faces, total_faces, sum_away, total_away);
    tap(texelFetch(uColor, ivec2(tx.z, ty.y), 0), bx.z + by.y, gx.z * gy.y, sum_faces, total_faces, sum_away, total_away);
    tap(texelFetch(uColor, ivec2(tx.x, ty.z), 0), bx.x + by.z, gx.x * gy.z, sum_faces, total_faces, sum_away, total_away);
    tap(texelFetch(uColor, ivec2(tx.y, ty.z), 0), bx.y + by.z, gx.y * gy.z, sum_faces, total_faces, sum_away, total_away);
    tap(texelFetch(uColor, ivec2(tx.z, ty.z), 0), bx.z + by.z, gx.z * gy.z, sum_faces, total_faces, sum_away, total_away);
    faces = total_faces > 0.0 ? sum_faces / total_faces : own;
    away = total_away > 0.0 ? sum_away / total_away : own;
}

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec2 n = aaLine.xy;
    float d = dot(n, gl_FragCoord.xy) + aaLine.z;            // signed distance, > 0 on the faces' side
    float inside = box_coverage(n, d);                        // area of the square on the faces' side
    float reach = 0.5 * (abs(n.x) + abs(n.y)) + uBand;        // the edge crosses the square below reach - uBand
    if (abs(d) >= reach) discard;
    vec2 mine = d >= 0.0 ? n : -n;
    ivec2 across = abs(mine.x) >= abs(mine.y) ? ivec2(mine.x > 0.0 ? -1 : 1, 0) : ivec2(0, mine.y > 0.0 ? -1 : 1);
    ivec2 q = clamp(p + across, ivec2(0), textureSize(uColor, 0) - 1);
    ivec2 open = d >= 0.0 ? q : p;
    if (eye_depth(texelFetch(uDepth, open, 0).r) < aaEyeDepth * (1.0 - uDepthTolerance)) discard;
    vec2 ab = aaSegment.zw - aaSegment.xy;
    vec2 ap = gl_FragCoord.xy - aaSegment.xy;
    float h = clamp(dot(ap, ab) / max(dot(ab, ab), 1e-12), 0.0, 1.0);
    gl_FragDepth = clamp(length(ap - ab * h) * 0.125, 0.0, 1.0);   // the nearest edge wins the pixel
    vec4 own = texelFetch(uColor, p, 0);
    vec2 foot = gl_FragCoord.xy - d * n;
    vec4 faces, away;
    side_colours(p, foot, own, faces, away);
    faces = mix(faces, own, clamp(d / reach, 0.0, 1.0));
    away = mix(away, own, clamp(-d / reach, 0.0, 1.0));
    fragColor = mix(away, faces, inside);
}
