#version 330 core
// Edge anti-aliasing (aa = "edge"), fragment stage: every pixel was shaded once (uColor); where a feature
// edge crosses this pixel's square, the part beyond the edge takes the colour of the neighbour across it
// (one pixel along the major axis). The part kept is the exact area of the square on the centre's side of
// the edge line (box_coverage), not a count of samples. The edge is skipped where it is hidden: the pixel
// on its open side (away from its faces) shows something nearer than the edge.
#include <aa_coverage_pars>
flat in vec3 aaLine;
in float aaEyeDepth;
uniform sampler2D uColor;
uniform sampler2D uDepth;
uniform float uNear;
uniform float uFar;
uniform float uDepthTolerance;   // relative: nearer than (1 - tolerance) x the edge's depth hides it
out vec4 fragColor;

float eye_depth(float window) {
    float ndc = 2.0 * window - 1.0;
    return 2.0 * uNear * uFar / (uFar + uNear - ndc * (uFar - uNear));
}

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    float d = dot(aaLine.xy, gl_FragCoord.xy) + aaLine.z;
    vec2 mine = d >= 0.0 ? aaLine.xy : -aaLine.xy;       // normal towards this pixel's side
    float keep = box_coverage(mine, abs(d));
    if (keep >= 1.0) discard;
    ivec2 across = abs(mine.x) >= abs(mine.y) ? ivec2(mine.x > 0.0 ? -1 : 1, 0) : ivec2(0, mine.y > 0.0 ? -1 : 1);
    ivec2 hi = textureSize(uColor, 0) - 1;
    ivec2 q = clamp(p + across, ivec2(0), hi);
    ivec2 open = d >= 0.0 ? q : p;
    if (eye_depth(texelFetch(uDepth, open, 0).r) < aaEyeDepth * (1.0 - uDepthTolerance)) discard;
    fragColor = mix(texelFetch(uColor, q, 0), texelFetch(uColor, p, 0), keep);
}
