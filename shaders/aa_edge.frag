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
// Every per-edge constant comes from the geometry stage (flat), so a fragment computes only what varies per pixel:
// llvmpipe runs every instruction for every pixel of the 4 x 4 blocks a quad touches, branches and discards too.
flat in vec4 aaSegment;
flat in vec3 aaLine;
flat in vec3 aaFade;      // aaLine / uSideFade
flat in vec4 aaBox;       // box_constants(n)
flat in vec3 aaAlong;     // b - a, 1 / |b - a|^2
flat in ivec2 aaAcross;   // from the faces' side, the step to the neighbour across the edge
noperspective in float aaHidden;   // window depth nearer than (1 - tolerance) x the edge's eye depth
uniform sampler2D uColor;
uniform sampler2D uDepth;
uniform vec2 uViewport;
uniform float uFalloff;   // the Gaussian's -log2(e) / sigma^2
uniform float uBand;
out vec4 fragColor;

// one tap of side_colours: colour c whose centre lies s side-fade widths on the faces' side, Gaussian weight g
void tap(vec3 c, float s, float g, inout vec3 sum_faces, inout float total_faces, inout vec3 sum_away,
         inout float total_away) {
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
void side_colours(ivec2 p, ivec2 hi, vec2 foot, vec3 own, out vec3 faces, out vec3 away) {
    vec3 sum_faces = vec3(0.0), sum_away = vec3(0.0);
    float total_faces = 0.0, total_away = 0.0;
    ivec2 lo_t = max(p - 1, ivec2(0)), hi_t = min(p + 1, hi);
    ivec3 tx = ivec3(lo_t.x, p.x, hi_t.x), ty = ivec3(lo_t.y, p.y, hi_t.y);
    vec3 cx = vec3(tx) + 0.5, cy = vec3(ty) + 0.5;
    vec3 rx = cx - foot.x, ry = cy - foot.y;
    vec3 gx = exp2(rx * rx * uFalloff), gy = exp2(ry * ry * uFalloff);
    vec3 bx = aaFade.x * cx, by = aaFade.y * cy + aaFade.z;
    // unrolled by hand (llvmpipe runs a loop with per-lane masks)
    tap(texelFetch(uColor, ivec2(tx.x, ty.x), 0).rgb, bx.x + by.x, gx.x * gy.x, sum_faces, total_faces, sum_away, total_away);
    tap(texelFetch(uColor, ivec2(tx.y, ty.x), 0).rgb, bx.y + by.x, gx.y * gy.x, sum_faces, total_faces, sum_away, total_away);
    tap(texelFetch(uColor, ivec2(tx.z, ty.x), 0).rgb, bx.z + by.x, gx.z * gy.x, sum_faces, total_faces, sum_away, total_away);
    tap(texelFetch(uColor, ivec2(tx.x, ty.y), 0).rgb, bx.x + by.y, gx.x * gy.y, sum_faces, total_faces, sum_away, total_away);
    tap(own, bx.y + by.y, gx.y * gy.y, sum_faces, total_faces, sum_away, total_away);
    tap(texelFetch(uColor, ivec2(tx.z, ty.y), 0).rgb, bx.z + by.y, gx.z * gy.y, sum_faces, total_faces, sum_away, total_away);
    tap(texelFetch(uColor, ivec2(tx.x, ty.z), 0).rgb, bx.x + by.z, gx.x * gy.z, sum_faces, total_faces, sum_away, total_away);
    tap(texelFetch(uColor, ivec2(tx.y, ty.z), 0).rgb, bx.y + by.z, gx.y * gy.z, sum_faces, total_faces, sum_away, total_away);
    tap(texelFetch(uColor, ivec2(tx.z, ty.z), 0).rgb, bx.z + by.z, gx.z * gy.z, sum_faces, total_faces, sum_away, total_away);
    faces = total_faces > 0.0 ? sum_faces * (1.0 / total_faces) : own;
    away = total_away > 0.0 ? sum_away * (1.0 / total_away) : own;
}

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec2 n = aaLine.xy;
    float d = dot(n, gl_FragCoord.xy) + aaLine.z;            // signed distance, > 0 on the faces' side
    float inside = box_coverage_of(aaBox, d);                 // area of the square on the faces' side
    float reach = aaBox.w + uBand;                            // the edge crosses the square below aaBox.w
    if (abs(d) >= reach) discard;
    ivec2 hi = ivec2(uViewport) - 1;
    ivec2 open = d >= 0.0 ? clamp(p + aaAcross, ivec2(0), hi) : p;
    if (texelFetch(uDepth, open, 0).r < aaHidden) discard;
    vec2 ap = gl_FragCoord.xy - aaSegment.xy;
    float h = clamp(dot(ap, aaAlong.xy) * aaAlong.z, 0.0, 1.0);
    gl_FragDepth = clamp(length(ap - aaAlong.xy * h) * 0.125, 0.0, 1.0);   // the nearest edge wins the pixel
    vec4 own4 = texelFetch(uColor, p, 0);
    vec3 own = own4.rgb;
    vec2 foot = gl_FragCoord.xy - d * n;
    vec3 faces, away;
    side_colours(p, hi, foot, own, faces, away);
    float fade = clamp(abs(d) * (1.0 / reach), 0.0, 1.0);
    faces = d > 0.0 ? mix(faces, own, fade) : faces;
    away = d < 0.0 ? mix(away, own, fade) : away;
    fragColor = vec4(mix(away, faces, inside), own4.a);   // the alpha as shaded
}
